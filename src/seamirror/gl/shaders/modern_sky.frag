// The sky behind the sea in linear radiance: the polar map at the view direction, and the
// analytic sun disc at its true radiance (antialiased edge). VIEW as in modern_shade.glsl,
// TONE as in modern_sea.frag.
#ifndef VIEW
#define VIEW 0
#endif
#ifndef TONE
#define TONE 1
#endif
#include "polar.glsl"
#include "tonemap.glsl"

#define VIEW_FINAL 0
#define VIEW_ENV 2

in vec3 v_ray;

uniform sampler2D u_env;
uniform float u_k;
uniform vec4 u_sun;           // unit direction, angular radius (0: none)
uniform vec3 u_sun_radiance;
uniform float u_pixel_angle;
uniform float u_exposure;

out vec4 frag;

#include "sky_radiance.glsl"

void main() {
    vec3 d = normalize(v_ray);
    // on a round Earth the sky reaches below the horizontal, down to the dipped horizon: the
    // horizon's sky (the map below the horizontal is the sea's reflection band)
    if (d.z < 0.0) d = normalize(vec3(d.xy, 0.0));
#if VIEW == VIEW_FINAL
    vec3 rgb = sky_radiance(d);
#if TONE
    rgb = tone_map(rgb, u_exposure);
#endif
    frag = vec4(rgb, 1.0);
#elif VIEW == VIEW_ENV
    frag = vec4(textureLod(u_env, polar_uv(d, u_k), 0.0).rgb, 1.0);
#else
    frag = vec4(0.0, 0.0, 0.0, 1.0);
#endif
}
