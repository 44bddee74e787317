// A star's pixel: the sky there plus the star's whole energy over the pixel's solid angle
// (pitch^2 cos^3 of the ray's angle off the axis), so the frame holds its light exactly in
// one pixel. Uniforms as modern_sky.frag's; TONE as there.
#ifndef TONE
#define TONE 1
#endif
#include "polar.glsl"
#include "tonemap.glsl"

in vec3 v_energy;

uniform sampler2D u_env;
uniform float u_k;
uniform vec4 u_sun;
uniform vec3 u_sun_radiance;
uniform float u_pixel_angle;
uniform float u_exposure;
uniform mat4 u_inv_vp;
uniform vec2 u_size;        // the frame, pixels
uniform vec3 u_cam_forward;  // the camera's axis
uniform float u_pitch2;      // (2 tan(fov / 2) / height)^2: a pixel's solid angle on the axis

out vec4 frag;

#include "sky_radiance.glsl"

vec3 star_ray(vec2 frag_xy) {
    vec2 ndc = frag_xy / u_size * 2.0 - 1.0;
    vec4 near = u_inv_vp * vec4(ndc, -1.0, 1.0);
    vec4 far = u_inv_vp * vec4(ndc, 1.0, 1.0);
    return normalize(far.xyz / far.w - near.xyz / near.w);
}

void main() {
    vec3 d = star_ray(gl_FragCoord.xy);
    float c = dot(d, u_cam_forward);
    vec3 rgb = sky_radiance(d) + v_energy / (u_pitch2 * c * c * c);
#if TONE
    rgb = tone_map(rgb, u_exposure);
#endif
    frag = vec4(rgb, 1.0);
}
