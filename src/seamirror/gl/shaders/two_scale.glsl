// The sun's glint on a two-scale sea (twin of shading/two_scale.py): the ripples beyond the
// bump band (u_residual) ride on the longer slopes the footprint filtered away, so they are
// masked and shadowed at the eye's and the sun's angles to the patch they ride on, not to the
// mean plane (the reference: its traced patches, the residual's Smith in the patch's frame).
// The patch under the glint facet is Gaussian given the facet's slope: mean
// m + B / (B + r) (zeta - m), covariance B r / (B + r) per wind axis; its expectation of the
// residual's Smith factor by a 5-point sigma set. The longer unresolved slopes hide what the
// resolved normal shows (Smith's masking of B); the sun's shadowing by them is left out, as the
// reference traces no shadow rays.
#ifndef TWO_SCALE_GLSL
#define TWO_SCALE_GLSL
#include "glint.glsl"
#ifndef CUT_Q
#define CUT_Q 27.631  // -2 ln 1e-6 (shading/two_scale.py CUT_Q)
#endif

// Smith's Lambda of Gaussian slopes by Walter et al.'s (2007) rational fit (within 1 % of G1;
// no exp or erfc, five points a pixel), v = mu / sqrt(2 s2 (1 - mu^2))
float lambda_fit(float v) {
    v = max(v, 1.0e-4);
    return v < 1.6 ? (1.0 - 1.259 * v + 0.396 * v * v) / (3.535 * v + 2.181 * v * v) : 0.0;
}

// 1 / sqrt(2 s2), s2 the slopes' variance var (wind frame) along w's azimuth: Lambda at cosine
// mu to a patch is lambda_fit(mu k / sqrt(1 - mu^2)), k the same for every patch
float lambda_scale(vec3 w, vec2 wind, vec2 var) {
    float rho = length(w.xy);
    vec2 a = rho > 1.0e-6 ? vec2(dot(w.xy, wind), dot(w.xy, vec2(-wind.y, wind.x))) / rho
                          : vec2(0.70710678);
    return inversesqrt(2.0 * max(dot(a * a, var), 1.0e-12));
}

float patch_lambda_k(float mu, float k) {
    return lambda_fit(mu * k * inversesqrt(max(1.0 - mu * mu, 1.0e-12)));
}

// Smith's Lambda at cosine mu to a patch, the slopes' variance var (wind frame) taken along w's
// azimuth
float patch_lambda(float mu, vec3 w, vec2 wind, vec2 var) {
    return patch_lambda_k(mu, lambda_scale(w, wind, var));
}

// the unit normal of slope g given in the wind frame
vec3 wind_slope_normal(vec2 g, vec2 wind) {
    vec2 s = g.x * wind + g.y * vec2(-wind.y, wind.x);
    return normalize(vec3(-s, 1.0));
}

// the masking-shadowing factor of the glint facet mirroring L into E (replaces
// 1 / (1 + Lambda_L + Lambda_E)): mean, var the pixel's resolved slope and unresolved variance,
// residual the part of var the ripples hold
float two_scale_shadowing(vec3 L, vec3 E, vec2 wind, vec2 mean, vec2 var, vec2 residual) {
    vec2 r = max(residual, 1.0e-12);
    vec2 big = max(var - residual, 0.0);
    vec2 share = big / (big + r);
    vec2 g0 = mean + share * (facet_slope(L, E, wind) - mean);
    vec2 sd = 1.7320508 * sqrt(share * r);  // sqrt(3) sigma of the patch's slope
    float ke = lambda_scale(E, wind, r), kl = lambda_scale(L, wind, r);
    float sum = 0.0;
    for (int i = 0; i < 5; ++i) {
        vec2 o = i == 0 ? vec2(0.0) : (i < 3 ? vec2(i == 1 ? 1.0 : -1.0, 0.0)
                                            : vec2(0.0, i == 3 ? 1.0 : -1.0));
        vec3 n = wind_slope_normal(g0 + o * sd, wind);
        float mv = dot(E, n), ml = dot(L, n);
        if (mv > 0.0 && ml > 0.0)
            sum += (i == 0 ? 1.0 / 3.0 : 1.0 / 6.0)
                   / (1.0 + patch_lambda_k(mv, ke) + patch_lambda_k(ml, kl));
    }
    float mn = max(dot(E, wind_slope_normal(mean, wind)), 0.0);
    return sum / (1.0 + patch_lambda(mn, E, wind, big));
}

// the patch's projected area per unit of the mean plane, E.N / N_z (N: the resolved normal):
// the glint is the radiance of the patch the pixel shows, as the reference traces it
float patch_area(vec3 E, vec2 mean, vec2 wind) {
    vec3 n = wind_slope_normal(mean, wind);
    return max(dot(E, n), 1.0e-3) / n.z;
}

// whether the glint reaches this pixel: the facet slope within q = d^T var^-1 d <= CUT_Q of the
// mean (1e-6 of the lobe's peak; the disc's own spread, ~1e-6 of the slopes' variance, left out)
bool two_scale_reach(vec3 L, vec3 E, vec2 wind, vec2 mean, vec2 var) {
    if (L.z <= 0.0 || E.z <= 0.0) return false;
    vec2 dz = facet_slope(L, E, wind) - mean;
    return dot(dz * dz, 1.0 / max(var, 1.0e-12)) <= CUT_Q;
}

// reflected sun radiance per unit sun radiance: E_sun F p S / (4 (E.N / N_z) h_z^4), S the
// two-scale factor (two_scale_shadowing), 0 past 1e-6 of the lobe's peak
float two_scale_lobe(vec3 L, vec3 E, vec2 wind, vec2 mean, vec2 var, float shadow, float r,
                     float solid, float ior) {
    if (!two_scale_reach(L, E, wind, mean, var)) return 0.0;
    vec3 h = normalize(L + E);
    float p = lobe_density(L, E, wind, mean, var, r);
    float hz2 = h.z * h.z;
    return solid * fresnel(dot(h, L), ior) * p * shadow
           / (4.0 * patch_area(E, mean, wind) * hz2 * hz2);
}

#endif
