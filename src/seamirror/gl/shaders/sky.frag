// The sky behind the sea, looked up in the same polar map at the view direction.
#include "polar.glsl"

in vec3 v_ray;

uniform sampler2D u_env;
uniform float u_k;
uniform int u_show;  // 1: the map's RGB (final image, env debug view); 0: black (other views)

out vec4 frag;

void main() {
    vec3 rgb = texture(u_env, polar_uv(normalize(v_ray), u_k)).rgb;
    frag = vec4(u_show == 1 ? rgb : vec3(0.0), 0.0);
}
