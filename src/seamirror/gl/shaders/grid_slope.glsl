// The mean slope of the GRID_BANDS coarsest cascades (waves of 100 m and more: a long swell's,
// which the grid resolves) at a grid point's footprint, from their heights (the mesh's
// mipmapped tiles): the grid pass evaluates it per grid point, the mesh's vertices take their
// point's and the mesh pass writes it per pixel, so the sea pass reads it in one texel and the
// CPU makes no slope codes for them. The includer declares u_band, u_origin (MAX_BANDS) and u_geometry (sampler2DArray:
// per cascade the height, mipmapped).
uniform vec2 u_wind;  // downwind unit vector

// cascade i's height at tile coordinates uv, mip level lod
float height_at(int i, vec2 uv, float lod) {
    return textureLod(u_geometry, vec3(uv, float(i)), lod).r;
}

// one cascade's mean slope (wind frame) over the footprint ``foot``: at the mip level the sea
// pass would take (band_at: the nearest), the 4th-order central difference of that level's
// heights one texel apart (a wave of kd = 0.5 keeps 99.8 % of its slope; the box filter of a
// level commutes with the derivative)
vec2 slope_band(int i, vec2 rest, float foot) {
    float n = u_band[i].y / u_band[i].x;  // texels a tile edge
    float lod = clamp(floor(log2(foot * u_band[i].y) + 0.5), 0.0, log2(n));
    vec2 uv = (rest + u_origin[i]) * u_band[i].x;
    float d = exp2(lod) / n;
    vec2 ex = vec2(d, 0.0), ey = vec2(0.0, d);
    vec2 grad = vec2(
        8.0 * (height_at(i, uv + ex, lod) - height_at(i, uv - ex, lod))
            - (height_at(i, uv + 2.0 * ex, lod) - height_at(i, uv - 2.0 * ex, lod)),
        8.0 * (height_at(i, uv + ey, lod) - height_at(i, uv - ey, lod))
            - (height_at(i, uv + 2.0 * ey, lod) - height_at(i, uv - 2.0 * ey, lod)))
        / (12.0 * d) * u_band[i].x;  // (dh/dx, dh/dy) per metre
    return vec2(dot(grad, u_wind), dot(grad, vec2(-u_wind.y, u_wind.x)));
}

// the GRID_BANDS coarsest cascades' mean slope at rest point ``rest``, footprint ``foot``
vec2 grid_slope(vec2 rest, float foot) {
    vec2 slope = vec2(0.0);
    for (int i = 0; i < GRID_BANDS; ++i)
        slope += slope_band(i, rest, foot);
    return slope;
}
