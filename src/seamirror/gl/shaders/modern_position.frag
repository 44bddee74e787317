// The mesh pass of the modern pipeline writes only the distance from the eye to the sea at
// each pixel (0 where there is none): the costly shading then runs once per pixel in the sea
// pass instead of once per covered block of many small triangles. (The coarse cascades'
// slopes reach the sea pass from the grid points, modern_shade.glsl grid_slopes: a second
// full-screen target here cost the mesh pass more than the sea pass's fetch.)
in vec3 v_ray;

layout(location = 0) out float frag;  // the distance

void main() {
    frag = length(v_ray);
}
