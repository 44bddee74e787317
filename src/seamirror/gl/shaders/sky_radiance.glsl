// The sky's radiance toward d (unit): the polar map at level 0 and the analytic disc (the sun,
// or the moon's lit part), its edge antialiased over one pixel. u_sun, u_env, u_k and
// u_pixel_angle as modern_shade.glsl's; TONE as modern_sea.frag's.
#include "disc.glsl"

uniform vec4 u_lit_from;       // xyz: toward the sun lighting a moon's phase; w: 1 = shade it
uniform vec3 u_disc_radiance;  // radiance of the disc's lit part (linear: exact)
uniform vec3 u_disc_display;   // the same held at the tone curve's shoulder: its hue kept

vec3 sky_radiance(vec3 d) {
    vec3 rgb = textureLod(u_env, polar_uv(d, u_k), 0.0).rgb;
    if (u_sun.w > 0.0) {
        float a = disc_angle(d, u_sun.xyz);
        float cover = clamp((u_sun.w - a) / u_pixel_angle + 0.5, 0.0, 1.0);
        if (u_lit_from.w > 0.0) cover *= disc_phase(d, u_sun, u_lit_from.xyz);
#if TONE
        rgb = mix(rgb, max(rgb, u_disc_display), cover);  // the held disc never darkens the sky
#else
        rgb = mix(rgb, u_disc_radiance, cover);
#endif
    }
    return rgb;
}
