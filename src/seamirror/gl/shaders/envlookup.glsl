// Environment lookups with the filter footprint capped. At the sea's far edge a pixel quad's
// helper pixels lie past the vanishing line, where perspective-correct Etex explodes; their
// derivatives would pick a mip level that averages the whole horizon ring into a dotted line.
const float MAX_ENV_FOOTPRINT_TEXELS = 4.0;

vec2 cap_footprint(vec2 d, float cap) {
    float len = length(d);
    return len > cap ? d * (cap / len) : d;
}

vec4 env_lookup(sampler2D env, vec2 uv) {
    float cap = MAX_ENV_FOOTPRINT_TEXELS / float(textureSize(env, 0).x);
    return textureGrad(env, uv, cap_footprint(dFdx(uv), cap), cap_footprint(dFdy(uv), cap));
}
