// The conventional water of 1998: per-vertex (Gouraud) Phong lighting, a blue diffuse and a
// specular sun highlight; no Fresnel, no environment. Twin: pipelines/phong.py phong_colour.
in vec3 in_pos;
in vec3 in_normal;

uniform mat4 u_mvp;
uniform vec3 u_eye;
uniform vec3 u_sun;       // unit direction to the sun
uniform float u_light;    // 1 with the sun above the horizon, else 0
uniform vec3 u_ambient;
uniform vec3 u_diffuse;
uniform vec3 u_specular;
uniform float u_shininess;

out vec3 v_colour;

void main() {
    vec3 n = normalize(in_normal);
    vec3 e = normalize(u_eye - in_pos);
    vec3 r = reflect(-u_sun, n);
    float diffuse = max(dot(n, u_sun), 0.0);
    float specular = diffuse > 0.0 ? pow(max(dot(r, e), 0.0), u_shininess) : 0.0;
    v_colour = u_ambient + u_light * (u_diffuse * diffuse + u_specular * specular);
    gl_Position = u_mvp * vec4(in_pos, 1.0);
}
