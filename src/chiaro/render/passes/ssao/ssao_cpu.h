#pragma once
// The screen-space AO estimators of shaders/common/ssao.glsl executed on the CPU, on the
// GPU pass's own inputs read back (linear depth MIP chain, blurred depth, G-buffer
// normals): the plumbing check that the GPU ran the shared formula on the buffers we think
// it did, and a way to debug one pixel with a debugger.
#include "chiaro/render/passes/ssao/ssao_pass.h"

#include <glm/vec4.hpp>
#include <vector>

namespace chiaro::render {

struct SsaoInputs {
    int width = 0, height = 0;
    std::vector<std::vector<float>> depthLevels; ///< linear depth per MIP level, GL rows
    std::vector<glm::ivec2> levelSizes;
    std::vector<float> blurredDepth;
    std::vector<glm::vec2> normals; ///< octahedral, as stored in the G-buffer
};

/// Reads the inputs of the last ScreenSpaceAoPass::run back from the GPU.
SsaoInputs readSsaoInputs(const ScreenSpaceAoPass& pass, const GBufferView& gbuffer);

/// The estimate pass on the CPU at full resolution: per pixel (GL rows) x = accessibility,
/// yzw = bent normal (GTAO) or the normal; background pixels give (1, n).
std::vector<glm::vec4> estimateSsaoOnCpu(const SsaoInputs& inputs, const SsaoParams& params,
                                         const glm::mat4& projection, int frame = 0);

} // namespace chiaro::render
