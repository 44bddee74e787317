// One texel per window pixel (texelFetch, no filtering): the window shows the rendered bytes
// exactly. Texture row 0 is the image's top row, as the frames are read back.
uniform sampler2D u_image;
uniform vec2 u_origin;
uniform vec2 u_screen;
uniform bool u_opaque;  // the sea image: alpha holds the classic F term, not coverage

out vec4 colour;

void main() {
    vec2 p = vec2(gl_FragCoord.x, u_screen.y - gl_FragCoord.y) - u_origin;
    vec4 texel = texelFetch(u_image, ivec2(floor(p)), 0);
    colour = u_opaque ? vec4(texel.rgb, 1.0) : texel;
}
