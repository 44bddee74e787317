// The mean slope of the GRID_BANDS coarsest cascades (waves of 100 m and more: a long swell's,
// which the grid resolves) at a grid point's footprint, from their spectral slopes (the tiles'
// dh/dx, dh/dy, mipmapped): the grid pass evaluates it per grid point, the mesh's vertices
// take their point's and the mesh pass writes it per pixel, so the sea pass reads it in one
// texel and the CPU makes no slope codes for them. One fetch a cascade (a difference of the
// heights took eight, each at a per-point level: on llvmpipe the grid pass's costliest kind).
// The includer declares u_band, u_origin (MAX_BANDS).
uniform vec2 u_wind;  // downwind unit vector
uniform sampler2DArray u_grid_slopes;  // per grid cascade: (dh/dx, dh/dy), mipmapped

// one cascade's mean slope (wind frame) over the footprint ``foot``: at the mip level the sea
// pass would take (band_at: the nearest; a level's box filter is the footprint's mean slope)
vec2 slope_band(int i, vec2 rest, float foot) {
    float n = u_band[i].y / u_band[i].x;  // texels a tile edge
    float lod = clamp(floor(log2(foot * u_band[i].y) + 0.5), 0.0, log2(n));
    vec2 uv = (rest + u_origin[i]) * u_band[i].x;
    vec2 grad = textureLod(u_grid_slopes, vec3(uv, float(i)), lod).rg;  // per metre
    return vec2(dot(grad, u_wind), dot(grad, vec2(-u_wind.y, u_wind.x)));
}

// the GRID_BANDS coarsest cascades' mean slope at rest point ``rest``, footprint ``foot``
vec2 grid_slope(vec2 rest, float foot) {
    vec2 slope = vec2(0.0);
    for (int i = 0; i < GRID_BANDS; ++i)
        slope += slope_band(i, rest, foot);
    return slope;
}
