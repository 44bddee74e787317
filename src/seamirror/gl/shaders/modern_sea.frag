// The modern sea, one screen pass (see modern_shade.glsl). Where the mesh drew, its point on
// the pixel's ray; below the horizon where it did not (past its last row, a gap between sliver
// triangles), the pixel's ray solved against the mean surface (the plane z = 0, or the round
// Earth's when CURVED: earth.glsl), whose waves are far below a pixel there: no mesh edge, gap
// or dotted line ever reaches the horizon. The rest is sky. AERIAL: the air between
// (aerial.glsl).
// TONE 1: exposure and the tone map applied here, into the 8-bit frame (the final image, the
// sun view); 0: linear radiance into the float frame, or a debug value into the 8-bit frame.
// Defaults for the file alone; gl/modern.py sets each (gl/shaders.py injects the defines).
#ifndef VIEW
#define VIEW 0
#endif
#ifndef BANDS
#define BANDS 4  // the cascade count, 0..MAX_BANDS
#endif
#ifndef MIRROR
#define MIRROR 0
#endif
#ifndef TONE
#define TONE 1
#endif
#ifndef HORIZON
#define HORIZON 0
#endif
#ifndef FOAM
#define FOAM 1  // whitecaps mixed in (0: the pure mirror)
#endif
#ifndef FACETS
#define FACETS 1  // Fresnel over the unresolved facets (0: at the mean normal)
#endif
#include "modern_shade.glsl"
#include "tonemap.glsl"
#include "sky_radiance.glsl"
#include "earth.glsl"
#include "aerial.glsl"

in vec3 v_ray;

uniform sampler2D u_distance;  // the mesh's distance from the eye, 0: no mesh
uniform float u_exposure;
uniform float u_dip;  // CURVED: radians the horizon lies below the horizontal

out vec4 frag;

// the sea point at `ray` from the eye as the eye sees it: shaded in its own frame (the round
// Earth's local vertical), then through the air between (the image only, not debug views)
vec3 sea_seen(vec3 ray) {
    vec3 rgb = shade_sea(local_ray(ray));
#if VIEW == VIEW_FINAL
    rgb = aerial(rgb, ray.xy);
#endif
    return rgb;
}

void main() {
    float t = texelFetch(u_distance, ivec2(gl_FragCoord.xy), 0).r;
    vec3 d = normalize(v_ray);
#if HORIZON
    // the rows at the horizon, drawn last: each pixel is the sea below the horizon and the sky
    // above it, weighted by the part of the pixel each covers (a crest drawn there stays)
    if (t > 0.0) discard;
#if CURVED
    // the horizon dips u_dip; the sky between it and the horizontal is the horizon's
    float below = clamp(0.5 - (asin(d.z) + u_dip) / u_pixel_angle, 0.0, 1.0);
    float dip = u_dip + max(0.5 * below * u_pixel_angle, 1.0e-6);
    vec3 down = normalize(vec3(d.xy, -length(d.xy) * tan(dip)));
    vec3 ray = down * sea_ray(down, u_eye.z);
#else
    float below = clamp(0.5 - asin(d.z) / u_pixel_angle, 0.0, 1.0);
    vec3 down = normalize(vec3(d.xy, -max(0.5 * below * u_pixel_angle, 1.0e-6)));
    vec3 ray = down * (u_eye.z / -down.z);
#endif
    vec3 up = normalize(vec3(d.xy, max(d.z, 0.0)));
    vec3 rgb = mix(sky_radiance(up), sea_seen(ray), below);
#else
#if CURVED
    if (t == 0.0) t = sea_ray(d, u_eye.z);  // the round mean surface; 0: above the horizon
    if (t == 0.0) discard;  // sky: the sky pass fills it
    vec3 rgb = sea_seen(d * t);
#else
    if (t == 0.0 && d.z >= 0.0) discard;  // sky: the sky pass fills it
    vec3 rgb = sea_seen(d * (t > 0.0 ? t : u_eye.z / -d.z));
#endif
#endif
#if TONE
    rgb = tone_map(rgb, u_exposure);  // into an 8-bit target: the display value
#endif
    frag = vec4(rgb, 1.0);
}
