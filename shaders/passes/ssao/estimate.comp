// Screen-space AO, step 3: one estimator of common/ssao.glsl per pixel (the method is
// CHIARO_SSAO_METHOD, so each program carries only its own). At half resolution
// (uFrameParams.scale = 2) output pixel p samples the full-resolution texel 2p. The
// parameters are one uniform block (common/ssao_params.glsl).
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

layout(std140, binding = 0) uniform SsaoBlock {
    SsaoSettings uSettings;
    SsaoCamera uCamera;
    SsaoFrame uFrameParams;
};

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 outSize = imageSize(uAo);
    if (p.x >= outSize.x || p.y >= outSize.y) return;
    ivec2 t = p * uFrameParams.scale;
    float depth = texelFetch(uDepthMips, t, 0).r;
    vec3 n = octDecode(texelFetch(uNormal, t, 0).rg);
    vec4 result = vec4(1.0f, n);
    if (depth < uFrameParams.backgroundDepth) {
        vec2 blue = vec2(texelFetch(uBlueNoise, p & 63, 0).r,
                         texelFetch(uBlueNoise, (p + ivec2(32, 17)) & 63, 0).r);
        result = ssaoEstimate(CHIARO_SSAO_METHOD, 0, uCamera, uSettings, vec2(t) + 0.5f, depth,
                              n, uFrameParams.noiseKind, uvec2(p), blue, uFrameParams.frame,
                              uFrameParams.iterations);
    }
    imageStore(uAo, p, vec4(result.x, 0.0f, 0.0f, 0.0f));
    if (uFrameParams.writeBent != 0) imageStore(uBent, p, vec4(result.yzw, 0.0f));
}
