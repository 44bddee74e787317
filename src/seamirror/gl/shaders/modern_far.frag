// The sea beyond the mesh's last row, solved per pixel: the pixel's ray meets the mean plane
#define VIEW ${VIEW}
// z = 0 (the waves there are far below a pixel), so no mesh edge, gap or sliver triangle ever
// shows at the horizon. Rays at or above the horizon are left to the sky.
#include "modern_shade.glsl"

in vec3 v_ray;

out vec4 frag;

void main() {
    vec3 d = normalize(v_ray);
    if (d.z >= 0.0) discard;
    vec3 P = u_eye + d * (u_eye.z / -d.z);
    P.z = 0.0;
    frag = vec4(shade_sea(P, P.xy), 1.0);
}
