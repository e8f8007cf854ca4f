#pragma once
// The volume pass's ray march on the CPU (render/passes/volume/: the GPU's), from the same
// parameter block and the shared formulas (common/dvr.glsl), with the GL texture units'
// filtering written out: trilinear samples clamped to the edge, the transfer function's table
// sampled linearly between texel centres. For tests (GPU = CPU) and as the definition of
// what the pass computes.
#include "chiaro/core/glsl.h"
#include "chiaro/volume/volume.h"

#include <glm/vec4.hpp>
#include <span>
#include <vector>

namespace chiaro::glsl {
#include "common/volume_params.glsl"
} // namespace chiaro::glsl

namespace chiaro {

/// Each pixel's (scattered radiance towards the eye, cd/m²; transmittance) over a
/// width × height frame (rows bottom to top, as GL's), for the camera and volume of `p`.
/// `transfer` and `integral` are the tables the pass uploads (TransferFunction::table and
/// ::integral); `light` the light volume, (T_sun, local AO) at p.lightSize samples, x fastest
/// (read where p.lightVolume is set); `viewDepth` (empty: no geometry) each pixel's linear
/// view depth, 0 where none.
std::vector<glm::vec4> dvrReference(const Volume& volume, std::span<const glm::vec4> transfer,
                                    std::span<const glm::vec4> integral,
                                    const glsl::VolumeParams& p, int width, int height,
                                    std::span<const glm::vec2> light = {},
                                    std::span<const float> viewDepth = {});

} // namespace chiaro
