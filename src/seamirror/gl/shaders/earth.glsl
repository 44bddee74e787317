// The sea on a round Earth (twin of sea/earth.py): its mean surface is z = -u_curv d^2 about
// the eye's foot (u_curv = 1 / 2R), so the horizon dips atan(sqrt(4 u_curv h)). CURVED 0 is
// the flat sea of the seed (the mean plane z = 0). Included once however often it is named.
#ifndef EARTH_GLSL
#define EARTH_GLSL
#ifndef CURVED
#define CURVED 0
#endif

uniform float u_curv;  // 1 / 2R: the sea lies u_curv d^2 below the eye's horizontal plane

// distance along ray d (any length) from an eye h above the sea to its mean surface, 0 where
// the ray passes above the horizon: the smaller root of c q^2 t^2 + d.z t + h = 0
float sea_ray(vec3 d, float h) {
#if CURVED
    float disc = d.z * d.z - 4.0 * u_curv * h * dot(d.xy, d.xy);
    if (d.z >= 0.0 || disc < 0.0) return 0.0;
    return 2.0 * h / (-d.z + sqrt(disc));
#else
    return d.z < 0.0 ? h / -d.z : 0.0;
#endif
}

// how far the mean surface lies below the eye's horizontal plane at horizontal offset xy
float sea_drop(vec2 xy) {
#if CURVED
    return u_curv * dot(xy, xy);
#else
    return 0.0;
#endif
}

// the eye-to-point vector in the sea point's own frame (its vertical tilted by 2 c d): z raised
// by 2 c d^2, so a ray grazing the sphere there is horizontal
vec3 local_ray(vec3 ray) {
#if CURVED
    return vec3(ray.xy, ray.z + 2.0 * sea_drop(ray.xy));
#else
    return ray;
#endif
}
#endif
