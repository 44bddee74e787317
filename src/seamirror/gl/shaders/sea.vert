// The sea mesh, shared by every classic pass (invariant so passes 2-4 hit pass 1's depth).
#include "stage.glsl"

in vec3 in_pos;
in vec3 in_normal;

uniform mat4 u_mvp;
uniform vec3 u_eye;
uniform float u_k;
uniform float u_ior;
uniform vec4 u_emboss;  // (gain, scale, tile metres, max shift)

out float v_fresnel;
out float v_gain;
out vec2 v_etex;
out vec2 v_bump_uv;
out vec2 v_shift_uv;
out vec3 v_normal;

invariant gl_Position;

void main() {
    Stage s = vertex_stage(in_pos, in_normal, u_eye, u_k, u_ior, u_emboss);
    v_fresnel = s.fresnel;
    v_gain = s.gain;
    v_etex = s.etex;
    v_bump_uv = s.bump_uv;
    v_shift_uv = s.bump_uv + s.delta;
    v_normal = in_normal;
    gl_Position = u_mvp * vec4(in_pos, 1.0);
}
