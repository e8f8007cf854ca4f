#pragma once
// Eye adaptation on the GPU: an adapted luminance moves towards the measured frame's trimmed
// average with separate time constants for light and dark, and gives the exposure, all in a
// GPU buffer (read back only by tests and --profile).
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/program.h"
#include "chiaro/render/passes/luminance/luminance_pass.h"

#include <optional>

namespace chiaro::glsl {
#include "common/adaptation_params.glsl"
#include "common/exposure.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

using glsl::ev100FromLuminance;
using glsl::luminanceFromEv100;

/// Mirrors the `Adaptation` buffer of shaders/common/luminance_layout.glsl.
struct AdaptationState {
    float adaptedLuminance, targetLuminance, ev100, exposure, measuredLuminance;
};

/// The C++ mirror of adapt_exposure.comp's std140 AdaptationBlock.
struct AdaptationBlock {
    alignas(16) glsl::AdaptationParams params;
};

/// In a frame graph ("adaptation") it reads `luminance` and publishes its state buffer as
/// `adaptation`; a manual EV100 pins the adapted luminance, and without adaptation every
/// frame jumps to its target.
class AdaptationPass final : public RenderPass {
  public:
    /// Defaults: towards light τ = 0.4 s (photopic adaptation to brighter takes a fraction
    /// of a second), towards dark τ = 4 s (dark adaptation takes seconds to minutes; engines
    /// use 1–5 s so that walking into a room stays watchable).
    struct Params {
        float tauLight = 0.4f, tauDark = 4.0f;
        float minLuminance = 1e-3f, maxLuminance = 1e6f; ///< clamp of the adapted luminance
        float key = 0.18f;
        /// Target the frame's log-average (Reinhard eq. 1, as `chiaro tonemap`) instead of
        /// the trimmed average of the 1st–99th percentiles.
        bool logAverageTarget = false;
        /// Throws ParameterError: a time constant that is not positive, a key outside
        /// (0, 1], an empty clamp range.
        void validate() const;
        bool operator==(const Params&) const = default;
    };
    AdaptationPass();
    /// The pass of a frame graph. `ev100`: manual exposure (unset: automatic); `adapt` false:
    /// no inertia, every frame is exposed for itself, for its log-average (as a still image
    /// is by `chiaro tonemap`).
    AdaptationPass(const Params& params, std::optional<float> ev100, bool adapt);
    /// One frame: `dt` seconds since the last; `reset` jumps to the target (camera cut).
    void run(const LuminancePass& luminance, float dt, const Params& params, bool reset);
    void run(const gpu::Buffer& luminanceResult, float dt, const Params& params, bool reset);
    AdaptationState read() const;
    /// New time constants, key and manual exposure for the next frames; the adapted
    /// luminance carries on from where it is.
    void setParams(const Params& params, std::optional<float> ev100);
    const gpu::Buffer& state() const { return m_state; }
    const gpu::Program& program() const { return m_program; }

    std::string name() const override { return "adaptation"; }
    void declare(PassBuilder& builder) override;
    void execute(const PassContext& context) override;

  private:
    Params m_params;
    std::optional<float> m_ev100;
    bool m_adapt = true;
    ResourceId m_luminance;
    gpu::Program m_program;
    gpu::Buffer m_state;
    gpu::Buffer m_block; // AdaptationBlock, uploaded every frame
};

} // namespace chiaro::render
