// The sky's radiance toward d (unit): the polar map at level 0 and the analytic sun disc at
// its true radiance, its edge antialiased over one pixel. Uniforms as modern_shade.glsl's.
vec3 sky_radiance(vec3 d) {
    vec3 rgb = textureLod(u_env, polar_uv(d, u_k), 0.0).rgb;
    if (u_sun.w > 0.0) {
        float a = 2.0 * asin(min(0.5 * length(d - u_sun.xyz), 1.0));
        float cover = clamp((u_sun.w - a) / u_pixel_angle + 0.5, 0.0, 1.0);
        rgb = mix(rgb, u_sun_radiance, cover);
    }
    return rgb;
}
