// The mesh pass of the modern pipeline writes only the distance from the eye to the sea at
// each pixel (0 where there is none): the costly shading then runs once per pixel in the sea
// pass instead of once per covered block of many small triangles. GRID_BANDS: also the coarse
// cascades' mean slope and the share of their variance it resolves (modern_sea.vert; 0 where
// the mesh drew nothing), in a second target, for the sea pass.
#ifndef GRID_BANDS
#define GRID_BANDS 0
#endif
in vec3 v_ray;

layout(location = 0) out float frag;  // the distance
#if GRID_BANDS > 0
in vec3 v_slope;
// the coarse cascades' slope and the share resolved (a target never cleared: read where the
// distance says the mesh drew)
layout(location = 1) out vec4 o_slope;
#endif

void main() {
    frag = length(v_ray);
#if GRID_BANDS > 0
    o_slope = vec4(v_slope, 0.0);
#endif
}
