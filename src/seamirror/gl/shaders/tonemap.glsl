// The one tone map (twin of tonemap.py): display = srgb_encode(filmic(exposure * linear)).
// Its constants are tonemap.py's (these defaults hold when the file is compiled alone).
#ifndef SRGB_KNEE
#define SRGB_KNEE 0.0031308
#endif
#ifndef SRGB_SLOPE
#define SRGB_SLOPE 12.92
#endif
#ifndef SRGB_SCALE
#define SRGB_SCALE 1.055
#endif
#ifndef SRGB_OFFSET
#define SRGB_OFFSET 0.055
#endif
#ifndef SRGB_GAMMA
#define SRGB_GAMMA 2.4
#endif
#ifndef ACES_A
#define ACES_A 2.51
#endif
#ifndef ACES_B
#define ACES_B 0.03
#endif
#ifndef ACES_C
#define ACES_C 2.43
#endif
#ifndef ACES_D
#define ACES_D 0.59
#endif
#ifndef ACES_E
#define ACES_E 0.14
#endif

float srgb_encode1(float x) {
    float a = abs(x);
    float y = a <= SRGB_KNEE ? SRGB_SLOPE * a
                             : SRGB_SCALE * pow(a, 1.0 / SRGB_GAMMA) - SRGB_OFFSET;
    return x < 0.0 ? -y : y;
}

vec3 srgb_encode(vec3 x) {
    return vec3(srgb_encode1(x.r), srgb_encode1(x.g), srgb_encode1(x.b));
}

// Narkowicz's ACES fit, clipped to 0..1
vec3 filmic(vec3 x) {
    x = max(x, vec3(0.0));
    return clamp(x * (ACES_A * x + ACES_B) / (x * (ACES_C * x + ACES_D) + ACES_E), 0.0, 1.0);
}

// tonemap.py's hue_hold, with hold = (knee, ceiling) in the units of x (knee <= 0: unchanged):
// x scaled as a whole so that its brightest channel m rolls off toward the ceiling,
// h(m) = knee + (ceiling - knee) v / (1 + v), v = ln(m / knee) knee / (ceiling - knee)
vec3 hue_hold(vec3 x, vec2 hold) {
    float m = max(x.r, max(x.g, x.b));
    if (hold.x <= 0.0 || m <= hold.x) return x;
    float span = hold.y - hold.x;
    float v = log(m / hold.x) * (hold.x / span);
    return x * ((hold.x + span * v / (1.0 + v)) / m);
}

vec3 tone_map(vec3 linear, float exposure) {
    return srgb_encode(filmic(exposure * linear));
}
