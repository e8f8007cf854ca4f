#pragma once
// Luminance measurement and eye adaptation on the GPU. The measurement gives the
// log-average (Reinhard eq. 1), min/max, percentiles and a percentile-trimmed average;
// adaptation moves an adapted luminance towards that trimmed average with separate time
// constants for light and dark, all in GPU buffers (read back only by tests and --profile).
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/program.h"

namespace chiaro::glsl {
#include "common/exposure.glsl"
} // namespace chiaro::glsl

namespace chiaro::gpu {

/// Mirrors the `Result` buffer of shaders/exposure/luminance_layout.glsl.
struct LuminanceResult {
    float logAverage, minLuminance, maxLuminance, lowLuminance, highLuminance, trimmedAverage,
        pixelCount, positivePixels;
};

using glsl::ev100FromLuminance;
using glsl::luminanceFromEv100;

/// Mirrors the `Adaptation` buffer of shaders/exposure/luminance_layout.glsl.
struct AdaptationState {
    float adaptedLuminance, targetLuminance, ev100, exposure;
};

/// Width of one histogram bin in stops (log2 L), for tolerances.
inline constexpr float kLuminanceBinStops = 40.0f / 256.0f;

class LuminancePass {
  public:
    struct Params {
        float delta = 1e-5f;        ///< inside the log-average
        float lowPercentile = 1.0f; ///< of positive luminance
        float highPercentile = 99.0f;
    };
    LuminancePass(); ///< compiles; allocates its buffers once
    void run(const Texture2D& hdr, const Params& params);
    LuminanceResult read() const; ///< read-back (stalls): tests and reports only
    const Buffer& result() const { return m_result; }

  private:
    Program m_measure, m_resolve;
    Buffer m_measureBuffer, m_result;
};

class AdaptationPass {
  public:
    /// Defaults: towards light τ = 0.4 s (photopic adaptation to brighter takes a fraction
    /// of a second), towards dark τ = 4 s (dark adaptation takes seconds to minutes; engines
    /// use 1–5 s so that walking into a room stays watchable).
    struct Params {
        float tauLight = 0.4f, tauDark = 4.0f;
        float minLuminance = 1e-3f, maxLuminance = 1e6f; ///< clamp of the adapted luminance
        float key = 0.18f;
    };
    AdaptationPass();
    /// One frame: `dt` seconds since the last; `reset` jumps to the target (camera cut).
    void run(const LuminancePass& luminance, float dt, const Params& params, bool reset);
    AdaptationState read() const;
    const Buffer& state() const { return m_state; }

  private:
    Program m_program;
    Buffer m_state;
};

} // namespace chiaro::gpu
