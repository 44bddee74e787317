// F (Env + Sun) + (1 - F) W, clamped as the 8-bit framebuffer clamps: the sphere map holds the
// environment in RGB and the sun term in alpha, like the classic polar map.
in vec2 v_st;
in float v_fresnel;

uniform sampler2D u_sphere;
uniform vec3 u_water;

out vec4 frag;

void main() {
    vec4 e = texture(u_sphere, v_st);
    vec3 c = min(v_fresnel * (e.rgb + vec3(e.a)), vec3(1.0)) + (1.0 - v_fresnel) * u_water;
    frag = vec4(min(c, vec3(1.0)), 1.0);
}
