// The viewer's image quads: a rectangle of window pixels (y from the top), as a 4-vertex strip
// made from gl_VertexID (no vertex buffer).
uniform vec2 u_origin;  // top-left corner, window pixels
uniform vec2 u_size;    // image size, pixels
uniform vec2 u_screen;  // window framebuffer size, pixels

void main() {
    vec2 corner = vec2(float(gl_VertexID & 1), float(gl_VertexID >> 1));
    vec2 px = u_origin + corner * u_size;
    gl_Position = vec4(px.x / u_screen.x * 2.0 - 1.0, 1.0 - px.y / u_screen.y * 2.0, 0.0, 1.0);
}
