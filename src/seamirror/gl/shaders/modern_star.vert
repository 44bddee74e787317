// The sky's stars as points (sky/starlight.py's list), each at its direction at infinity, one
// pixel each (point size 1: the pixel whose centre is nearest), at depth u_depth (behind
// the sea, which hides them).
in vec3 a_dir;
in vec3 a_energy;  // illuminance, map units x sr

uniform mat4 u_vp_eye;
uniform float u_depth;

out vec3 v_energy;

void main() {
    vec4 p = u_vp_eye * vec4(a_dir, 0.0);  // w = 0: a direction, at infinity
    gl_Position = vec4(p.xy, u_depth * p.w, p.w);
    v_energy = a_energy;
}
