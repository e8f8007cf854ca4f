// Lookups in the shadow atlas (GLSL only: it samples). The includer declares the atlas
// `uAtlas` (sampler2DShadow) and the buffers `views[]` (ShadowViewGpu) and `lights[]`
// (ShadowLightGpu) of common/shadow_params.glsl. Used by the shadow mask
// (shaders/passes/shadow/shadow_mask.comp) and the fog's in-scattering
// (shaders/passes/fog/fog_inject.comp).
#ifndef CHIARO_SHADOW_LOOKUP_GLSL
#define CHIARO_SHADOW_LOOKUP_GLSL

// A world point in view v: its atlas uv (xy), window depth (z) and light-space depth (w).
vec4 shadowProject(ShadowViewGpu v, vec3 p) {
    vec4 c = v.worldToClip * vec4(p, 1.0f);
    vec3 s = c.xyz / c.w * 0.5f + 0.5f;
    return vec4(v.rect.xy + s.xy * v.rect.zw, s.z, c.w);
}

// Whether a projected point lies inside view v's tile and depth range.
bool shadowInside(ShadowViewGpu v, vec4 c) {
    return c.z < 1.0f && c.w > 0.0f && all(greaterThanEqual(c.xy, v.rect.xy)) &&
           all(lessThanEqual(c.xy, v.rect.xy + v.rect.zw));
}

// The view of light L that holds world point p at view depth z (the eye's): a point light's
// face, a spot's view, or the cascade whose range holds z.
int shadowViewOf(ShadowLightGpu L, vec3 p, float z) {
    if (L.views.z == 0) return L.views.x + pointShadowFace(p - L.position.xyz);
    int c = 0;
    while (c < L.views.y - 1 && z > L.cascadeEnd[c]) ++c;
    return L.views.x + c;
}

// Visibility of a point in a medium (no surface, so no normal offset): one bilinear compare,
// biased by `texels` texels of depth along the light; 1 outside the maps.
float volumeShadow(ShadowLightGpu L, vec3 p, float z, float texels) {
    ShadowViewGpu v = views[shadowViewOf(L, p, z)];
    vec4 c = shadowProject(v, p);
    if (!shadowInside(v, c)) return 1.0f;
    vec3 l = L.views.z == 2 ? -L.position.xyz : normalize(L.position.xyz - p);
    float texelW = v.texel.x * (v.texel.y > 0.5f ? c.w : 1.0f);
    vec4 b = shadowProject(v, p + l * (texels * texelW));
    // Half a texel inside the tile: the bilinear compare must not read the next tile.
    vec2 inset = vec2(0.5f / float(textureSize(uAtlas, 0).x));
    return texture(uAtlas, vec3(clamp(c.xy, v.rect.xy + inset, v.rect.xy + v.rect.zw - inset), b.z));
}

#endif
