// The projected grid of the modern sea (gl/modern.py): grid point g in [0, 1]^2 spans the NDC
// rectangle u_extent of a camera (forward, right, up, tan of the half field of view); its rest
// point is where that pixel's ray meets the sea's mean surface (z = 0, or the round Earth's:
// earth.glsl), the ray dipping at least u_tan_dip. The includer declares u_eye.
#include "earth.glsl"

uniform vec3 u_forward;
uniform vec3 u_right;
uniform vec3 u_up;
uniform vec2 u_tan;       // tan of the half field of view, x and y
uniform vec4 u_extent;    // NDC x0, x1, y0, y1 of the grid
uniform float u_tan_dip;  // rays dip at least this much below the horizontal (tan)

// the rest point on the mean surface of grid point g, minus the eye's xy
vec2 ground(vec2 g) {
    vec2 ndc = mix(u_extent.xz, u_extent.yw, g);
    vec3 d = u_forward + ndc.x * u_tan.x * u_right + ndc.y * u_tan.y * u_up;
    float dz = min(d.z, -length(d.xy) * u_tan_dip);
#if CURVED
    return d.xy * sea_ray(vec3(d.xy, dz), u_eye.z);
#else
    return d.xy * (u_eye.z / -dz);
#endif
}

// the grid point whose rest point is p (relative to the eye; p.z is taken as the mean
// surface's there): the inverse of ground where the dip does not bind
vec2 grid_of(vec3 p) {
#if CURVED
    p.z = -u_eye.z - sea_drop(p.xy);
#endif
    float f = dot(p, u_forward);
    vec2 ndc = vec2(dot(p, u_right) / (f * u_tan.x), dot(p, u_up) / (f * u_tan.y));
    return (ndc - u_extent.xz) / (u_extent.yw - u_extent.xz);
}

// grid_of(p) as the grid texture's coordinates (texel centres at the points), in one
// projective map: uv = (p.A, p.B) / p.forward, A and B folding the extent, the field of view
// and the texel offset (gl/modern.py grid_uv_axes): three dot products and one division a
// pixel, not grid_of's five divisions and the offsets after it
uniform vec3 u_grid_uv_x;
uniform vec3 u_grid_uv_y;

vec2 grid_uv(vec3 p) {
#if CURVED
    p.z = -u_eye.z - sea_drop(p.xy);
#endif
    return vec2(dot(p, u_grid_uv_x), dot(p, u_grid_uv_y)) / dot(p, u_forward);
}
