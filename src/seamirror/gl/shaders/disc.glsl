// The analytic sky disc (the sun, or at night the moon), shared by sky.frag (classic) and
// sky_radiance.glsl (modern); the radiance of its lit part is shading/disc.py's.

// Angle between unit d and the disc's centre c: the chord |d - c| = 2 sin(a / 2) is well
// conditioned where acos(d . c) is not.
float disc_angle(vec3 d, vec3 c) {
    return 2.0 * asin(min(0.5 * length(d - c), 1.0));
}

// The moon's phase at unit d on the disc (xyz centre, w angular radius), lit from the unit
// direction s: the point of the sphere seen at offset q (in disc radii, in the plane across the
// view) has normal q - m sqrt(1 - |q|^2) and is lit where that faces s. 0..1, the terminator
// antialiased over one pixel.
float disc_phase(vec3 d, vec4 disc, vec3 s) {
    vec3 m = disc.xyz;
    vec3 q = (d - m * dot(d, m)) / sin(disc.w);
    float facing = dot(q, s) - sqrt(max(1.0 - dot(q, q), 0.0)) * dot(m, s);
    return clamp(facing / max(fwidth(facing), 1e-7) + 0.5, 0.0, 1.0);
}

// The disc's radiance at unit d (inside it) from its DISC_STRIPS horizontal strips of equal
// height, lower limb first (shading/disc.py's disc_strips: the air reddens and dims the lower
// part of a low sun), interpolated by the height of d across the disc (xyz centre, w radius).
#define DISC_STRIPS 16
vec3 disc_strip(vec3 d, vec4 disc, vec3 strips[DISC_STRIPS]) {
    float y = (asin(clamp(d.z, -1.0, 1.0)) - asin(clamp(disc.z, -1.0, 1.0))) / disc.w;
    float f = clamp((y + 1.0) * (0.5 * float(DISC_STRIPS)) - 0.5, 0.0, float(DISC_STRIPS - 1));
    int i = int(floor(f));
    return mix(strips[i], strips[min(i + 1, DISC_STRIPS - 1)], f - float(i));
}
