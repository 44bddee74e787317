// Fresnel averaged over the facets a pixel does not resolve (twin of shading/facets.py): the
// table of E[F] / F(mu) and the Fresnel-weighted mean slope toward the eye over visible,
// Smith-masked Gaussian facets, at (sqrt(mu), sigma / FACET_SIGMA_MAX), texel centres.
#ifndef FACET_MU_NODES
#define FACET_MU_NODES 64
#endif
#ifndef FACET_SIGMA_NODES
#define FACET_SIGMA_NODES 32
#endif
#ifndef FACET_SIGMA_MAX
#define FACET_SIGMA_MAX 0.6
#endif

uniform sampler2D u_facets;  // RG32F, (mu nodes) x (sigma nodes), bilinear, clamped

// (E[F] / F(mu), z_F) for view cosine mu and slope variance sigma2 along the view's azimuth
vec2 facet_fresnel(float mu, float sigma2) {
    vec2 x = vec2(sqrt(clamp(mu, 0.0, 1.0)),
                  clamp(sqrt(max(sigma2, 0.0)) / FACET_SIGMA_MAX, 0.0, 1.0));
    vec2 n = vec2(FACET_MU_NODES, FACET_SIGMA_NODES);
    return texture(u_facets, (x * (n - 1.0) + 0.5) / n).rg;
}

// the slope variance along the azimuth of E (world), from per-axis variances in the wind frame
float view_variance(vec3 E, vec2 wind, vec2 var) {
    float rho = length(E.xy);
    if (rho < 1.0e-6) return 0.5 * (var.x + var.y);  // straight down: any azimuth
    vec2 a = E.xy / rho;
    vec2 w = vec2(dot(a, wind), dot(a, vec2(-wind.y, wind.x)));
    return dot(w * w, var);
}

// the resolved normal N tilted by the slope z toward the eye E (the facet the sky is read at)
vec3 facet_normal(vec3 N, vec3 E, float z) {
    vec3 t = E - dot(E, N) * N;
    float len = length(t);
    return len > 1.0e-6 ? normalize(N + z * t / len) : N;
}

