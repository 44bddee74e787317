in vec3 v_colour;
out vec4 frag;

void main() {
    frag = vec4(clamp(v_colour, 0.0, 1.0), 1.0);
}
