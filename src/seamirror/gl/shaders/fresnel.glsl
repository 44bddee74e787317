// Exact unpolarised air-to-water Fresnel reflectance and its derivative (twins of
// vertex/fresnel.py).
#ifndef FRESNEL_GLSL
#define FRESNEL_GLSL
float fresnel(float c, float n) {
    c = clamp(c, 0.0, 1.0);
    float g = sqrt(n * n - 1.0 + c * c);
    float a = (g - c) / (g + c);
    float b = (c * (g + c) - 1.0) / (c * (g - c) + 1.0);
    return 0.5 * a * a * (1.0 + b * b);
}

float fresnel_dcos(float c, float n) {
    c = clamp(c, 0.0, 1.0);
    float g = sqrt(n * n - 1.0 + c * c);
    float dg = c / g;
    float a = (g - c) / (g + c);
    float da = ((dg - 1.0) * (g + c) - (g - c) * (dg + 1.0)) / ((g + c) * (g + c));
    float num = c * (g + c) - 1.0;
    float den = c * (g - c) + 1.0;
    float b = num / den;
    float db = ((g + c + c * (dg + 1.0)) * den - num * (g - c + c * (dg - 1.0))) / (den * den);
    return a * da * (1.0 + b * b) + a * a * b * db;
}
#endif
