// The sky behind the sea in linear radiance: the polar map at the view direction, and the
// analytic sun disc at its true radiance (antialiased edge). VIEW as in modern_shade.glsl,
// TONE as in modern_sea.frag.
#define VIEW ${VIEW}
#define TONE ${TONE}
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

void main() {
    vec3 d = normalize(v_ray);
    vec3 rgb = textureLod(u_env, polar_uv(d, u_k), 0.0).rgb;
#if VIEW == VIEW_FINAL
    if (u_sun.w > 0.0) {
        float a = 2.0 * asin(min(0.5 * length(d - u_sun.xyz), 1.0));
        float cover = clamp((u_sun.w - a) / u_pixel_angle + 0.5, 0.0, 1.0);
        rgb = mix(rgb, u_sun_radiance, cover);
    }
#if TONE
    rgb = tone_map(rgb, u_exposure);
#endif
    frag = vec4(rgb, 1.0);
#elif VIEW == VIEW_ENV
    frag = vec4(rgb, 1.0);
#else
    frag = vec4(0.0, 0.0, 0.0, 1.0);
#endif
}
