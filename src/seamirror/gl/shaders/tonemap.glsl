// The one tone map (twin of tonemap.py): display = srgb_encode(filmic(exposure * linear)).
float srgb_encode1(float x) {
    float a = abs(x);
    float y = a <= 0.0031308 ? 12.92 * a : 1.055 * pow(a, 1.0 / 2.4) - 0.055;
    return x < 0.0 ? -y : y;
}

vec3 srgb_encode(vec3 x) {
    return vec3(srgb_encode1(x.r), srgb_encode1(x.g), srgb_encode1(x.b));
}

// Narkowicz's ACES fit, clipped to 0..1
vec3 filmic(vec3 x) {
    x = max(x, vec3(0.0));
    return clamp(x * (2.51 * x + 0.03) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

vec3 tone_map(vec3 linear, float exposure) {
    return srgb_encode(filmic(exposure * linear));
}
