// The world-space polar map (twin of envmap/mapping.py): centre = zenith, r = k * theta,
// s grows east (+X), t grows north (+Y).
vec2 polar_uv(vec3 d, float k) {
    float rho = length(d.xy);
    float theta = atan(rho, d.z);  // well conditioned everywhere, unlike acos near the zenith
    // at the zenith the azimuth is undefined and r = 0: any unit vector will do
    vec2 dir = rho > 0.0 ? d.xy / rho : vec2(1.0, 0.0);
    return vec2(0.5) + k * theta * dir;
}
