// Whitecaps (Dupuy & Bruneton 2012). Per cascade a mipmapped half-float texture array of the
// first-order Jacobian term a = lam (Dxx + Dyy) in FOAM_CHANNELS persistence channels and one of
// their squares (shading/foam.py says what each channel holds). The grid pass reads both at
// each grid point's footprint (grid_stats.frag): summed over cascades, the mean mu_m of
// J = 1 + a and its variance E[a^2] - E[a]^2 within the footprint, stored as each channel's
// z = (mu - eps) / sqrt(2 var); the sea pass takes the probabilities of the z interpolated to
// each pixel. Where the mesh drew nothing (below the horizon past its last row) the footprint
// is the whole sea.
// NumPy twin: shading/foam.py (below, cover, mix, mix_lit).
#define FOAM_CHANNELS 4

uniform vec4 u_foam_eps;     // threshold per channel
uniform vec4 u_foam_decay;   // brightness left in each channel's foam
uniform vec2 u_foam_union;   // exponents of the union: coverage, reflectance
uniform vec4 u_foam_floor2;  // smallest variance of J at a point (a crest's edge)
uniform vec4 u_foam_total;   // variance of J over the whole sea, per channel
uniform vec3 u_foam_light;   // albedo x (sun + sky irradiance) / pi, linear

struct Foam {
    vec4 mu;   // mean of J per channel
    vec4 var;  // variance of J per channel
};

Foam foam_start() {
    Foam f;
    f.mu = vec4(1.0);
    f.var = u_foam_floor2;
    return f;
}

// the whole sea's statistics: a footprint far larger than any wave
Foam foam_far() {
    Foam f;
    f.mu = vec4(1.0);
    f.var = u_foam_floor2 + u_foam_total;
    return f;
}

// erfc(x), x >= 0 (Abramowitz & Stegun 7.1.26, |error| < 1.5e-7)
float foam_erfc(float x) {
    float t = 1.0 / (1.0 + 0.3275911 * x);
    float poly = t * (0.254829592 + t * (-0.284496736 + t * (1.421413741
                 + t * (-1.453152027 + t * 1.061405429))));
    return poly * exp(-x * x);
}

// past FOAM_CLEAR (in sqrt(2) sigma) above the threshold a probability is below 1e-8: none
#define FOAM_CLEAR 3.9

// 1/2 erfc(z), any z
float foam_half_erfc(float z) {
    float h = 0.5 * foam_erfc(abs(z));
    return z >= 0.0 ? h : 1.0 - h;
}

// P(J < eps) for J ~ N(mu, var): 1/2 erfc((mu - eps) / sqrt(2 var))
float foam_below(float eps, float mu, float var) {
    return foam_half_erfc((mu - eps) * inversesqrt(2.0 * var));
}

// (coverage W, reflectance weight rho): the union of the channels' probabilities; nothing
// where every channel lies more than FOAM_CLEAR (in sqrt(2) sigma) above its threshold (its
// probability below 1e-8): most of the sea, which then skips the rest
// every channel's z = (mu - eps) / sqrt(2 var): what the grid points store (grid_stats.frag)
vec4 foam_z(Foam f) {
    return (f.mu - u_foam_eps) * inversesqrt(2.0 * f.var);
}

// from the channels' z (a pixel's: interpolated between grid points)
vec2 foam_cover_z(vec4 z) {
    if (all(greaterThan(z, vec4(FOAM_CLEAR))))
        return vec2(0.0);
    vec4 w = vec4(foam_half_erfc(z.x), foam_half_erfc(z.y), foam_half_erfc(z.z),
                  foam_half_erfc(z.w));
    w = clamp(w, 0.0, 1.0);
    vec4 o = 1.0 - w;
    vec4 d = 1.0 - u_foam_decay * w;
    float cov = 1.0 - pow(o.x * o.y * o.z * o.w, u_foam_union.x);
    float rho = 1.0 - pow(d.x * d.y * d.z * d.w, u_foam_union.y);
    return vec2(cov, rho);
}

vec2 foam_cover(Foam f) {
    return foam_cover_z(foam_z(f));
}

// L = (1 - W) L_sea + rho A E / pi: the foam hides the glitter and the sky it covers
vec3 foam_mix(vec3 sea, vec2 wr) {
    return (1.0 - wr.x) * sea + wr.y * u_foam_light;
}

// the foam as a rough diffuse layer on the surface of normal n: the sky's irradiance and the
// sun's through max(n.s, 0), so foam on a face turned to the sun is brighter than on one
// turned away (a layer lit as if flat everywhere reads as grey cut-outs pasted on the waves)
uniform vec3 u_foam_sky;      // albedo x E_sky / pi
uniform vec3 u_foam_sun;      // albedo x L_sun Omega / pi (0: no sun disc)
uniform vec3 u_foam_sun_dir;  // unit direction to the sun

vec3 foam_lit(vec3 n) {
    return u_foam_sky + u_foam_sun * max(dot(n, u_foam_sun_dir), 0.0);
}

vec3 foam_mix_lit(vec3 sea, vec2 wr, vec3 n) {
    return (1.0 - wr.x) * sea + wr.y * foam_lit(n);
}
