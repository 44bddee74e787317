// The modern sea mesh: a projected grid built here from a static grid and the camera (no
// per-vertex work on the CPU), displaced by every geometry cascade's (dx, dy, h) tile at a mip
// level of the vertex spacing, so waves the mesh cannot carry fade instead of aliasing.
#define MAX_BANDS 8

in vec2 in_grid;  // (i / (cols - 1), j / (rows - 1)), j = 0 at the bottom row

uniform mat4 u_mvp;
uniform vec3 u_eye;
uniform vec3 u_forward;
uniform vec3 u_right;
uniform vec3 u_up;
uniform vec2 u_tan;       // tan of the half field of view, x and y
uniform vec4 u_extent;    // NDC x0, x1, y0, y1 of the grid
uniform float u_tan_dip;  // rays dip at least this much below the horizon (tan)
uniform vec2 u_step;      // one grid step in in_grid units
uniform sampler2DArray u_geometry;  // per cascade (dx, dy, h, 0), mipmapped
uniform int u_bands;
uniform vec2 u_band[MAX_BANDS];  // (1 / tile metres, texels per metre)
uniform float u_chop;

out vec3 v_pos;   // displaced world position
out vec2 v_rest;  // rest position on z = 0 (where the band tiles are read)

vec2 ground(vec2 g) {
    vec2 ndc = mix(u_extent.xz, u_extent.yw, g);
    vec3 d = u_forward + ndc.x * u_tan.x * u_right + ndc.y * u_tan.y * u_up;
    float dz = min(d.z, -length(d.xy) * u_tan_dip);
    return u_eye.xy + d.xy * (u_eye.z / -dz);
}

void main() {
    vec2 rest = ground(in_grid);
    float foot = max(distance(ground(in_grid + vec2(u_step.x, 0.0)), rest),
                     distance(ground(in_grid + vec2(0.0, u_step.y)), rest));
    vec3 disp = vec3(0.0);
    for (int i = 0; i < u_bands; ++i) {
        // one level coarser than the spacing: a wave needs two vertices a wavelength
        float lod = log2(foot * u_band[i].y) + 1.0;
        disp += textureLod(u_geometry, vec3(rest * u_band[i].x, float(i)), lod).xyz;
    }
    v_rest = rest;
    v_pos = vec3(rest + u_chop * disp.xy, disp.z);
    gl_Position = u_mvp * vec4(v_pos, 1.0);
}
