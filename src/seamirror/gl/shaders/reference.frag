// The reference: one stratified, jittered sample per pixel per draw, traced against every mode
// of the sea (NumPy twin of the surface: reference/surface.py; of the shading:
// reference/shading.py). Draws accumulate with additive blending into float targets.
#include "polar.glsl"
#include "foam.glsl"
#include "foam_detail.glsl"
// the facets (sparkle.glsl includes glint.glsl and fresnel.glsl)
#include "sparkle.glsl"
#include "earth.glsl"
#include "aerial.glsl"
#include "disc.glsl"
#include "crest.glsl"

#ifndef MAX_BANDS
#define MAX_BANDS 8
#endif
#ifndef TWO_PI
#define TWO_PI 6.283185307179586
#endif
#ifndef SQRT_PI
#define SQRT_PI 1.7724538509055159
#endif

uniform sampler2DArray u_geo;  // layer 2c: (h, dx, dy, hx); 2c + 1: (hy, dxx, dyy, dxy)
uniform sampler2D u_bump;      // (h, hx, hy)
uniform sampler2D u_env;       // linear polar map, RGB32F, GL order
uniform sampler2D u_env_sky;   // the same without the stars (the sky seen directly)
uniform int u_ncas;
uniform float u_tile[MAX_BANDS];
uniform float u_half[MAX_BANDS];  // half a texel in texture units: texel i sits at x = i L / m
uniform int u_has_bump;
uniform float u_bump_tile;
uniform float u_bump_half;
uniform float u_chop;
uniform int u_chop_iter;
// step bounds per band, sorted by 2A / L ascending (the order in which bands saturate)
uniform int u_nb;
uniform float u_two_a[MAX_BANDS];
uniform float u_lip[MAX_BANDS];
uniform float u_hmax;
uniform int u_max_steps;
uniform int u_max_steps2;  // the same for reflected rays (out of steps: not hit)
uniform vec2 u_relax;  // x: within x eps of the surface, steps grow y times
uniform int u_bisect;
uniform vec2 u_eps;  // "near the surface": within eps.x + eps.y * t of it (metres)

uniform float u_k;
uniform float u_ior;
uniform vec3 u_sun;      // unit direction to the sun
uniform vec3 u_sun_rad;  // mean radiance of the analytic disc (0: none, or in the texels)
uniform float u_sun_cos; // cos of the disc's angular radius
uniform float u_sun_omega;  // the solid angle of the disc's part above the sea horizon
uniform vec3 u_sun_strips[DISC_STRIPS];  // the disc's radiance by strips, lower limb first
uniform float u_sigma2;  // residual slope variance per axis (0: a perfect mirror facet)
uniform vec2 u_res;      // the residual's slope variance along / across the wind
uniform vec2 u_wind;     // downwind unit vector
uniform float u_pixel_angle;  // radians per pixel (vertical), as modern's
uniform float u_disc_sigma2;  // the disc's own spread in slope space, per axis
uniform vec3 u_water;    // W: light from the water body
uniform int u_secondary; // 1: reflected rays are traced against the sea too
uniform int u_facets;    // 1: residual facets weighted by their visible area (Smith masking)
uniform int u_foam_on;   // 1: whitecaps (the modern pipeline's foam field, in float)
uniform sampler2DArray u_foam_tex;     // layer j: cascade u_foam_first + j's a, 4 channels
uniform float u_foam_half[MAX_BANDS];  // half a texel of the foam tiles
uniform int u_foam_first;  // the coarsest cascades with no foam field (foam.py FOLD_SHARE)

uniform vec3 u_eye;
uniform vec3 u_fwd;
uniform vec3 u_right;
uniform vec3 u_up;
uniform vec2 u_tan;      // tan of the half field of view, x and y
uniform vec2 u_size;
uniform int u_sample;
uniform ivec2 u_strata;  // nx, ny: sample i sits in stratum (i % nx, i / nx)
uniform uint u_seed;
uniform int u_jitter;    // 0: every sample through the pixel centre (tests)

layout(location = 0) out vec4 o_rad;  // radiance, alpha 1 (the sample count)
layout(location = 1) out vec4 o_sun;  // the sun's reflected radiance; alpha the hit distance
layout(location = 2) out vec4 o_sky;  // a ray that misses the sea: its radiance, alpha 1

uint pcg(uint v) {
    uint state = v * 747796405u + 2891336453u;
    uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
    return (word >> 22u) ^ word;
}

uint g_rng;
float rnd() {
    g_rng = pcg(g_rng);
    return float(g_rng >> 8u) * (1.0 / 16777216.0);
}

vec4 geo(vec2 xy, int c, int half_) {
    return texture(u_geo, vec3(xy / u_tile[c] + u_half[c], float(2 * c + half_)));
}

// height over world point xy; x0: the rest point whose choppy displacement lands there
float height(vec2 xy, out vec2 x0) {
    x0 = xy;
    float h = 0.0;
    for (int it = 0; it <= u_chop_iter; ++it) {
        vec2 d = vec2(0.0);
        h = 0.0;
        for (int c = 0; c < u_ncas; ++c) {
            vec3 t = geo(x0, c, 0).xyz;
            h += t.x;
            d += t.yz;
        }
        if (it == u_chop_iter || u_chop == 0.0) break;
        x0 = xy - u_chop * d;
    }
    if (u_has_bump == 1) h += texture(u_bump, xy / u_bump_tile + u_bump_half).x;
    return h;
}

vec3 normal_at(vec2 xy, vec2 x0) {
    float hx = 0.0, hy = 0.0, dxx = 0.0, dyy = 0.0, dxy = 0.0;
    for (int c = 0; c < u_ncas; ++c) {
        vec4 a = geo(x0, c, 0);
        vec4 b = geo(x0, c, 1);
        hx += a.w;
        hy += b.x;
        dxx += b.y;
        dyy += b.z;
        dxy += b.w;
    }
    dxx *= u_chop;
    dyy *= u_chop;
    dxy *= u_chop;
    vec3 n = vec3(dxy * hy - hx * (1.0 + dyy), hx * dxy - (1.0 + dxx) * hy,
                  (1.0 + dxx) * (1.0 + dyy) - dxy * dxy);
    vec2 g = -n.xy / n.z;
    if (u_has_bump == 1) g += texture(u_bump, xy / u_bump_tile + u_bump_half).yz;
    return normalize(vec3(-g, 1.0));
}

// the sea's height over world point xy below the eye's horizontal plane: the waves on the
// mean surface (the round Earth's when CURVED: it drops sea_drop from the eye's foot)
float sea_height(vec2 xy, out vec2 x0) {
#if CURVED
    return height(xy, x0) - sea_drop(xy - u_eye.xy);
#else
    return height(xy, x0);
#endif
}

// the longest step along a ray (vertical rate dz < 0, horizontal rate q) that provably stays
// above the surface from a point f above it: band c changes by at most min(2 A_c, L_c q s)
float safe_step(float f, float dz, float q) {
    float lin = 0.0;
    for (int c = 0; c < u_nb; ++c) lin += u_lip[c];
    float sat = 0.0;
    float best = 0.0;
    for (int j = 0; j <= u_nb; ++j) {
        float rate = -dz + lin * q;
        if (rate > 0.0) best = max(best, (f - sat) / rate);
        if (j < u_nb) {
            sat += u_two_a[j];
            lin -= u_lip[j];
        }
    }
    return best;
}

// first hit of o + t d with the sea (t < 0: none); x0 of the hit point returned. Steps of
// safe_step never cross the surface; within u_relax.x eps of it they grow u_relax.y times until
// one lands below, and that step is bisected (u_bisect halvings) back to the crossing.
float march(vec3 o, vec3 d, float t_max, int steps, float eps_scale, out vec2 x0) {
    x0 = o.xy;
    float t = 0.0;
#if CURVED
    // every crest lies below z = u_hmax - c |xy - eye|^2: march only where the ray is under
    // that bound (a ray that never gets under it misses the sea: above the horizon)
    vec3 rel = o - vec3(u_eye.xy, u_hmax);
    float qa = u_curv * dot(d.xy, d.xy);
    float qb = 2.0 * u_curv * dot(rel.xy, d.xy) + d.z;
    float qc = u_curv * dot(rel.xy, rel.xy) + rel.z;
    float disc = qb * qb - 4.0 * qa * qc;
    if (disc < 0.0) return -1.0;
    float qq = -0.5 * (qb - sqrt(disc));  // qb < 0 where it matters: no cancellation
    if (qc > 0.0) {  // above the bound: enter at the near root
        if (qb >= 0.0) return -1.0;
        t = qc / qq;
    }
    if (qa > 0.0) t_max = min(t_max, qq / qa);  // out through the far root
#else
    if (d.z >= 0.0 && o.z >= u_hmax) return -1.0;
    if (o.z > u_hmax) t = (o.z - u_hmax) / -d.z;  // the slab above every crest
#endif
    float q = length(d.xy);
    float t_prev = t;
    for (int i = 0; i < steps; ++i) {
        vec3 p = o + t * d;
        if (p.z > u_hmax && d.z >= 0.0) return -1.0;
        if (t > t_max) return -1.0;
        float f = p.z - sea_height(p.xy, x0);
        float eps = eps_scale * (u_eps.x + u_eps.y * t);
        if (f < 0.0 && i > 0) {
            float a = t_prev, b = t;
            for (int k = 0; k < u_bisect; ++k) {
                float mid = 0.5 * (a + b);
                vec3 pm = o + mid * d;
                if (pm.z - sea_height(pm.xy, x0) > 0.0) a = mid; else b = mid;
            }
            t = 0.5 * (a + b);
            vec3 pm = o + t * d;
            height(pm.xy, x0);
            return t;
        }
        // close to the surface the safe step creeps: stride on (at least as far as from eps
        // above) until a step lands below, then bisect; f < 0 on the first step: underwater
        if (f < 0.0) return t;
        float s = f < u_relax.x * eps ? u_relax.y * safe_step(max(f, eps), d.z, q)
                                      : safe_step(f, d.z, q);
        t_prev = t;
        t += s;
    }
    return d.z < 0.0 ? t : -1.0;  // out of steps: a downward ray is nearly there
}

vec3 env(vec3 d) {
    vec2 uv = polar_uv(d, u_k) - 0.5;
    float r = length(uv);
    if (r > 0.499) uv *= 0.499 / r;  // beyond the inscribed circle: its edge
    return texture(u_env, uv + 0.5).rgb;
}

vec3 env_sky(vec3 d) {  // the sky seen directly: its stars are points, added after the trace
    vec2 uv = polar_uv(d, u_k) - 0.5;
    float r = length(uv);
    if (r > 0.499) uv *= 0.499 / r;
    return texture(u_env_sky, uv + 0.5).rgb;
}

vec3 sun_disc(vec3 d) {
    return dot(d, u_sun) >= u_sun_cos
        ? disc_strip(d, vec4(u_sun, acos(u_sun_cos)), u_sun_strips) : vec3(0.0);
}

// Smith's Lambda for Gaussian slopes of variance s2 per axis, at cosine mu from the normal
float smith_lambda(float mu, float s2) {
    float v = mu / sqrt(2.0 * s2 * max(1.0 - mu * mu, 1e-12));
    if (v > 10.0) return 0.0;
    return (exp(-v * v) - v * SQRT_PI * erfc_pos(v)) / (2.0 * v * SQRT_PI);
}

// the resolved facet's tangent frame: t1 downwind (u_wind tilted onto it), t2 across
void wind_frame(vec3 n, out vec3 t1, out vec3 t2) {
    vec3 w = vec3(u_wind, 0.0);
    t1 = normalize(w - n * dot(w, n));
    t2 = cross(n, t1);
}

// a residual facet's weight, slope drawn from its Gaussian (mt: its unnormalised normal about
// the resolved n): the eye sees it in proportion to its projected area, e.mt, whose mean over
// the slopes is e.n (1 + Lambda) (Smith); 1 without u_facets, or where n faces away
float facet_weight(vec3 e, vec3 n, vec3 mt, float s2) {
    float cv = dot(e, n);
    if (u_facets == 0 || cv <= 0.0) return 1.0;
    return max(dot(e, mt), 0.0) / (cv * (1.0 + smith_lambda(cv, s2)));
}

// a shading normal the eye cannot see, bent to its grazing plane (cosine VISIBLE_COS). The traced
// height is hit from above, so its own normal faces the ray; the shading normals (the chop's
// folds, the sub-bump gradients) can face away near the horizon. A facet facing away has no
// projected area: the eye sees none of it, and shading it as a mirror (F = 1, weight 1) counted
// light from facets no one sees. modern clamps E.N to 0 and averages the visible facets there
// (facets.glsl); this is the same: the residual facets about the bent normal, weighted by their
// projected area with Smith's masking, are the visible-normal expectation at grazing.
const float VISIBLE_COS = 1.0e-3;
vec3 visible_normal(vec3 n, vec3 e) {
    float c = dot(e, n);
    if (c >= VISIBLE_COS) return n;
    vec3 t = n - c * e;  // n across the eye
    float len = length(t);
    vec3 g = len > 1.0e-6 ? t / len : vec3(0.0, 0.0, 1.0);
    return normalize(g * sqrt(1.0 - VISIBLE_COS * VISIBLE_COS) + VISIBLE_COS * e);
}

void frame_of(vec3 n, out vec3 t1, out vec3 t2) {
    vec3 a = abs(n.z) < 0.999 ? vec3(0.0, 0.0, 1.0) : vec3(1.0, 0.0, 0.0);
    t1 = normalize(cross(a, n));
    t2 = cross(n, t1);
}

void main() {
    ivec2 pix = ivec2(gl_FragCoord.xy);
    g_rng = pcg(uint(pix.x) * 7919u + uint(pix.y) * 104729u + u_seed)
            ^ pcg(uint(u_sample) * 2654435761u + 12345u);
    vec2 j = vec2(0.5);
    if (u_jitter == 1) {
        vec2 cell = vec2(float(u_sample % u_strata.x), float(u_sample / u_strata.x));
        j = (cell + vec2(rnd(), rnd())) / vec2(u_strata);
    }
    vec2 ndc = (vec2(pix) + j) / u_size * 2.0 - 1.0;  // y grows up; the readback flips rows
    vec3 d = normalize(u_fwd + ndc.x * u_tan.x * u_right + ndc.y * u_tan.y * u_up);

    vec2 x0;
    float t = march(u_eye, d, 1.0e7, u_max_steps, 1.0, x0);
    if (t < 0.0) {
#if CURVED
        // between the horizontal and the dipped horizon: the horizon's sky
        if (d.z < 0.0) d = normalize(vec3(d.xy, 0.0));
#endif
        o_rad = vec4(env_sky(d) + sun_disc(d), 1.0);
        o_sun = vec4(0.0);
        o_sky = o_rad;  // the sky part of the pixel, held for display as modern holds it
        return;
    }
    vec3 p = u_eye + t * d;
#if CURVED
    d = normalize(local_ray(p - u_eye));  // shaded in the sea point's own frame
#endif
    vec3 n = visible_normal(normal_at(p.xy, x0), -d);
    float c = dot(-d, n);
    float f = fresnel(c, u_ior);

    // the residual's facet the ray hits (sparkle.glsl): its own slope, fixed per facet of the
    // drifting lattice, about the resolved normal in a frame whose t1 is downwind
    vec3 t1, t2;
    wind_frame(n, t1, t2);
    vec3 m = n;
    vec3 nf = n;  // the facet's resolved normal
    float w = 1.0;  // the facet's weight (u_facets: what the eye sees of it, mean 1)
    if (u_sigma2 > 0.0) {
        // a flat facet: the resolved normal at its centre, not at the hit (within 3.9 mm the
        // resolved slope turns the mirror direction by degrees, the disc's ten times: curved
        // facets would light thin strips of many facets, not the few whole ones modern counts)
        vec2 fc = facet_coords(p.xy - u_eye.xy);
        vec2 to_centre = (floor(fc) + 0.5 - fc) * u_facet.x;
        nf = visible_normal(normal_at(p.xy + to_centre, x0 + to_centre), -d);
        wind_frame(nf, t1, t2);
        vec2 z = facet_residual(fc, u_res);
        vec3 mm = nf - z.x * t1 - z.y * t2;
        w = facet_weight(-d, nf, mm, u_sigma2);
        if (dot(-d, mm) > 0.0) m = normalize(mm);
        wind_frame(n, t1, t2);  // the lobe below: the frame at the hit
    }
    vec3 r = reflect(d, m);
    float fm = fresnel(dot(-d, m), u_ior);
    vec3 sky;
    vec3 sun = vec3(0.0);
    bool again = false;  // the reflected ray meets the sea again
    if (r.z < 0.0) {
        sky = env(r);  // the map below the horizon is the band for rays back into the sea
    } else {
        vec2 x1;
        float off = max(u_eps.x + u_eps.y * t, 1e-3) * 4.0;
        again = u_secondary == 1 && march(p + off * n, r, 1.0e5, u_max_steps2, 4.0, x1) >= 0.0;
        sky = again ? env(vec3(r.xy, -r.z)) : env(r);
        if (!again && u_sigma2 == 0.0) sun = fm * sun_disc(r);  // a mirror: the disc itself
    }
    if (u_sigma2 > 0.0 && u_sun.z > 0.0) {
        // Cox-Munk: E F(h.s) p(zeta) / (4 cos theta_v cos^4 beta) in the resolved facet's
        // frame, shadowed and masked by Smith's (1 + Lambda_V + Lambda_L) (Bruneton et al.);
        // where the pixel holds few enough facets, the facet the ray hit instead: the disc if
        // it mirrors it, weighted by its projected area over the resolved surface's
        vec3 e = -d;
        vec3 h = normalize(u_sun + e);
        float cb = dot(h, n), cv = dot(e, n);
        if (cb > 0.0 && cv > 0.0 && dot(u_sun, n) > 0.0) {
            float s2 = u_sigma2 + u_disc_sigma2;
            float masking = 1.0 + smith_lambda(cv, s2) + smith_lambda(dot(u_sun, n), s2);
            vec2 z = vec2(dot(h, t1), dot(h, t2)) / cb;
            vec2 v2 = u_res + u_disc_sigma2;
            float p_z = exp(-0.5 * dot(z * z, 1.0 / v2)) / (TWO_PI * sqrt(v2.x * v2.y));
            vec3 lobe = u_sun_rad * u_sun_omega * fresnel(dot(h, u_sun), u_ior) * p_z
                        / (4.0 * cv * cb * cb * cb * cb * masking);
            float counted = facet_handover(footprint_facets(t, d.z, u_pixel_angle));
            vec3 facet = vec3(0.0);
            if (counted > 0.0 && !again && dot(r, u_sun) >= u_sun_cos)
                facet = fm * u_sun_rad * dot(e, m) / (dot(m, nf) * dot(e, nf) * masking);
            sun = mix(lobe, facet, counted);
        }
    }
    // the water body's light and the sun's through backlit crests (height above the mean)
    vec3 water = u_water + crest_glow(p.z + sea_drop(p.xy - u_eye.xy), n, -d, u_sun, u_ior);
    vec3 total = u_facets == 1 ? w * (fm * sky + (1.0 - fm) * water) + sun
                               : fm * sky + sun + (1.0 - f) * water;
    if (u_foam_on == 1) {
        // the foam of the rest point the hit came from, as sharp as a point sample is
        Foam fo = foam_start();
        for (int c = u_foam_first; c < u_ncas; ++c) {
            int j = c - u_foam_first;
            fo.mu += texture(u_foam_tex, vec3(x0 / u_tile[c] + u_foam_half[j], float(j)));
        }
        // with the streaks the modern sea resolves near the eye: a point sample, d -> 0
        vec2 wr = foam_detail(foam_cover(fo), x0, 0.0);
        total = foam_mix_lit(total, wr, n);
        sun *= 1.0 - wr.x;  // the glitter the foam leaves uncovered
    }
    o_rad = vec4(aerial(total, p.xy - u_eye.xy), 1.0);  // through the air to the eye
    o_sun = vec4(sun, t);
    o_sky = vec4(0.0);
}
