#include "chiaro/render/passes/ssao/ssao_cpu.h"

#include "chiaro/core/glsl.h"
#include "chiaro/core/parallel.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/io/encode.h"

#include <algorithm>

namespace chiaro::glsl {
// The depth source of the shared estimators: the read-back textures, fetched the way
// estimate.comp's texelFetch does (clamped to the edge of each MIP level).
struct SsaoDepthSource {
    const chiaro::render::SsaoInputs* in;
};
inline float ssaoFetchDepth(SsaoDepthSource src, vec2 pixel, int lod) {
    const glm::ivec2 size = src.in->levelSizes[std::size_t(lod)];
    const int x = std::min(std::max(int(std::floor(pixel.x)), 0) >> lod, size.x - 1);
    const int y = std::min(std::max(int(std::floor(pixel.y)), 0) >> lod, size.y - 1);
    return src.in
        ->depthLevels[std::size_t(lod)][std::size_t(y) * std::size_t(size.x) + std::size_t(x)];
}
inline float ssaoFetchBlurredDepth(SsaoDepthSource src, vec2 pixel) {
    const int x = std::clamp(int(std::floor(pixel.x)), 0, src.in->width - 1);
    const int y = std::clamp(int(std::floor(pixel.y)), 0, src.in->height - 1);
    return src.in->blurredDepth[std::size_t(y) * std::size_t(src.in->width) + std::size_t(x)];
}
#include "common/lighting.glsl"
#include "common/ssao.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

SsaoInputs readSsaoInputs(const ScreenSpaceAoPass& pass, const GBufferView& gbuffer) {
    SsaoInputs in;
    in.width = gbuffer.width();
    in.height = gbuffer.height();
    GLint levels = 1;
    glGetTextureParameteriv(pass.linearDepth().id(), GL_TEXTURE_IMMUTABLE_LEVELS, &levels);
    for (int l = 0; l < levels; ++l) {
        in.depthLevels.push_back(gpu::readFloats(pass.linearDepth(), GL_RED, 1, l));
        in.levelSizes.emplace_back(std::max(1, in.width >> l), std::max(1, in.height >> l));
    }
    in.blurredDepth =
        pass.params().haloFix ? gpu::readFloats(pass.blurredDepth(), GL_RED, 1) : in.depthLevels[0];
    const std::vector<float> n = gpu::readFloats(*gbuffer.normal, GL_RG, 2);
    in.normals.resize(n.size() / 2);
    for (std::size_t i = 0; i < in.normals.size(); ++i) in.normals[i] = {n[2 * i], n[2 * i + 1]};
    return in;
}

std::vector<glm::vec4> estimateSsaoOnCpu(const SsaoInputs& in, const SsaoParams& params,
                                         const glm::mat4& projection, int frame) {
    // The GPU pass's block (full resolution: the replay reads the level-0 inputs).
    const SsaoEstimateBlock block = estimateBlock(params, in.width, in.height, projection, frame);
    const glsl::SsaoDepthSource src{&in};
    const auto& blue = blueNoise64();
    std::vector<glm::vec4> out(std::size_t(in.width) * std::size_t(in.height));
    parallelRows(in.height, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < in.width; ++x) {
                const std::size_t i = std::size_t(y) * std::size_t(in.width) + std::size_t(x);
                const float depth = in.depthLevels[0][i];
                const glm::vec3 n = glsl::octDecode(in.normals[i]);
                if (!(depth < block.frame.backgroundDepth)) {
                    out[i] = glm::vec4(1.0f, n);
                    continue;
                }
                const glm::vec2 b(blue[std::size_t((y & 63) * 64 + (x & 63))],
                                  blue[std::size_t(((y + 17) & 63) * 64 + ((x + 32) & 63))]);
                out[i] =
                    glsl::ssaoEstimate(int(params.method), src, block.camera, block.settings,
                                       glsl::vec2(float(x) + 0.5f, float(y) + 0.5f), depth, n,
                                       block.frame.noiseKind, glsl::uvec2(unsigned(x), unsigned(y)),
                                       b, block.frame.frame, block.frame.iterations);
            }
    });
    return out;
}

} // namespace chiaro::render
