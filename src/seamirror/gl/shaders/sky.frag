// The sky behind the sea, looked up in the same polar map at the view direction.
#include "polar.glsl"
#include "disc.glsl"

in vec3 v_ray;

uniform sampler2D u_env;
uniform float u_k;
uniform int u_show;  // 1: the map's RGB (final image, env debug view); 0: black (other views)
uniform vec4 u_sun;  // xyz: unit direction of a sun disc drawn here, w: its angular radius (0: none)
uniform vec3 u_sun_rgb;  // its display colour (white unless the atmosphere dims it)
uniform vec4 u_lit_from;  // xyz: toward the sun lighting a moon's phase; w: 1 = shade it
uniform float u_sun_behind;  // 1: the sky behind the disc shows where brighter; 0: hidden

out vec4 frag;

void main() {
    vec3 d = normalize(v_ray);
    vec3 rgb = texture(u_env, polar_uv(d, u_k)).rgb;
    if (u_sun.w > 0.0) {
        float a = disc_angle(d, u_sun.xyz);
        float cover = clamp((u_sun.w - a) / max(fwidth(a), 1e-7) + 0.5, 0.0, 1.0);
        if (u_lit_from.w > 0.0) cover *= disc_phase(d, u_sun, u_lit_from.xyz);
        // the disc hides the sky behind it (the aureole's core) unless that outshines it
        rgb = mix(rgb, max(rgb * u_sun_behind, u_sun_rgb), cover);
    }
    frag = vec4(u_show == 1 ? rgb : vec3(0.0), 0.0);
}
