#pragma once
// Bloom in cd/m²: the bright part of the frame (above a threshold, soft knee) is spread
// by a mip chain — down with 4-tap box filters, up with 3×3 tents — and composited as
//     out = hdr + strength · (spread − bright),
// which moves energy instead of adding it: the frame's total luminance is unchanged
// (Jimenez 2014's chain; the glare and star filters of the lecture come later).
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/render/graph.h"
#include "chiaro/render/hdr_target.h"

#include <vector>

namespace chiaro::glsl {
#include "common/bloom_params.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

/// The C++ mirror of the bloom shaders' std140 BloomBlock.
struct BloomBlock {
    alignas(16) glsl::BloomParams params;
};

/// In a frame graph ("bloom") it reads `hdr` and `adaptation` and produces `bloomed`
/// (RGBA16F, the output's size).
class BloomPass final : public RenderPass {
  public:
    struct Params {
        float strength = 0.04f; ///< fraction of the bright energy that is spread
        float threshold = 4.0f; ///< × the adapted luminance (relative) or cd/m² (absolute)
        bool relative = true;   ///< threshold relative to the GPU's adapted luminance
        float knee = 0.5f;      ///< soft knee, a fraction of the threshold
        /// The first downsample: box (2×2), 13-tap (Jimenez 2014), or 13-tap with the Karis
        /// average against fireflies (bloom_prefilter.comp).
        enum class Filter { Box = 0, Tap13 = 1, Karis = 2 } filter = Filter::Box;
        /// The glare of the eye instead of game bloom (--glare spencer): Spencer et al.
        /// 1995's photopic PSF approximated by the chain's levels for the frame's field of
        /// view (bloom_eye_composite.comp); threshold, knee and strength are not used.
        bool eye = false;
        /// Throws ParameterError("bloom strength" …) for a strength outside [0, 1], a
        /// negative threshold or a knee outside [0, 1].
        void validate() const;
        bool operator==(const Params&) const = default;
    };
    /// Chain of up to `levels` half-resolution steps for frames of width × height stored as
    /// `target` says.
    BloomPass(int width, int height, int levels = 6, const HdrTarget& target = {});
    /// The pass of a frame graph, for frames of width × height.
    BloomPass(int width, int height, const Params& params, int levels = 6,
              const HdrTarget& target = {});
    /// `adaptation`: the adaptation state buffer (needed when params.relative);
    /// `degreesPerPixel`: the frame's angular pixel size (params.eye).
    void run(const gpu::Texture2D& hdr, const gpu::Texture2D& out, const Params& params,
             const gpu::Buffer* adaptation, float degreesPerPixel = 0.05f) const;
    /// The eye mode's weights for a chain of `levels` at `degreesPerPixel` in a frame whose
    /// corners are `frameRadius` pixels from its centre: [0] the pixel's own share, [1 + l]
    /// level l's. They sum to the PSF's share within the frame (the rest leaves it).
    static std::vector<float> eyeWeights(int levels, float degreesPerPixel, float frameRadius);
    int levels() const { return m_levels; }
    /// New parameters for the next frames (validated); the chain stays as it is.
    void setParams(const Params& params);
    const gpu::Program& compositeProgram() const { return m_composite; }
    const gpu::Program& prefilterProgram() const { return m_prefilter; }

    std::string name() const override { return "bloom"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    Params m_params;
    HdrTarget m_target;
    HdrTargetInput m_hdr;
    ResourceId m_adaptation, m_out;
    int m_levels;
    gpu::Texture2D m_chain;
    gpu::Program m_prefilter, m_down, m_up, m_composite, m_eyeComposite;
    mutable gpu::Buffer m_block; // BloomBlock, uploaded every frame
};

} // namespace chiaro::render
