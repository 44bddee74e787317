// The modern sea mesh's pixels (see modern_shade.glsl).
#define VIEW ${VIEW}
#include "modern_shade.glsl"

in vec3 v_pos;
in vec2 v_rest;

out vec4 frag;

void main() {
    frag = vec4(shade_sea(v_pos, v_rest), 1.0);
}
