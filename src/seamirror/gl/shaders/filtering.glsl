// Footprint filtering of the modern sea (twin of shading/filtering.py).
#ifndef FOOTPRINT_ANISO
#define FOOTPRINT_ANISO 4.0  // FILTERING.aniso
#endif
#ifndef SKY_SPREAD
#define SKY_SPREAD 4.0  // FILTERING.sky_spread
#endif

// metres of sea one pixel covers: r alpha across the view, r alpha / |V_z| along it; the mip
// level follows the larger of the across width and the along length / aniso (no anisotropic
// filter on llvmpipe: a level from the along length alone would blur the far sea flat)
float pixel_footprint(float r, float vz, float pixel_angle) {
    float across = r * pixel_angle;
    return max(across, across / max(abs(vz), 1.0e-6) / FOOTPRINT_ANISO);
}

// mip level of a polar map of n texels whose reflected rays spread with slope variance var
// (per axis, wind frame) seen through a pixel of angle pixel_angle: level lod read bilinearly
// is a box of 2^lod texels (variance 4^lod / 12) convolved with the bilinear tent between
// that level's texels (4^lod / 6), 4^lod / SKY_SPREAD in all, set equal to the reflected-angle
// spread (2 sigma per slope sigma). A box alone of it (12 in place of 4) blurs sqrt(3) too wide
float sky_lod(vec2 var, float k, float n, float pixel_angle) {
    float ang2 = 2.0 * (var.x + var.y) + pixel_angle * pixel_angle / 12.0;
    return max(0.5 * log2(SKY_SPREAD * ang2 * (k * n) * (k * n)), 0.0);
}

// the same as a gradient for textureGrad, in map coordinates: 2^sky_lod / n (a level below 0
// is the base level under either filter: both bilinear)
float sky_grad(vec2 var, float k, float pixel_angle) {
    float ang2 = 2.0 * (var.x + var.y) + pixel_angle * pixel_angle / 12.0;
    return sqrt(SKY_SPREAD * ang2) * k;
}
