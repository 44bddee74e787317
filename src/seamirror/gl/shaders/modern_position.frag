// The mesh pass of the modern pipeline writes only where the sea is (xyz, 1): the costly
// shading then runs once per pixel in the sea pass instead of once per covered quad of many
// small triangles.
in vec3 v_pos;

out vec4 frag;

void main() {
    frag = vec4(v_pos, 1.0);
}
