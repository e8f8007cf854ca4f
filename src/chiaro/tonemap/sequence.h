#pragma once
// Tone-mapping a sequence of frames (a video, a rendered camera path, a time-lapse) with the
// eye's adaptation carried from frame to frame, so that the picture neither flickers with
// each frame's statistics nor jumps at a cut from dark to light: it adapts, as the
// renderer's eye-adaptation pass does.
//
// What each operator carries (ToneMapSettings::sequence points at the state):
//  - the global curves (reinhard, drago, the filmic ones …) and the blue shift: the
//    adaptation luminance, the frame's log-average followed by common/adaptation.glsl
//    (the renderer's formula: exponential in log L, τ 0.4 s towards light, 4 s towards dark);
//    and, at the same rates, the frame's robust range (the 1st and 99th percentiles) and
//    its maximum, from which Reinhard's automatic key and white and Drago's maximum come:
//    so they glide too instead of jumping with each frame's highlights;
//  - mantiuk08: the tone curve's nodes through Mantiuk08TemporalFilter (pfstmo's
//    third-order Butterworth at 0.5 Hz, for any frame rate);
//  - segmented: the adaptation map A(x), each pixel following its own log luminance at the
//    rates above, and the global log-average;
//  - durand02: the anchor B_99 moved by ln(adapted / frame log-average), as the renderer's;
//  - the others (reinhard-local, ward-histogram, ward-contrast, linear) map each frame on
//    its own.
// The first frame (and any frame after a cut the caller signals with reset()) adapts at once.
#include "chiaro/core/image.h"
#include "chiaro/tonemap/global_tone_map.h"
#include "chiaro/tonemap/mantiuk08.h"

#include <memory>
#include <optional>
#include <string>

namespace chiaro {

struct TemporalAdaptation {
    double fps = 25;       ///< frames per second, (1, 1000]
    double tauLight = 0.4; ///< seconds, towards brighter (the renderer's default)
    double tauDark = 4.0;  ///< seconds, towards darker
    /// Throws ParameterError naming the parameter out of its domain.
    void validate() const;
};

/// The state a sequence carries between frames; one per sequence, frames in order.
class ToneMapSequence {
  public:
    explicit ToneMapSequence(const TemporalAdaptation& adaptation = {});
    ToneMapSequence(ToneMapSequence&&) noexcept;
    ToneMapSequence& operator=(ToneMapSequence&&) noexcept;
    ~ToneMapSequence();

    const TemporalAdaptation& adaptation() const { return m_adaptation; }
    int frames() const { return m_frames; } ///< frames begun so far
    /// The next frame adapts at once (a cut).
    void reset();

    /// Called once per frame by toneMap(): the adapted luminance after a frame whose own
    /// log-average is `logAverage` (> 0; else the state is kept), in the frame's units.
    double beginFrame(double logAverage);
    /// The same for the whole frame measurement: each of the log-average, the robust range
    /// (low, high) and the maximum follows its own value at the adaptation rates (a value
    /// <= 0, a frame without that measure, keeps its state).
    glsl::FrameLuminance beginFrame(const glsl::FrameLuminance& frame);
    /// The adapted log-average of the current frame (after beginFrame).
    double adaptedLogAverage() const { return m_logAverage; }
    /// segmented: moves this frame's adaptation map A (log10, one channel) towards the
    /// previous frame's at the adaptation rates, and keeps it for the next frame. A map of
    /// another size (or the first frame) is kept as it is.
    void adaptMap(Image& A);
    /// mantiuk08: the curve through the sequence's temporal filter (made on first use for
    /// `display`, reset when the display changes).
    Mantiuk08Curve filterCurve(const Mantiuk08Curve& raw, const DisplayModel& display);

  private:
    /// The next adapted value of `state` after a frame measuring `target` (at once on the
    /// first frame or after a cut; kept when the frame has no such measure).
    double follow(double state, double target) const;
    TemporalAdaptation m_adaptation;
    int m_frames = 0;
    bool m_reset = true, m_mapReset = true;
    double m_logAverage = 0;
    glsl::FrameLuminance m_range{}; ///< adapted low, high and maxLuminance
    Image m_map;
    std::unique_ptr<Mantiuk08TemporalFilter> m_filter;
    std::string m_filterDisplay;
};

} // namespace chiaro
