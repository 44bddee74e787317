// A screen-space quad (NDC y from u_rows.x to u_rows.y across the width) at depth u_depth,
// carrying the world ray of each pixel (affine in screen space, so interpolation is exact).
uniform mat4 u_inv_vp;
uniform vec2 u_rows;
uniform float u_depth;

out vec3 v_ray;

void main() {
    int i = gl_VertexID;
    vec2 p = vec2((i == 1 || i == 2 || i == 4) ? 1.0 : -1.0,
                  (i == 2 || i == 4 || i == 5) ? u_rows.y : u_rows.x);
    vec4 near = u_inv_vp * vec4(p, -1.0, 1.0);
    vec4 far = u_inv_vp * vec4(p, 1.0, 1.0);
    v_ray = far.xyz / far.w - near.xyz / near.w;
    gl_Position = vec4(p, u_depth, 1.0);
}
