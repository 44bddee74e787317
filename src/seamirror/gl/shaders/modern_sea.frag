// The modern sea, one full-screen pass (see modern_shade.glsl). Where the mesh drew, its
// position; below the horizon where it did not (past its last row, a gap between sliver
// triangles), the pixel's ray solved against the mean plane z = 0, whose waves are far below
// a pixel there: no mesh edge, gap or dotted line ever reaches the horizon. The rest is sky.
#define VIEW ${VIEW}
#define BANDS ${BANDS}
#define MIRROR ${MIRROR}
#include "modern_shade.glsl"

in vec3 v_ray;

uniform sampler2D u_position;

out vec4 frag;

void main() {
    vec4 g = texelFetch(u_position, ivec2(gl_FragCoord.xy), 0);
    vec3 d = normalize(v_ray);
    if (g.w == 0.0 && d.z >= 0.0) discard;  // sky: the sky pass fills it
    vec3 P = g.w > 0.0 ? g.xyz : vec3(u_eye.xy + d.xy * (u_eye.z / -d.z), 0.0);
    frag = vec4(shade_sea(P, P.xy), 1.0);
}
