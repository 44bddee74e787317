// Whitecaps (Dupuy & Bruneton 2012). Per cascade a mipmapped half-float texture array of the
// first-order Jacobian term a = lam (Dxx + Dyy) in FOAM_CHANNELS persistence channels and one of
// their squares (shading/foam.py says what each channel holds). The grid pass reads both at
// each grid point's footprint (grid_stats.frag): summed over cascades, the mean mu_m of
// J = 1 + a and its variance E[a^2] - E[a]^2 within the footprint, stored as each channel's
// z = (mu - eps) / sqrt(2 var), and hands the pixels the union of their probabilities as two
// values to interpolate (foam_grid_point). Where the mesh drew nothing (below the horizon past
// its last row) the footprint is the whole sea.
// NumPy twin: shading/foam.py (below, cover, mix, mix_lit, grid_point, from_grid).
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

// -- what the grid points hand the pixels (grid_stats.frag -> modern_shade.glsl grid_here) --
// A grid point's (W, rho) as two values the pixels interpolate bilinearly: the probit p with
// 1/2 erfc(p) = W (like each channel's z, near-linear in space across a patch's edge, so a
// small patch stays small, where interpolating W would smear it over every cell it touches),
// and rho / W (smooth: how old the foam is). A pixel then pays one erfc, not four and two pow.
// A pixel whose p is past FOAM_CLEAR has no foam (exactly); FOAM_NONE: a point with none at all.
#define FOAM_NONE 8.0
#ifndef SQRT_PI
#define SQRT_PI 1.7724538509055159  // (gl/shaders.py injects the shared value)
#endif

// the p with 1/2 erfc(p) = w, 0 < w < 1: Giles (2010)'s single-precision erfinv, refined by
// two Newton steps on foam_half_erfc itself so the round trip is exact to float precision
// (NumPy twin: shading/foam.py probit)
float foam_probit(float w) {
    float x = 1.0 - 2.0 * w;  // erf(p)
    float l = -log(4.0 * w * (1.0 - w));  // -log((1 - x)(1 + x)), precise for small w
    float p;
    if (l < 5.0) {
        l -= 2.5;
        p = 2.81022636e-08;
        p = 3.43273939e-07 + p * l;
        p = -3.5233877e-06 + p * l;
        p = -4.39150654e-06 + p * l;
        p = 0.00021858087 + p * l;
        p = -0.00125372503 + p * l;
        p = -0.00417768164 + p * l;
        p = 0.246640727 + p * l;
        p = 1.50140941 + p * l;
    } else if (l < 16.0) {  // (Giles' fit holds down to float's 1 - x: W ~ 3e-8)
        l = sqrt(l) - 3.0;
        p = -0.000200214257;
        p = 0.000100950558 + p * l;
        p = 0.00134934322 + p * l;
        p = -0.00367342844 + p * l;
        p = 0.00573950773 + p * l;
        p = -0.0076224613 + p * l;
        p = 0.00943887047 + p * l;
        p = 1.00167406 + p * l;
        p = 2.83297682 + p * l;
    } else {  // the tail: 2 W = exp(-p^2) / (p sqrt(pi)), solved by iteration
        p = sqrt(-log(2.0 * w));
        p = sqrt(-log(2.0 * SQRT_PI * w * p));
        p = sqrt(-log(2.0 * SQRT_PI * w * p));
    }
    p *= x;
    // (past p = 3, W < 1e-5, the erfc's absolute error is no longer small against W: Giles'
    // value stands, 1e-3 from the refined one at 3)
    float refine = p < 3.0 ? SQRT_PI : 0.0;
    for (int i = 0; i < 2; ++i)  // d/dp 1/2 erfc(p) = -exp(-p^2) / sqrt(pi)
        p += (foam_half_erfc(p) - w) * refine * exp(min(p * p, 9.0));
    return p;
}

// a grid point's (probit of W, rho / W) from its channels' z; where W is below float's
// resolution of 1 - W (1e-4), its small-W limits W = e_W sum w, rho / W = e_rho sum d w / W
vec2 foam_grid_point(vec4 z) {
    vec2 wr = foam_cover_z(z);
    vec4 w = clamp(vec4(foam_half_erfc(z.x), foam_half_erfc(z.y), foam_half_erfc(z.z),
                        foam_half_erfc(z.w)), 0.0, 1.0);
    float sw = dot(w, vec4(1.0));
    if (sw <= 0.0)
        return vec2(FOAM_NONE, 1.0);
    bool tiny = wr.x <= 1.0e-4;
    float cov = tiny ? u_foam_union.x * sw : wr.x;
    float ratio = tiny ? u_foam_union.y * dot(u_foam_decay, w) / cov : wr.y / wr.x;
    return vec2(min(foam_probit(clamp(cov, 1.0e-30, 1.0 - 1.0e-7)), FOAM_NONE), ratio);
}

// a pixel's (W, rho) from its interpolated (probit, rho / W): none past FOAM_CLEAR
vec2 foam_from_grid(vec2 g) {
    float cov = g.x > FOAM_CLEAR ? 0.0 : foam_half_erfc(g.x);
    return vec2(cov, cov * g.y);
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
