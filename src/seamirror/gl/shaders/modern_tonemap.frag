// The HDR frame to 8-bit display values on the GPU (RGBA8 reads back ~20x faster than float).
// TONE 1: exposure and the tone map (final image, sun view); 0: the value itself (debug views).
#define TONE ${TONE}
#include "tonemap.glsl"

uniform sampler2D u_hdr;
uniform float u_exposure;

out vec4 frag;

void main() {
    vec3 x = texelFetch(u_hdr, ivec2(gl_FragCoord.xy), 0).rgb;
#if TONE == 1
    frag = vec4(tone_map(x, u_exposure), 1.0);
#else
    frag = vec4(clamp(x, 0.0, 1.0), 1.0);
#endif
}
