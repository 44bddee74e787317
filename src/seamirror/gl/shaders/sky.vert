// A full-screen triangle just inside the far plane: the sky (depth test <) shows wherever no
// sea was drawn; the water pass (depth test >) only where it was.
uniform mat4 u_inv_vp;

out vec3 v_ray;

void main() {
    vec2 p = vec2(float((gl_VertexID & 1) << 2) - 1.0, float((gl_VertexID & 2) << 1) - 1.0);
    vec4 near = u_inv_vp * vec4(p, -1.0, 1.0);
    vec4 far = u_inv_vp * vec4(p, 1.0, 1.0);
    v_ray = far.xyz / far.w - near.xyz / near.w;
    gl_Position = vec4(p, 0.999999, 1.0);
}
