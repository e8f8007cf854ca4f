#pragma once
// Durand & Dorsey 2002 on the GPU: the tone-mapping pass's bilateral-grid local operator
// (ToneMapPass::setDurand), the CPU operator of chiaro/tonemap/durand.h step for step on the
// grid of Chen, Paris & Durand 2007 ("Real-time edge-aware image processing with the
// bilateral grid"), every frame with no read-back:
//   1. durand_range.comp      ln intensity per pixel; the frame's intensity range (atomics)
//   2. durand_splat.comp      one work-group per spatial cell gathers its pixels into the
//                             range cells (integer sums in shared memory: exact, any order)
//   3. durand_blur.comp ×3    Gaussian of 2 cells along range, x, y (the CPU's taps)
//   4. durand_slice.comp      trilinear read of the base layer B; histogram of B
//   5. durand_percentiles.comp  B_1, B_99 (histogram of 16384 bins, within-bin placement),
//                             the compression and the colour saturation
//   6. durand_output.comp     the operator's output, the display encoding
// What differs from the CPU: the percentiles come from the histogram rather than an exact
// selection (the tests bound the effect); the grid spans at most kDurandMaxRange ln units
// (21 decades) below the brightest pixel, darker pixels sharing its bottom cell; with the
// renderer's eye adaptation the anchor B_99 moves by the adaptation buffer's ln(adapted /
// measured) (durand_output.comp). Parameters: DurandGridParams (common/durand_params.glsl).
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/render/hdr_target.h"
#include "chiaro/tonemap/durand.h"

#include <cstdint>
#include <string>
#include <vector>

namespace chiaro::glsl {
#include "common/durand_params.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

/// The C++ mirror of the shaders' std140 DurandBlock.
struct DurandBlock {
    alignas(16) glsl::DurandGridParams grid;
};

/// How far below the frame's brightest pixel the GPU grid reaches, ln units (21 decades).
inline constexpr float kDurandMaxRange = 48.0f;
/// The most range cells a grid may have (the splat's shared memory: 8 bytes each).
inline constexpr int kDurandMaxDepth = 2048;
/// The largest grid the pass allocates (two buffers of it), bytes.
inline constexpr std::uint64_t kDurandMaxGridBytes = std::uint64_t(1) << 30;

/// The block for frames of width × height (throws ParameterError when its grid would take
/// more than kDurandMaxGridBytes: a sigma_s of a few pixels on a large frame).
glsl::DurandGridParams durandGridParams(int width, int height, const DurandParams& params,
                                        float saturation);

class DurandGpu {
  public:
    /// Compiles the programs for input textures stored as `target` says, writing the
    /// display signal the defines `outputDefines` choose (ToneMapPass's).
    DurandGpu(const DurandParams& params, const HdrTarget& target,
              const std::vector<std::string>& outputDefines);
    /// Maps `hdr` into `out` (`outFormat`: RGBA8 or RGBA16): the ToneMapBlock at uniform
    /// binding 0 and, for the frame from buffers, the luminance and adaptation buffers at
    /// storage bindings 1 and 2 are the caller's; `saturation` is the curve's.
    void dispatch(const gpu::Texture2D& hdr, const gpu::Texture2D& out, GLenum outFormat,
                  const gpu::Texture2D& blueNoise, float saturation);
    /// B_1, B_99, cf and s of the last frame (a read-back: for tests and reports).
    struct Report {
        float baseLow, baseHigh, compression, saturation;
    };
    Report report() const;
    /// The output program (tests check the DurandBlock's layout against its mirror).
    const gpu::Program& outputProgram() const { return m_output; }

  private:
    DurandParams m_params;
    gpu::Program m_range, m_splat, m_blur, m_slice, m_percentiles, m_output;
    gpu::Buffer m_block, m_frame, m_taps, m_gridA, m_gridB;
    gpu::Texture2D m_l, m_base;
    glsl::DurandGridParams m_grid{};
    float m_saturation = -1;
};

} // namespace chiaro::render
