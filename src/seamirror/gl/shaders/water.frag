// Pass 6 (beyond the seed): the water body's colour W, blended as (1 - F) W by
// (ONE_MINUS_DST_ALPHA, ONE) over a full-screen triangle that the depth test keeps to the sea.
uniform vec3 u_water;  // W, display values

out vec4 frag;

void main() {
    frag = vec4(u_water, 0.0);
}
