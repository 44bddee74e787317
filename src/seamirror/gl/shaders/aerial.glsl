// Aerial perspective (twin of sky/aerial.py's AerialTable): the transmittance T and the
// in-scattered radiance L_in of the air between the eye and a sea point, one bilinear lookup
// of a table over (sqrt(q / q_max), sqrt(azimuth from the sun / pi)), q the point's horizontal
// distance from the eye. AERIAL 0: no air (the seed's sea).
#ifndef AERIAL
#define AERIAL 0
#endif
#ifndef PI
#define PI 3.141592653589793
#endif

uniform sampler2DArray u_air_tables;  // layer 0 T (linear RGB), layer 1 L_in (map units):
                                      // x the azimuth, y the distance
uniform vec3 u_air;          // (1 / q_max, rows, columns)
uniform vec2 u_air_sun;      // unit horizontal direction to the sun; (0, 0): overhead

// the table coordinates of the sea point at horizontal offset xy from the eye
vec2 air_uv(vec2 xy) {
    float q = length(xy);
    float c = (q > 0.0 && dot(u_air_sun, u_air_sun) > 0.0) ? dot(xy, u_air_sun) / q : 1.0;
    vec2 x = sqrt(vec2(acos(clamp(c, -1.0, 1.0)) / PI, min(q * u_air.x, 1.0)));
    return (x * (u_air.zy - 1.0) + 0.5) / u_air.zy;
}

// the sea's radiance rgb at offset xy as the eye sees it: T rgb + L_in
vec3 aerial(vec3 rgb, vec2 xy) {
#if AERIAL
    vec2 uv = air_uv(xy);
    return rgb * texture(u_air_tables, vec3(uv, 0.0)).rgb + texture(u_air_tables, vec3(uv, 1.0)).rgb;
#else
    return rgb;
#endif
}
