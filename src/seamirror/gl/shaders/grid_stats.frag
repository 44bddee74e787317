// The foam the modern sea's grid points carry for the sea pass, one texel a vertex (cols x
// rows), read bilinearly at each pixel's grid coordinate (modern_shade.glsl grid_here): summed
// over cascades, the mean of J = 1 + a and the variance of a over the vertex's footprint, per
// channel (foam.glsl), from the mipmapped channels and their squares, stored as each channel's
// z = (mu - eps) / sqrt(2 var) (foam.glsl foam_z), whose probabilities a pixel takes at the z
// interpolated to it (interpolating the probabilities instead would smear a small patch over
// every cell it touches: more foam than the sea has). GRID_BANDS: the coarse cascades' mean
// slope (grid_slope.glsl), which the mesh carries to the pixels.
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
#define GRID_BANDS 0
#endif
#ifndef FOAM_FIRST
#define FOAM_FIRST 0  // the coarsest cascades with no foam field (shading/foam.py FOLD_SHARE)
#endif
uniform vec3 u_eye;
#include "grid.glsl"

uniform vec2 u_step;     // one grid step in grid units
uniform vec2 u_grid;     // cols, rows
uniform vec2 u_band[MAX_BANDS];    // (1 / tile metres, texels per metre)
uniform vec2 u_origin[MAX_BANDS];  // the eye's xy modulo each tile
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

#if FOAM
layout(location = 0) out vec4 o_foam_z;  // each channel's z
#endif
#if GRID_BANDS > 0
#include "grid_slope.glsl"
uniform float u_grid_k2;  // half the coarse cascades' mean square wavenumber, rad^2/m^2
// the coarse cascades' mean slope (wind frame) and the share of their slope variance the
// point's footprint resolves, exp(-k^2 f^2 / 2)
layout(location = FOAM) out vec4 o_slope;
#endif

void main() {
    vec2 g = (gl_FragCoord.xy - 0.5) / (u_grid - 1.0);
    vec2 rest = ground(g);
    float foot = max(distance(ground(g + vec2(u_step.x, 0.0)), rest),
                     distance(ground(g + vec2(0.0, u_step.y)), rest));
#if GRID_BANDS > 0
    o_slope = vec4(grid_slope(rest, foot), exp(-u_grid_k2 * foot * foot), 0.0);
#endif
#if FOAM
    vec4 mu = vec4(1.0);
    vec4 var = u_foam_floor2;
    // foam field j is cascade FOAM_FIRST + j's
#define FOAM_GRID_BAND(j) foam_band(u_foam_a[j], u_foam_a2[j], FOAM_FIRST + j, rest, foot, mu, var);
#if BANDS - FOAM_FIRST > 0
    FOAM_GRID_BAND(0)
#endif
#if BANDS - FOAM_FIRST > 1
    FOAM_GRID_BAND(1)
#endif
#if BANDS - FOAM_FIRST > 2
    FOAM_GRID_BAND(2)
#endif
#if BANDS - FOAM_FIRST > 3
    FOAM_GRID_BAND(3)
#endif
#if BANDS - FOAM_FIRST > 4
    FOAM_GRID_BAND(4)
#endif
#if BANDS - FOAM_FIRST > 5
    FOAM_GRID_BAND(5)
#endif
#if BANDS - FOAM_FIRST > 6
    FOAM_GRID_BAND(6)
#endif
#if BANDS - FOAM_FIRST > 7
    FOAM_GRID_BAND(7)
#endif
    Foam f;
    f.mu = mu;
    f.var = var;
    o_foam_z = foam_z(f);
#endif
}
