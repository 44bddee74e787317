// The modern sea, per pixel, in linear radiance (map units): the slopes of every band from
// mipmapped first and second moments (LEAN), the reflected sky filtered by the slope variance
// the footprint removed, the sun's facet lobe of that variance, and (1 - F) W.
// VIEW: 0 the radiance, else one debug quantity (gl.modern.VIEWS). MIRROR: 1 for a
// calm sea (the sun's mirror image is its disc), 0 for a wind sea (the facet lobe).
#include "polar.glsl"
// sparkle.glsl includes glint.glsl, the lobe whose facets it counts
#include "sparkle.glsl"
#ifndef TWO_SCALE
#define TWO_SCALE 1  // 0: the one-scale lobe (the whole sea's Smith; bench's cost comparison)
#endif
#include "two_scale.glsl"
#include "filtering.glsl"
#ifndef FACETS
#define FACETS 0  // 1: Fresnel averaged over the unresolved facets (gl/modern.py sets it)
#endif
#if FACETS
#include "facets.glsl"
#endif
#if FOAM
#include "foam.glsl"
#include "foam_detail.glsl"
#endif
#include "earth.glsl"
#include "crest.glsl"

#ifndef MAX_BANDS
#define MAX_BANDS 8
#endif
// the 8-bit moment codes (shading/moments.py)
#ifndef CODE_MAX
#define CODE_MAX 255.0
#endif
#ifndef MOMENT_ZERO
#define MOMENT_ZERO 128.0
#endif
#ifndef MOMENT_SLOPE
#define MOMENT_SLOPE 127.0
#endif
#ifndef GRID_BANDS
#define GRID_BANDS 0  // the coarsest cascades: their slope from the mesh pass, not per pixel
#endif
#define GRID_STATS FOAM
#define VIEW_FINAL 0
#define VIEW_FRESNEL 1
#define VIEW_ENV 2
#define VIEW_ETEX 3
#define VIEW_NORMAL 4
#define VIEW_SUN 6
#define VIEW_VARIANCE 7
#define VIEW_FOAM 8

// BANDS (a define: the sea's cascade count) is a constant so the sampler array is indexed
// by constants (GLSL 3.30), one fetch per band, unrolled below
uniform sampler2D u_moments[MAX_BANDS];  // per cascade: (s_u, s_c, s_u^2, s_c^2), 8-bit codes
uniform sampler2D u_bump_moments;  // the same for the bump band
uniform vec2 u_band[MAX_BANDS];    // per cascade: (1 / tile metres, texels per metre)
uniform vec2 u_origin[MAX_BANDS];  // per cascade: the eye's xy modulo the tile (float64 on the
                                   // CPU), so tile coordinates stay precise far from the origin
uniform vec2 u_scale[MAX_BANDS];   // per cascade: slope range (S_u, S_c) of the codes
uniform vec2 u_bump;               // (1 / tile metres, texels per metre) of the bump band
uniform vec2 u_bump_scale;
uniform vec2 u_bump_origin;
uniform vec2 u_wind;               // downwind unit vector (x east, y north)
uniform vec2 u_residual;           // slope variance beyond the bump band, along / across
uniform vec2 u_var_total;          // the whole sea's slope variance (Smith masking)
uniform float u_lambda_sun;        // Smith's Lambda of the sun direction over it
uniform sampler2D u_env;           // linear polar map, mipmapped
uniform float u_k;
uniform float u_env_size;
uniform vec3 u_eye;
uniform float u_pixel_angle;       // radians per pixel (vertical)
uniform vec4 u_sun;                // unit direction to the sun, angular radius (0: no sun)
uniform vec3 u_sun_radiance;       // the disc's radiance (0 where the map holds the sun)
uniform float u_sun_solid;         // the disc's solid angle, sr
uniform vec3 u_water;              // W: light from the water body, linear
uniform float u_ior;

struct Slopes {
    vec2 mean;  // resolved slope at the pixel, wind frame
    vec2 var;   // unresolved slope variance, along / across
};

// filtered codes -> (E[s], E[s^2]) (twin of shading/moments.py decode_moments)
void add_band(inout Slopes s, vec4 m, vec2 scale) {
    vec2 mean = (m.xy * CODE_MAX - MOMENT_ZERO) / MOMENT_SLOPE * scale;
    s.mean += mean;
    s.var += max(m.zw * scale * scale - mean * mean, 0.0);
}

// a band's codes at tile coordinates uv over a footprint of g tiles: mip level
// log2(g x texels per tile), given to textureGrad as an isotropic gradient; llvmpipe picks the
// nearest level from it with its own fast log2: the same level and texels as textureLod at
// that level, ~10 % of a 720p frame cheaper
vec4 band_at(sampler2D tex, vec2 uv, float g) {
    return textureGrad(tex, uv, vec2(g, 0.0), vec2(0.0, g));
}

vec4 g_grid = vec4(0.0);         // this pixel's (W, rho) of the foam (shade_sea sets them)
#if GRID_STATS
#include "grid.glsl"
uniform sampler2D u_grid_foam;   // the grid points' foam z per channel (grid_stats.frag)
uniform vec2 u_grid;             // cols, rows
uniform vec2 u_foam_far;         // (W, rho) of the whole sea's statistics (foam_far)
bool g_on_grid = false;

// the grid's foam at the sea point whose rest point is p (relative to the eye, z = 0),
// bilinearly between its points: (W, rho); off the grid the whole sea's
vec4 grid_here(vec3 p) {
    vec2 uv = grid_uv(p);  // grid_of's point, in texel units / size
    vec2 texel = uv * u_grid;  // 0.5 .. size - 0.5 on the grid
    g_on_grid = dot(p, u_forward) > 0.0 && all(greaterThanEqual(texel, vec2(0.5)))
                && all(lessThanEqual(texel, u_grid - 0.5));
    vec4 stats = vec4(u_foam_far, 0.0, 0.0);
#if FOAM
    if (g_on_grid)
        stats.xy = foam_cover_z(texture(u_grid_foam, uv));
#endif
    return stats;
}
#endif

#if GRID_BANDS > 0
uniform vec2 u_grid_var;         // the coarse cascades' slope variance, along / across
vec3 g_mesh_slope = vec3(0.0);   // this pixel's from the mesh pass (modern_sea.frag sets it)

// the coarse cascades: the mesh's mean slope (its grid points', interpolated), and the variance
// the grid's footprint f removed from them: all but the share exp(-k^2 f^2 / 2) it resolves
// (grid_stats.frag; 0 where the mesh drew nothing: all of it)
void grid_slopes(inout Slopes s) {
    s.mean += g_mesh_slope.xy;
    s.var += u_grid_var * (1.0 - g_mesh_slope.z);
}
#endif

// `offset`: the sea point's xy minus the eye's
Slopes sea_slopes(vec2 offset, float footprint) {
    Slopes s;
    s.mean = vec2(0.0);
    s.var = u_residual;
// (one line: GLSL 3.30 has no line continuation)
#define BAND(i) if (i >= GRID_BANDS) add_band(s, band_at(u_moments[i], (offset + u_origin[i]) * u_band[i].x, footprint * u_band[i].x), u_scale[i]);
#if BANDS > 0
    BAND(0)
#endif
#if BANDS > 1
    BAND(1)
#endif
#if BANDS > 2
    BAND(2)
#endif
#if BANDS > 3
    BAND(3)
#endif
#if BANDS > 4
    BAND(4)
#endif
#if BANDS > 5
    BAND(5)
#endif
#if BANDS > 6
    BAND(6)
#endif
#if BANDS > 7
    BAND(7)
#endif
    add_band(s, band_at(u_bump_moments, (offset + u_bump_origin) * u_bump.x,
                        footprint * u_bump.x), u_bump_scale);
#if GRID_BANDS > 0
    grid_slopes(s);
#endif
    return s;
}

// the unit normal of a resolved slope given in the wind frame (twin of moments.world_normal)
vec3 world_normal(vec2 mean) {
    vec2 slope = mean.x * u_wind + mean.y * vec2(-u_wind.y, u_wind.x);  // (dh/dx, dh/dy)
    return normalize(vec3(-slope, 1.0));
}

// the sea point at `ray` from the eye (its rest point: heights only, no sideways motion)
vec3 shade_sea(vec3 ray) {
    float r = length(ray);
    vec3 V = ray / r;
    vec3 E = -V;
#if GRID_STATS
    g_grid = grid_here(vec3(ray.xy, -u_eye.z));
#endif
    float foot = pixel_footprint(r, V.z, u_pixel_angle);
#if FOAM
    g_grid.xy = foam_detail(g_grid.xy, ray.xy, foot);  // crisp where the footprint resolves it
#endif
    Slopes s = sea_slopes(ray.xy, foot);
    vec3 N = world_normal(s.mean);
    float cos_i = clamp(dot(E, N), 0.0, 1.0);
    float F = fresnel(cos_i, u_ior);
#if FACETS
    // Fresnel and the reflected sky over the facets the pixel does not resolve
    vec2 facet = facet_fresnel(cos_i, view_variance(E, u_wind, s.var));
    F *= facet.x;
    vec3 R = reflect(V, facet_normal(N, E, facet.y));
#else
    vec3 R = reflect(V, N);
#endif
    vec2 etex = polar_uv(R, u_k);
    float grad = sky_grad(s.var, u_k, u_pixel_angle);
    vec3 sky = textureGrad(u_env, etex, vec2(grad, 0.0), vec2(0.0, grad)).rgb;
    vec3 sun = vec3(0.0);
    vec3 glow = vec3(0.0);  // the circumsolar sky through the facet lobe (glint.glsl)
    if (u_sun.w > 0.0) {
        vec3 L = u_sun.xyz;
#if MIRROR
        // a calm sea has no unresolved slopes: it mirrors the disc itself, edge antialiased
        // as in the sky
        float a = 2.0 * asin(min(0.5 * length(R - L), 1.0));
        sun = u_sun_radiance * F * clamp((u_sun.w - a) / u_pixel_angle + 0.5, 0.0, 1.0);
#else
#if TWO_SCALE
        // the ripples masked and shadowed on the patches they ride (two_scale.glsl)
        float shadow = two_scale_reach(L, E, u_wind, s.mean, s.var)
            ? two_scale_shadowing(L, E, u_wind, s.mean, s.var, u_residual) : 0.0;
        sun = u_sun_radiance * two_scale_lobe(L, E, u_wind, s.mean, s.var, shadow, u_sun.w,
                                              u_sun_solid, u_ior);
#else
        sun = u_sun_radiance * sun_lobe(L, E, u_wind, s.mean, s.var, u_var_total,
                                        u_lambda_sun, u_sun.w, u_sun_solid, u_ior);
#endif
        if (sun.g > 0.0)  // the facets the footprint holds, counted (sparkle.glsl)
            sun *= sparkle(ray.xy, footprint_facets(r, V.z, u_pixel_angle),
                           r * u_pixel_angle / u_facet.x,
                           facet_probability(L, E, u_wind, s.mean, s.var, u_sun.w, u_sun_solid));
        // the aureole is sky: the reference reflects it facet by facet, shadowed only where a
        // reflected ray meets the traced waves (no ripple Smith on the sun's side), so the
        // one-scale lobe's masking stays
        glow = circumsolar_glint(L, E, u_wind, s.mean, s.var, u_var_total, u_lambda_sun, u_ior);
#endif
    }
    // the water body's light and the sun's through backlit crests (height above the mean)
    vec3 water = u_water + crest_glow(u_eye.z + ray.z - sea_drop(ray.xy), N, E, u_sun.xyz, u_ior);
#if VIEW == VIEW_FINAL
#if FOAM
    return foam_mix_lit(F * sky + glow + sun + (1.0 - F) * water, g_grid.xy, N);
#else
    return F * sky + glow + sun + (1.0 - F) * water;
#endif
#elif VIEW == VIEW_FOAM
#if FOAM
    return vec3(g_grid.x);  // the coverage W, linear: 1 = all white
#else
    return vec3(0.0);
#endif
#elif VIEW == VIEW_FRESNEL
    return vec3(F);
#elif VIEW == VIEW_ENV
    return sky;
#elif VIEW == VIEW_ETEX
    return vec3(etex, 0.0);
#elif VIEW == VIEW_NORMAL
    return N * 0.5 + 0.5;
#elif VIEW == VIEW_SUN
    return sun;
#else
    // total slope variance at the pixel (resolved^2 + unresolved), along / across, and the
    // unresolved part alone
    return vec3(s.mean * s.mean + s.var, s.var.x + s.var.y);
#endif
}
