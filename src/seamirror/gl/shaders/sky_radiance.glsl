// The sky's radiance toward d (unit): the polar map at level 0 and the analytic disc (the sun,
// or the moon's lit part), its edge antialiased over one pixel. u_sun, u_env, u_k and
// u_pixel_angle as modern_shade.glsl's; TONE as modern_sea.frag's.
#include "disc.glsl"

uniform vec4 u_lit_from;       // xyz: toward the sun lighting a moon's phase; w: 1 = shade it
uniform vec3 u_disc_strips[DISC_STRIPS];   // radiance of the disc's lit part, by strips
uniform vec3 u_disc_display[DISC_STRIPS];  // the same held at the tone curve's shoulder
uniform float u_disc_behind;   // 1: the sky behind shows where brighter; 0: the disc hides it
uniform vec2 u_sky_hold;       // TONE: the sky's hue-held roll-off (knee, ceiling) in radiance

vec3 sky_radiance(vec3 d) {
    vec3 rgb = textureLod(u_env, polar_uv(d, u_k), 0.0).rgb;
#if TONE
    // the bright sky (the aureole) rolls off with its hue held, below the disc's shoulder
    // (shading/disc.py's sky_display): the disc stays the brightest thing in the sky
    rgb = hue_hold(rgb, u_sky_hold);
#endif
    if (u_sun.w > 0.0) {
        float a = disc_angle(d, u_sun.xyz);
        float cover = clamp((u_sun.w - a) / u_pixel_angle + 0.5, 0.0, 1.0);
        if (u_lit_from.w > 0.0) cover *= disc_phase(d, u_sun, u_lit_from.xyz);
#if TONE
        // the held disc hides the sky behind it (shading/disc.py's sky_behind: 0) unless
        // the sky outshines it (1: then the disc never darkens it)
        rgb = mix(rgb, max(rgb * u_disc_behind, disc_strip(d, u_sun, u_disc_display)), cover);
#else
        rgb = mix(rgb, disc_strip(d, u_sun, u_disc_strips), cover);
#endif
    }
    return rgb;
}
