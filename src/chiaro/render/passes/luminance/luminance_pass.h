#pragma once
// Luminance measurement on the GPU: the log-average (Reinhard eq. 1), min/max, percentiles
// and a percentile-trimmed average of an HDR frame, in a GPU buffer (read back only by tests
// and --profile).
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/render/graph.h"
#include "chiaro/render/hdr_target.h"

namespace chiaro::glsl {
#include "common/luminance_params.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

/// The C++ mirror of the measurement shaders' std140 LuminanceBlock.
struct LuminanceBlock {
    alignas(16) glsl::LuminanceParams params;
};

/// Mirrors the `Result` buffer of shaders/common/luminance_layout.glsl.
struct LuminanceResult {
    float logAverage, minLuminance, maxLuminance, lowLuminance, highLuminance, trimmedAverage,
        pixelCount, positivePixels;
};

/// Width of one histogram bin in stops (log2 L), for tolerances.
inline constexpr float kLuminanceBinStops = 40.0f / 256.0f;
/// The histogram's bins and the log2 L of its lower edge (luminance_layout.glsl).
inline constexpr int kLuminanceHistogramBins = 256;
inline constexpr float kLuminanceHistogramLog2Min = -20.0f;

/// In a frame graph ("luminance") it reads `hdr` (in any HdrTarget, decoded to cd/m²) and
/// publishes its result buffer as `luminance`.
class LuminancePass final : public RenderPass {
  public:
    struct Params {
        float delta = 1e-5f;        ///< inside the log-average
        float lowPercentile = 1.0f; ///< of positive luminance
        float highPercentile = 99.0f;
        bool operator==(const Params&) const = default;
    };
    LuminancePass(); ///< compiles; allocates its buffers once
    /// `target`: how the texture given to run() stores the frame.
    explicit LuminancePass(const Params& params, const HdrTarget& target = {});
    /// A packed or pre-exposed target needs its HdrTargetBlock bound (HdrTargetInput).
    void run(const gpu::Texture2D& hdr, const Params& params);
    LuminanceResult read() const; ///< read-back (stalls): tests and reports only
    /// The last frame's histogram of positive luminance: kLuminanceHistogramBins bins of
    /// log2 L, evenly from 2^-20 to 2^20 (luminance_layout.glsl). Read-back (stalls).
    std::vector<std::uint32_t> histogram() const;
    const gpu::Program& resolveProgram() const { return m_resolve; }
    const gpu::Buffer& result() const { return m_result; }

    std::string name() const override { return "luminance"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    Params m_params;
    HdrTarget m_target;
    HdrTargetInput m_hdr;
    gpu::Program m_measure, m_resolve;
    gpu::Buffer m_measureBuffer, m_result;
    gpu::Buffer m_block; // LuminanceBlock, uploaded every frame
};

} // namespace chiaro::render
