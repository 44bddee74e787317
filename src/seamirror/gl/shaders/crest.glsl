// Backlit crests: sunlight crossing a crest toward the eye (twin of water/crest.py): the far
// face's (1 - F) x b x Henyey-Greenstein(psi) x chord x exp(-c chord), per channel.
// Included once however often it is named.
#ifndef CREST_GLSL
#define CREST_GLSL
#include "fresnel.glsl"
#ifndef PI
#define PI 3.141592653589793
#endif

uniform vec4 u_crest;    // (k_p, g, on, 0): the sea's peak wavenumber, the phase's mean cosine
uniform vec3 u_crest_c;  // beam attenuation per channel, 1/m
uniform vec3 u_crest_b;  // scattering per channel, 1/m, times the disc's irradiance

// a crest's chord at height eta and slope s along the sun (a sinusoid of wavenumber k)
float crest_chord(float eta, float s, float k) {
    if (eta <= 0.0) return 0.0;
    float a = sqrt(eta * eta + (s / k) * (s / k));
    return 2.0 * acos(clamp(eta / a, -1.0, 1.0)) / k;
}

// G at a sea point eta above the mean, unit normal n, E toward the eye, L toward the sun
vec3 crest_glow(float eta, vec3 n, vec3 E, vec3 L, float ior) {
    if (u_crest.z == 0.0 || eta <= 0.0 || L.z <= 0.0 || dot(E, n) <= 0.0) return vec3(0.0);
    float rho = length(L.xy);
    vec2 az = rho > 1.0e-9 ? L.xy / rho : vec2(0.0);
    float along = dot(n.xy, az);
    vec3 far = vec3(n.xy - 2.0 * along * az, n.z);  // the crest's other face
    float mu_in = dot(L, far);
    if (mu_in <= 0.0) return vec3(0.0);
    float chord = crest_chord(eta, -along / max(n.z, 1.0e-6), u_crest.x);
    vec3 t_sun = refract(-L, far, 1.0 / ior);
    vec3 t_eye = refract(-E, n, 1.0 / ior);
    float c = clamp(-dot(t_sun, t_eye), -1.0, 1.0);
    float g = u_crest.y;
    float phase = (1.0 - g * g) / (4.0 * PI * pow(1.0 + g * g - 2.0 * g * c, 1.5));
    float w = (1.0 - fresnel(mu_in, ior)) * phase * chord;
    return u_crest_b * w * exp(-u_crest_c * chord);
}
#endif
