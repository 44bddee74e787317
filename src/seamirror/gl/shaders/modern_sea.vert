// The modern sea mesh: a projected grid built here from a static grid and the camera (no
// per-vertex work on the CPU), lifted by every geometry cascade's height tile at a mip level
// of the vertex spacing, so waves the mesh cannot carry fade instead of aliasing. Heights only:
// each pixel's sea point is then its own rest point, where the band slopes are read. CURVED:
// the rest points lie on the round Earth's surface (earth.glsl).
#ifndef MAX_BANDS
#define MAX_BANDS 8
#endif

in vec2 in_grid;  // (i / (cols - 1), j / (rows - 1)), j = 0 at the bottom row

uniform vec3 u_eye;
#include "grid.glsl"

uniform mat4 u_vp_eye;   // view-projection of points given relative to the eye
uniform vec2 u_step;      // one grid step in in_grid units
uniform sampler2DArray u_geometry;  // per cascade: height, mipmapped
uniform int u_bands;
uniform vec2 u_band[MAX_BANDS];    // (1 / tile metres, texels per metre)
uniform vec2 u_origin[MAX_BANDS];  // the eye's xy modulo each tile (see modern_shade.glsl)

out vec3 v_ray;  // the displaced sea point minus the eye

void main() {
    vec2 rest = ground(in_grid);
    float foot = max(distance(ground(in_grid + vec2(u_step.x, 0.0)), rest),
                     distance(ground(in_grid + vec2(0.0, u_step.y)), rest));
    float h = 0.0;
    for (int i = 0; i < u_bands; ++i) {
        // one level coarser than the spacing: a wave needs two vertices a wavelength
        float lod = log2(foot * u_band[i].y) + 1.0;
        h += textureLod(u_geometry, vec3((rest + u_origin[i]) * u_band[i].x, float(i)), lod).r;
    }
    v_ray = vec3(rest, h - u_eye.z - sea_drop(rest));  // on a round Earth, below its curve
    gl_Position = u_vp_eye * vec4(v_ray, 1.0);
}
