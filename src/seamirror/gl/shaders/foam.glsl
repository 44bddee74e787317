// Whitecaps (Dupuy & Bruneton 2012). Per cascade a mipmapped half-float texture array of the
// first-order Jacobian term a = lam (Dxx + Dyy) in FOAM_CHANNELS persistence channels and one of
// their squares (shading/foam.py says what each channel holds). The mesh pass reads both at
// each vertex's footprint: summed over cascades, the mean mu_m of J = 1 + a and its variance
// E[a^2] - E[a]^2 within the footprint, written per pixel for the sea pass. Where the mesh drew
// nothing (below the horizon past its last row) the footprint is the whole sea.
// NumPy twin: shading/foam.py (below, cover, mix).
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

// the z with 1/2 erfc(z) = w (erfinv(1 - 2w), Giles 2010's single-precision fit); FOAM_CLEAR
// and beyond for no foam at all. The grid points store it: between them the coverage is
// 1/2 erfc of its interpolation, an edge as sharp as the statistics' (a probability
// interpolated between grid points would smear a small patch over every cell it touches)
#define FOAM_NONE 8.0
float foam_probit(float w) {
    if (w <= 0.0) return FOAM_NONE;
    float x = clamp(1.0 - 2.0 * w, -0.9999999, 0.9999999);
    float v = -log((1.0 - x) * (1.0 + x));
    float p;
    if (v < 5.0) {
        v -= 2.5;
        p = 2.81022636e-08;
        p = 3.43273939e-07 + p * v;
        p = -3.5233877e-06 + p * v;
        p = -4.39150654e-06 + p * v;
        p = 0.00021858087 + p * v;
        p = -0.00125372503 + p * v;
        p = -0.00417768164 + p * v;
        p = 0.246640727 + p * v;
        p = 1.50140941 + p * v;
    } else {
        v = sqrt(v) - 3.0;
        p = -0.000200214257;
        p = 0.000100950558 + p * v;
        p = 0.00134934322 + p * v;
        p = -0.00367342844 + p * v;
        p = 0.00573950773 + p * v;
        p = -0.0076224613 + p * v;
        p = 0.00943887047 + p * v;
        p = 1.00167406 + p * v;
        p = 2.83297682 + p * v;
    }
    return p * x;
}

// (W, rho) from a grid point's (probit of W, rho / W) interpolated to a pixel
vec2 foam_unprobit(vec2 zr) {
    float w = zr.x >= FOAM_CLEAR ? 0.0 : foam_half_erfc(zr.x);
    return vec2(w, w * zr.y);
}

// (coverage W, reflectance weight rho): the union of the channels' probabilities; nothing
// where every channel lies more than FOAM_CLEAR (in sqrt(2) sigma) above its threshold (its
// probability below 1e-8): most of the sea, which then skips the rest
vec2 foam_cover(Foam f) {
    if (all(greaterThan((f.mu - u_foam_eps) * inversesqrt(2.0 * f.var), vec4(FOAM_CLEAR))))
        return vec2(0.0);
    vec4 w = vec4(foam_below(u_foam_eps.x, f.mu.x, f.var.x),
                  foam_below(u_foam_eps.y, f.mu.y, f.var.y),
                  foam_below(u_foam_eps.z, f.mu.z, f.var.z),
                  foam_below(u_foam_eps.w, f.mu.w, f.var.w));
    w = clamp(w, 0.0, 1.0);
    vec4 o = 1.0 - w;
    vec4 d = 1.0 - u_foam_decay * w;
    float cov = 1.0 - pow(o.x * o.y * o.z * o.w, u_foam_union.x);
    float rho = 1.0 - pow(d.x * d.y * d.z * d.w, u_foam_union.y);
    return vec2(cov, rho);
}

// L = (1 - W) L_sea + rho A E / pi: the foam hides the glitter and the sky it covers
vec3 foam_mix(vec3 sea, vec2 wr) {
    return (1.0 - wr.x) * sea + wr.y * u_foam_light;
}
