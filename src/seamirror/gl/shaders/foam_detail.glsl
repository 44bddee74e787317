// Crisp near-field foam (twin of shading/foam_detail.py): where the pixel footprint resolves
// the streak texture, the filtered coverage W becomes foam with edges, h = a ramp of width d
// around the level s = F_d^-1(W) through the texture's uniform value n, so E[h] = W exactly;
// handed over to W as the footprint grows. The reference samples the same texture with d -> 0.
#ifndef FOAM_DETAIL_MIN
#define FOAM_DETAIL_MIN 1.0e-3  // the narrowest ramp (foam_detail.D_MIN)
#endif
#ifndef FOAM_DETAIL_FLOOR
#define FOAM_DETAIL_FLOOR 0.004  // W within this of 0 or 1 is left as it is (W_FLOOR)
#endif

uniform sampler2D u_foam_detail;   // the streak texture, R8, repeat, bilinear
uniform vec4 u_foam_detail_frame;  // downwind unit (x, y), 1 / tile m, 1 / edge m
uniform vec2 u_foam_detail_origin; // texture coordinates of the eye's point (streaks drifted)

// (W, rho) with the streaks: ``w`` the filtered (W, rho), ``n`` the texture's value, ``q`` the
// footprint in edge lengths
vec2 foam_sharp(vec2 w, float n, float q) {
    float d = clamp(q, FOAM_DETAIL_MIN, 1.0);
    // the level is symmetric, s(1 - W) = 1 - s(W): one square root, from the nearer end
    float m = min(w.x, 1.0 - w.x);
    float sm = m < 0.5 * d ? sqrt(2.0 * d * max(m, 0.0)) - 0.5 * d : m;
    float s = w.x < 0.5 ? sm : 1.0 - sm;
    float h = clamp((s - n) / d + 0.5, 0.0, 1.0);
    float cov = mix(h, w.x, clamp(2.0 * q - 1.0, 0.0, 1.0));
    return vec2(cov, w.y * cov / w.x);
}

// the texture's n at ``offset`` m from the eye's point (the texel's k / 255 -> (k + 1/2) / 256)
float foam_detail_n(vec2 offset) {
    vec2 wind = u_foam_detail_frame.xy;
    vec2 uc = vec2(dot(offset, wind), dot(offset, vec2(-wind.y, wind.x)));
    float k = texture(u_foam_detail, uc * u_foam_detail_frame.z + u_foam_detail_origin).r;
    return k * (255.0 / 256.0) + 0.5 / 256.0;
}

// a pixel's (W, rho) at ``offset`` from the eye, footprint ``foot`` m: left as it is where it
// holds next to no foam or is nearly all white (below a display level either way; h and W
// have the same mean, so the choice keeps it) or the streaks are unresolved: coherent
// branches, which skip the texture over most of the sea
vec2 foam_detail(vec2 w, vec2 offset, float foot) {
    float q = foot * u_foam_detail_frame.w;
    if (w.x < FOAM_DETAIL_FLOOR || w.x > 1.0 - FOAM_DETAIL_FLOOR || q >= 1.0)
        return w;
    return foam_sharp(w, foam_detail_n(offset), q);
}
