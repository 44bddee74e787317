// The mesh pass of the modern pipeline writes only the distance from the eye to the sea at
// each pixel (0 where there is none): the costly shading then runs once per pixel in the sea
// pass instead of once per covered block of many small triangles.
in vec3 v_ray;

out float frag;

void main() {
    frag = length(v_ray);
}
