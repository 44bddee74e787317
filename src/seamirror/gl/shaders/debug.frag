// Debug views on sea pixels, linear (value x 255 once read back): one quantity each.
#define VIEW_FRESNEL 0
#define VIEW_ENV 1
#define VIEW_ETEX 2
#define VIEW_NORMAL 3
#define VIEW_BUMP 4

in float v_fresnel;
in float v_gain;  // g_v, per vertex
in vec2 v_etex;
in vec2 v_bump_uv;
in vec2 v_shift_uv;
in vec3 v_normal;

uniform sampler2D u_bump;
uniform sampler2D u_env;
uniform int u_view;

out vec4 frag;

void main() {
    vec3 value;
    if (u_view == VIEW_FRESNEL) {
        // the bump-mapped Fresnel term the environment is multiplied by (passes 1 and 2)
        float b0 = texture(u_bump, v_bump_uv).r;
        float b1 = texture(u_bump, v_shift_uv).r;
        value = vec3(clamp(v_fresnel + v_gain * (b0 - b1), 0.0, 1.0));
    } else if (u_view == VIEW_ENV) {
        value = texture(u_env, v_etex).rgb;
    } else if (u_view == VIEW_ETEX) {
        value = vec3(v_etex, 0.0);
    } else if (u_view == VIEW_NORMAL) {
        value = normalize(v_normal) * 0.5 + 0.5;  // components -1..1 shown as 0..1
    } else {
        value = vec3(texture(u_bump, v_bump_uv).r);
    }
    frag = vec4(value, 1.0);
}
