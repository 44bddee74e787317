// Sparkles: the residual's facets counted, not averaged (twin of shading/sparkle.py; the model
// is described there). It includes glint.glsl (facet_slope, disc_covariance): include this
// file instead of that one.
#include "glint.glsl"

#ifndef PI
#define PI 3.141592653589793
#endif
#ifndef SPARKLE_MAX_COUNT
#define SPARKLE_MAX_COUNT 64  // SPARKLE.max_count
#endif
#ifndef SPARKLE_NORMAL_FROM
#define SPARKLE_NORMAL_FROM 24.0  // SPARKLE.normal_from
#endif

uniform vec4 u_facet;         // facet edge l (m), lattice period (m), log2 near / far facets
uniform vec2 u_facet_origin;  // the eye's xy on the drifting lattice, modulo its period
uniform ivec2 u_facet_tile;   // which period of the lattice holds the eye, modulo 2^16
uniform int u_facet_salt;     // the sea's seed: another sea, other facets

uint sparkle_pcg(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

// uniform in [0, 1) of lattice cell c at `level` (levels >= 100: the facets' own slopes)
float cell_uniform(ivec2 c, int level) {
    uint h = sparkle_pcg(uint(c.x) + sparkle_pcg(uint(c.y)
                         + sparkle_pcg(uint(level) + uint(u_facet_salt))));
    return float(h >> 8u) * (1.0 / 16777216.0);
}

// lattice coordinates (in facets, [0, period / l)) of the sea point `offset` from the eye
vec2 facet_coords(vec2 offset) {
    return mod(offset + u_facet_origin, u_facet.y) / u_facet.x;
}

// the count's lattice cell (`size` facets an edge) holding the sea point `offset` from the eye,
// numbered across the lattice's periods (modulo 2^16 of them): cells taken modulo the period
// would give the whole sea (2048 / size)^2 counts, and a frame that sees the period repeated
// would repeat their sampling error instead of averaging it away
ivec2 count_cell(vec2 offset, float size) {
    vec2 f = offset + u_facet_origin;
    vec2 tile = floor(f / u_facet.y);
    float per = u_facet.y / u_facet.x / size;  // cells a period (a power of two)
    vec2 inner = min(floor((f - tile * u_facet.y) / u_facet.x / size), per - 1.0);
    return ivec2(inner) + ((u_facet_tile + ivec2(tile)) & 0xFFFF) * int(per + 0.5);
}

// weight of the counted facets for a footprint of n facets (1 near, 0 far)
float facet_handover(float n) {
    return clamp((u_facet.w - log2(max(n, 1.0e-30))) / (u_facet.w - u_facet.z), 0.0, 1.0);
}

// facets a pixel holds: its footprint on the mean plane, (r alpha)^2 / |V_z|
float footprint_facets(float r, float vz, float pixel_angle) {
    float across = r * pixel_angle;
    return across * across / max(abs(vz), 1.0e-6) / (u_facet.x * u_facet.x);
}

// the inverse CDF of Poisson(lam) at u, term by term; past SPARKLE_NORMAL_FROM expected
// facets its normal limit lam + sqrt(lam) z(u) (z: the logistic quantile scaled to unit
// variance, continuous in u), where the terms would run past SPARKLE_MAX_COUNT
float poisson_count(float u, float lam) {
    if (lam > SPARKLE_NORMAL_FROM) {
        float z = 0.5513289 * log(max(u, 1.0e-7) / max(1.0 - u, 1.0e-7));  // sqrt(3) / pi
        return max(lam + sqrt(lam) * z, 0.0);
    }
    float term = exp(-lam);
    float cdf = term;
    float k = 0.0;
    for (int i = 1; i <= SPARKLE_MAX_COUNT; ++i) {
        if (u < cdf) break;
        k += 1.0;
        term *= lam / float(i);
        cdf += term;
    }
    return k;
}

// chance that one facet of slope mean + N(0, var) (wind frame) mirrors the disc of radius r
// (solid angle `solid`) from L into E: the lobe's density times the disc's slope-space area
float facet_probability(vec3 L, vec3 E, vec2 wind, vec2 mean, vec2 var, float r, float solid) {
    vec3 h = normalize(L + E);
    return lobe_density(L, E, wind, mean, var, r) * solid / (4.0 * dot(h, L) * h.z * h.z * h.z);
}

// facets a footprint of n facets, `across` facets wide and n / across long along the view's
// azimuth `dir` (unit, world xy), overlaps: those inside it and those its edges cut. For a
// rectangle at angle theta to the lattice, placed at random, the mean is its Minkowski sum
// with one facet: n + (across + along)(|cos theta| + |sin theta|) + 1 (1: a footprint inside
// one facet sees that facet)
float facets_overlapped(float n, float across, vec2 dir) {
    float a = max(across, 1.0e-6);
    return n + (a + n / a) * (abs(dir.x) + abs(dir.y)) + 1.0;
}

// the factor (mean 1) by which the counted facets of a footprint of n facets, `across` facets
// wide, at the sea point `offset` from the eye scale the smooth lobe, each facet lit with
// probability p; 1 where the lobe has taken over. The count is Poisson(m p), m the facets the
// footprint overlaps (facets_overlapped): a lit facet its edge cuts lights the pixel too, with
// the part of it inside, so the pixel is the lobe times k / (m p) (each lit facet's mean part
// n / m of a whole one); its uniform the hash of the lattice cell (2^l facets, the first as wide
// as the pixel) holding the point: the lattice drifts a fraction of a cell a frame, so a pixel
// keeps its cell and its count
float sparkle(vec2 offset, float n, float across, float p) {
    float w = facet_handover(n);
    if (w <= 0.0 || p <= 0.0) return 1.0;
    float size = exp2(max(ceil(log2(max(across, 1.0))), 0.0));
    ivec2 c = count_cell(offset, size);
    float len = length(offset);
    vec2 dir = len > 0.0 ? offset / len : vec2(1.0, 0.0);
    float lam = facets_overlapped(n, across, dir) * p;
    float k = poisson_count(cell_uniform(c, int(log2(size) + 0.5)), lam) / lam;
    return mix(1.0, k, w);
}

// a facet's own residual slope (wind frame): a Gaussian of variance var, fixed per facet
vec2 facet_residual(vec2 f, vec2 var) {
    ivec2 c = ivec2(floor(f));
    float u1 = max(cell_uniform(c, 100), 1.0e-7);
    float u2 = cell_uniform(c, 101);
    return sqrt(-2.0 * log(u1)) * vec2(cos(2.0 * PI * u2), sin(2.0 * PI * u2)) * sqrt(var);
}
