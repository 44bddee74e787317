// The mesh pass of the modern pipeline writes only the distance from the eye to the sea at
// each pixel (0 where there is none): the costly shading then runs once per pixel in the sea
// pass instead of once per covered block of many small triangles. GRID_BANDS: also the coarse
// cascades' mean slope and the share of their variance it resolves (modern_sea.vert; 0 where
// the mesh drew nothing), in the same texel, for the sea pass.
#ifndef GRID_BANDS
#define GRID_BANDS 0
#endif
in vec3 v_ray;

#if GRID_BANDS > 0
in vec3 v_slope;
out vec4 frag;  // distance, the coarse cascades' slope and the share resolved
#else
out float frag;
#endif

void main() {
#if GRID_BANDS > 0
    frag = vec4(length(v_ray), v_slope);
#else
    frag = length(v_ray);
#endif
}
