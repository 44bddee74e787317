// The sun's glint on a sea of Gaussian facet slopes (twin of shading/glint.py): the Cox-Munk
// density of the slopes that reflect the sun into the eye, exact Fresnel, Smith masking and
// shadowing, the disc's size as extra slope covariance. Slopes are in the wind frame
// (u = downwind, c = 90 degrees anticlockwise of it).
#ifndef GLINT_GLSL  // included once however often it is named
#define GLINT_GLSL
#include "fresnel.glsl"

#ifndef PI
#define PI 3.141592653589793
#endif

// Abramowitz & Stegun 7.1.26 (|error| < 1.5e-7), x >= 0
float erfc_pos(float x) {
    float t = 1.0 / (1.0 + 0.3275911 * x);
    float p = t * (0.254829592 + t * (-0.284496736 + t * (1.421413741
                   + t * (-1.453152027 + t * 1.061405429))));
    return p * exp(-x * x);
}

// Smith's Lambda for Gaussian slopes: (exp(-v^2) - v sqrt(pi) erfc(v)) / (2 v sqrt(pi))
float smith_lambda(float v) {
    if (v > 4.0) return 0.0;  // below 1e-8
    v = max(v, 1.0e-4);
    return max((exp(-v * v) - v * sqrt(PI) * erfc_pos(v)) / (2.0 * v * sqrt(PI)), 0.0);
}

// Lambda of direction w (mean plane z = 0) on slopes of variance var (wind frame)
float lambda_of(vec3 w, vec2 wind, vec2 var) {
    float rho = length(w.xy);
    if (rho < 1.0e-6) return 0.0;  // straight down or up: nothing masks
    vec2 a = vec2(dot(w.xy, wind), dot(w.xy, vec2(-wind.y, wind.x))) / rho;
    float s2 = max(dot(a * a, var), 1.0e-12);
    float mu = clamp(w.z, -1.0, 1.0);
    return smith_lambda(mu / sqrt(2.0 * s2 * max(1.0 - mu * mu, 1.0e-12)));
}

// slope (wind frame) of the facet that reflects direction L into direction E: the halfway
// vector's slope, -(L + E).xy / (L + E).z (its length cancels)
vec2 facet_slope(vec3 L, vec3 E, vec2 wind) {
    vec3 s = L + E;
    vec2 z = -s.xy / s.z;
    return vec2(dot(z, wind), dot(z, vec2(-wind.y, wind.x)));
}

// (xx, xy, yy) covariance of facet slopes over a uniform disc of angular radius r around L,
// from the slope's derivative along two unit directions e across the disc: moving L by de
// moves z = -s.xy / s.z (s = L + E) by -(e.xy + z e.z) / s.z de (first order: the disc is
// 0.27 degrees); the same arithmetic as a finite difference, without its three normalisations
vec3 disc_covariance(vec3 L, vec3 E, vec2 wind, float r) {
    vec3 e1 = cross(L, vec3(0.0, 0.0, 1.0));
    e1 = length(e1) > 1.0e-6 ? normalize(e1) : vec3(1.0, 0.0, 0.0);
    vec3 e2 = cross(L, e1);
    vec3 s = L + E;
    vec2 z = -s.xy / s.z;
    vec2 g1 = -(e1.xy + z * e1.z) / s.z;  // world-frame derivatives
    vec2 g2 = -(e2.xy + z * e2.z) / s.z;
    vec2 across = vec2(-wind.y, wind.x);
    vec2 j1 = vec2(dot(g1, wind), dot(g1, across));
    vec2 j2 = vec2(dot(g2, wind), dot(g2, across));
    float v = 0.25 * r * r;  // per-axis variance of a uniform disc
    return v * vec3(j1.x * j1.x + j2.x * j2.x, j1.x * j1.y + j2.x * j2.y,
                    j1.y * j1.y + j2.y * j2.y);
}

// The slope density at the facet that mirrors L into E: the Gaussian of mean slope `mean` and
// covariance diag(var) + the disc's of radius r (wind frame)
float lobe_density(vec3 L, vec3 E, vec2 wind, vec2 mean, vec2 var, float r) {
    vec2 d = facet_slope(L, E, wind) - mean;
    vec3 c = disc_covariance(L, E, wind, r) + vec3(var.x, 0.0, var.y);
    float det = max(c.x * c.z - c.y * c.y, 1.0e-30);
    float q = (c.z * d.x * d.x - 2.0 * c.y * d.x * d.y + c.x * d.y * d.y) / det;
    return exp(-0.5 * q) / (2.0 * PI * sqrt(det));
}

// Reflected sun radiance per unit sun radiance: E_sun F p / (4 E_z h_z^4 (1 + Lambda_L + Lambda_E))
// with p the Gaussian of mean slope `mean` and covariance diag(var) + the disc's; Smith's
// Lambda from the whole sea's slope variance `var_total` (lambda_l: the sun's, the same for
// every pixel); `solid` the disc's solid angle.
float sun_lobe(vec3 L, vec3 E, vec2 wind, vec2 mean, vec2 var, vec2 var_total, float lambda_l,
               float r, float solid, float ior) {
    if (L.z <= 0.0 || E.z <= 0.0) return 0.0;
    vec3 h = normalize(L + E);
    float p = lobe_density(L, E, wind, mean, var, r);
    float f = fresnel(dot(h, L), ior);
    float masking = 1.0 + lambda_l + lambda_of(E, wind, var_total);
    float hz2 = h.z * h.z;
    return solid * f * p / (4.0 * E.z * hz2 * hz2 * masking);
}

// The circumsolar sky (shading/circumsolar.py) reflected through the same facet lobe: rings
// about the sun of irradiance u_ring_irradiance and per-axis angular variance
// u_ring_variance, each a Gaussian in direction, whose slope covariance J s2 J^T (J the
// disc's Jacobian: disc_covariance of a disc of radius 2 is J J^T) adds to the facets'
#ifndef CIRCUMSOLAR_RINGS
#define CIRCUMSOLAR_RINGS 4  // shading/circumsolar.py RINGS
#endif
uniform vec3 u_ring_irradiance[CIRCUMSOLAR_RINGS];
uniform float u_ring_variance[CIRCUMSOLAR_RINGS];

// F(h.E) / h_z^4 of the facet of slope g (wind frame): the part of the facet weight that
// follows the facet
float ring_facet_weight(vec2 g, vec2 wind, vec3 E, float ior) {
    vec2 s = g.x * wind + g.y * vec2(-wind.y, wind.x);
    vec3 h = normalize(vec3(-s, 1.0));
    float hz2 = h.z * h.z;
    return fresnel(dot(h, E), ior) / (hz2 * hz2);
}

// the facet weight F / h_z^4 is taken where the ring's and the facets' Gaussians overlap (the
// slope mean + var C^-1 d, C their summed covariance), not at the slope mirroring the sun's
// centre: near grazing a ring wide in slope reaches pixels whose sun-mirroring facet is steep
// (slopes of 2-5, h_z^4 ~ 1/400) although the facets that carry its light are near the mean
vec3 circumsolar_glint(vec3 L, vec3 E, vec2 wind, vec2 mean, vec2 var, vec2 var_total,
                       float lambda_l, float ior) {
    if (L.z <= 0.0 || E.z <= 0.0) return vec3(0.0);
    float g = 1.0 / (4.0 * E.z * (1.0 + lambda_l + lambda_of(E, wind, var_total)));
    vec2 d = facet_slope(L, E, wind) - mean;
    vec3 jj = disc_covariance(L, E, wind, 2.0);
    vec3 sum = vec3(0.0);
    for (int i = 0; i < CIRCUMSOLAR_RINGS; ++i) {
        vec3 c = jj * u_ring_variance[i] + vec3(var.x, 0.0, var.y);
        float det = max(c.x * c.z - c.y * c.y, 1.0e-30);
        vec2 cd = vec2(c.z * d.x - c.y * d.y, c.x * d.y - c.y * d.x) / det;  // C^-1 d
        sum += u_ring_irradiance[i] * (exp(-0.5 * dot(d, cd)) / (2.0 * PI * sqrt(det))
               * ring_facet_weight(mean + var * cd, wind, E, ior));
    }
    return g * sum;
}
#endif
