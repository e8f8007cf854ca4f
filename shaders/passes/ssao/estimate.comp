// Screen-space AO, step 3: one estimator of common/ssao.glsl per pixel (the method is
// CHIARO_SSAO_METHOD, so each program carries only its own). At half resolution
// (uScale = 2) output pixel p samples the full-resolution texel 2p.
#include "common/lighting.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uDepthMips;    // linear depth, R32F MIP chain
layout(binding = 1) uniform sampler2D uBlurredDepth; // for the halo fix
layout(binding = 2) uniform sampler2D uNormal;       // G-buffer: octahedral view normal
layout(binding = 3) uniform sampler2D uBlueNoise;    // R8, 64x64
layout(binding = 0, r16f) uniform writeonly image2D uAo;
layout(binding = 1, rgba16f) uniform writeonly image2D uBent;

#define SsaoDepthSource int
float ssaoFetchDepth(SsaoDepthSource src, vec2 pixel, int lod) {
    // Level sizes from level 0: llvmpipe's textureSize() with a lod that varies from pixel to
    // pixel returned sizes that let fetches run past the level's edge (measured; reads came
    // back as 0). A uniform lod is fine (the blur and bloom use one).
    ivec2 size = max(textureSize(uDepthMips, 0) >> lod, ivec2(1));
    // Clamp below before shifting: a negative coordinate must not depend on how the
    // driver shifts signed integers.
    ivec2 t = min(max(ivec2(floor(pixel)), ivec2(0)) >> lod, size - 1);
    return texelFetch(uDepthMips, t, lod).r;
}
float ssaoFetchBlurredDepth(SsaoDepthSource src, vec2 pixel) {
    ivec2 size = textureSize(uBlurredDepth, 0);
    return texelFetch(uBlurredDepth, clamp(ivec2(floor(pixel)), ivec2(0), size - 1), 0).r;
}
#include "common/ssao.glsl"

#ifndef CHIARO_SSAO_METHOD
#define CHIARO_SSAO_METHOD 3
#endif

uniform vec2 uSize;      // level-0 (full-resolution) size, pixels
uniform vec2 uNdcToView; // tan of the half field of view, x and y
uniform float uBackgroundDepth; // linear depths at or beyond this are sky
uniform int uScale;      // 1 full resolution, 2 half
uniform float uRadius;
uniform int uSamples;
uniform int uSteps;
uniform float uBias;
uniform float uFalloff;
uniform float uThickness;
uniform int uNormalise;
uniform int uHalo;
uniform int uUseMips;
uniform float uMaxPixelRadius;
uniform int uNoiseKind;
uniform int uFrame;
uniform int uIterations;
uniform int uWriteBent;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 outSize = imageSize(uAo);
    if (p.x >= outSize.x || p.y >= outSize.y) return;
    ivec2 t = p * uScale;
    float depth = texelFetch(uDepthMips, t, 0).r;
    vec3 n = octDecode(texelFetch(uNormal, t, 0).rg);
    vec4 result = vec4(1.0f, n);
    if (depth < uBackgroundDepth) {
        SsaoCamera cam = SsaoCamera(uSize, uNdcToView);
        SsaoSettings s = SsaoSettings(uRadius, uSamples, uSteps, uBias, uFalloff, uThickness,
                                      uNormalise, uHalo, uUseMips, uMaxPixelRadius);
        vec2 blue = vec2(texelFetch(uBlueNoise, p & 63, 0).r,
                         texelFetch(uBlueNoise, (p + ivec2(32, 17)) & 63, 0).r);
        result = ssaoEstimate(CHIARO_SSAO_METHOD, 0, cam, s, vec2(t) + 0.5f, depth, n,
                              uNoiseKind, uvec2(p), blue, uFrame, uIterations);
    }
    imageStore(uAo, p, vec4(result.x, 0.0f, 0.0f, 0.0f));
    if (uWriteBent != 0) imageStore(uBent, p, vec4(result.yzw, 0.0f));
}
