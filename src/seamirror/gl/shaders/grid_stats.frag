// What the modern sea's grid points carry for the sea pass, one texel a vertex (cols x rows),
// read bilinearly at each pixel's grid coordinate (modern_shade.glsl grid_here):
// - the foam (FOAM): summed over cascades, the mean of J = 1 + a and the variance of a over the
//   vertex's footprint, per channel (foam.glsl), from the mipmapped channels and their squares,
//   stored as each channel's z = (mu - eps) / sqrt(2 var) (foam.glsl foam_z), whose
//   probabilities a pixel takes at the z interpolated to it (interpolating the probabilities
//   instead would smear a small patch over every cell it touches: more foam than the sea has);
// - the mean slope of the GRID_BANDS coarsest cascades at the vertex's footprint: waves of
//   100 m and more (a long swell's) that the grid resolves, so the sea pass reads them in the
//   grid's texture instead of one texture a cascade; differenced from their heights (the
//   mesh's mipmapped tiles), so the CPU makes no slope codes for them.
#ifndef MAX_BANDS
#define MAX_BANDS 8
#endif
#ifndef BANDS
#define BANDS 4  // the cascade count (gl/modern.py sets it)
#endif
#ifndef FOAM
#define FOAM 1
#endif
#ifndef GRID_BANDS
#define GRID_BANDS 0  // the coarsest cascades whose slopes the grid carries
#endif
#ifndef CODE_MAX
#define CODE_MAX 255.0
#endif
#ifndef MOMENT_ZERO
#define MOMENT_ZERO 128.0
#endif
#ifndef MOMENT_SLOPE
#define MOMENT_SLOPE 127.0
#endif
uniform vec3 u_eye;
#include "grid.glsl"

uniform vec2 u_step;     // one grid step in grid units
uniform vec2 u_grid;     // cols, rows
uniform vec2 u_band[MAX_BANDS];    // (1 / tile metres, texels per metre)
uniform vec2 u_origin[MAX_BANDS];  // the eye's xy modulo each tile
uniform vec2 u_wind;     // downwind unit vector
uniform sampler2DArray u_geometry;  // per cascade: height, mipmapped (the mesh's)
#if FOAM
uniform sampler2D u_foam_a[MAX_BANDS];   // per cascade: a in each channel, mipmapped
uniform sampler2D u_foam_a2[MAX_BANDS];  // per cascade: a^2
uniform float u_foam_texels;       // texels per foam tile edge
#include "foam.glsl"

// one cascade's mean and variance of a over the footprint ``foot`` (metres) at ``rest``
void foam_band(sampler2D a_tex, sampler2D a2_tex, int i, vec2 rest, float foot,
               inout vec4 mu, inout vec4 var) {
    float lod = log2(foot * u_band[i].x * u_foam_texels);
    vec2 uv = (rest + u_origin[i]) * u_band[i].x;
    vec4 a = textureLod(a_tex, uv, lod);
    mu += a;
    var += max(textureLod(a2_tex, uv, lod) - a * a, 0.0);
}
#endif

// cascade i's height at tile coordinates uv, mip level lod
float height_at(int i, vec2 uv, float lod) {
    return textureLod(u_geometry, vec3(uv, float(i)), lod).r;
}

// one cascade's mean slope (wind frame) over the footprint ``foot``: at the mip level the sea
// pass would take (band_at: the nearest), the 4th-order central difference of that level's
// heights one texel apart (a wave of kd = 0.5 keeps 99.8 % of its slope; the box filter of a
// level commutes with the derivative)
vec2 slope_band(int i, vec2 rest, float foot) {
    float n = u_band[i].y / u_band[i].x;  // texels a tile edge
    float lod = clamp(floor(log2(foot * u_band[i].y) + 0.5), 0.0, log2(n));
    vec2 uv = (rest + u_origin[i]) * u_band[i].x;
    float d = exp2(lod) / n;
    vec2 ex = vec2(d, 0.0), ey = vec2(0.0, d);
    vec2 grad = vec2(
        8.0 * (height_at(i, uv + ex, lod) - height_at(i, uv - ex, lod))
            - (height_at(i, uv + 2.0 * ex, lod) - height_at(i, uv - 2.0 * ex, lod)),
        8.0 * (height_at(i, uv + ey, lod) - height_at(i, uv - ey, lod))
            - (height_at(i, uv + 2.0 * ey, lod) - height_at(i, uv - 2.0 * ey, lod)))
        / (12.0 * d) * u_band[i].x;  // (dh/dx, dh/dy) per metre
    return vec2(dot(grad, u_wind), dot(grad, vec2(-u_wind.y, u_wind.x)));
}

#if FOAM
layout(location = 0) out vec4 o_foam_z;  // each channel's z
#endif
#if GRID_BANDS > 0 && FOAM
layout(location = 1) out vec2 o_slope;  // mean slope along and across the wind, coarse cascades
#elif GRID_BANDS > 0
layout(location = 0) out vec2 o_slope;
#endif

void main() {
    vec2 g = (gl_FragCoord.xy - 0.5) / (u_grid - 1.0);
    vec2 rest = ground(g);
    float foot = max(distance(ground(g + vec2(u_step.x, 0.0)), rest),
                     distance(ground(g + vec2(0.0, u_step.y)), rest));
#if GRID_BANDS > 0
    vec2 slope = vec2(0.0);
    // samplers indexed by constants (GLSL 3.30): one line a cascade, unrolled
#define GRID_SLOPE(i) slope += slope_band(i, rest, foot);
#if GRID_BANDS > 0
    GRID_SLOPE(0)
#endif
#if GRID_BANDS > 1
    GRID_SLOPE(1)
#endif
#if GRID_BANDS > 2
    GRID_SLOPE(2)
#endif
#if GRID_BANDS > 3
    GRID_SLOPE(3)
#endif
#if GRID_BANDS > 4
    GRID_SLOPE(4)
#endif
#if GRID_BANDS > 5
    GRID_SLOPE(5)
#endif
#if GRID_BANDS > 6
    GRID_SLOPE(6)
#endif
#if GRID_BANDS > 7
    GRID_SLOPE(7)
#endif
    o_slope = slope;
#endif
#if FOAM
    vec4 mu = vec4(1.0);
    vec4 var = u_foam_floor2;
#define FOAM_GRID_BAND(i) foam_band(u_foam_a[i], u_foam_a2[i], i, rest, foot, mu, var);
#if BANDS > 0
    FOAM_GRID_BAND(0)
#endif
#if BANDS > 1
    FOAM_GRID_BAND(1)
#endif
#if BANDS > 2
    FOAM_GRID_BAND(2)
#endif
#if BANDS > 3
    FOAM_GRID_BAND(3)
#endif
#if BANDS > 4
    FOAM_GRID_BAND(4)
#endif
#if BANDS > 5
    FOAM_GRID_BAND(5)
#endif
#if BANDS > 6
    FOAM_GRID_BAND(6)
#endif
#if BANDS > 7
    FOAM_GRID_BAND(7)
#endif
    Foam f;
    f.mu = mu;
    f.var = var;
    o_foam_z = foam_z(f);
#endif
}
