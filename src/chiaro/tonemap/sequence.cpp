#include "chiaro/tonemap/sequence.h"

#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/core/parallel.h"

#include <cmath>

namespace chiaro::glsl {
#include "common/adaptation.glsl"
} // namespace chiaro::glsl

namespace chiaro {

void TemporalAdaptation::validate() const {
    if (!(fps > 1 && fps <= 1000))
        throw ParameterError("fps", fmt::format("must be within (1, 1000] (got {})", fps));
    if (!(tauLight > 0 && tauLight <= 1e4))
        throw ParameterError("tau light",
                             fmt::format("must be within (0, 1e4] s (got {})", tauLight));
    if (!(tauDark > 0 && tauDark <= 1e4))
        throw ParameterError("tau dark",
                             fmt::format("must be within (0, 1e4] s (got {})", tauDark));
}

ToneMapSequence::ToneMapSequence(const TemporalAdaptation& adaptation) : m_adaptation(adaptation) {
    m_adaptation.validate();
}
ToneMapSequence::ToneMapSequence(ToneMapSequence&&) noexcept = default;
ToneMapSequence& ToneMapSequence::operator=(ToneMapSequence&&) noexcept = default;
ToneMapSequence::~ToneMapSequence() = default;

void ToneMapSequence::reset() {
    m_reset = m_mapReset = true;
    m_filter.reset();
}

double ToneMapSequence::follow(double state, double target) const {
    if (!(target > 0) || !std::isfinite(target)) return state; // nothing measured: keep
    if (m_reset || !(state > 0)) return target;                // the first frame, or a cut
    return double(glsl::adaptLuminance(float(state), float(target), float(1 / m_adaptation.fps),
                                       float(m_adaptation.tauLight), float(m_adaptation.tauDark)));
}

double ToneMapSequence::beginFrame(double logAverage) {
    ++m_frames;
    m_logAverage = follow(m_logAverage, logAverage);
    if (logAverage > 0 && std::isfinite(logAverage)) m_reset = false; // adapted from here on
    return m_logAverage;
}

glsl::FrameLuminance ToneMapSequence::beginFrame(const glsl::FrameLuminance& frame) {
    m_range.low = float(follow(m_range.low, frame.low));
    m_range.high = float(follow(m_range.high, frame.high));
    m_range.maxLuminance = float(follow(m_range.maxLuminance, frame.maxLuminance));
    glsl::FrameLuminance adapted = m_range;
    adapted.adapted = float(beginFrame(double(frame.adapted))); // clears the reset last
    // The range's ends adapt at their own pace; keep them ordered.
    adapted.high = std::max(adapted.high, adapted.low);
    adapted.maxLuminance = std::max(adapted.maxLuminance, adapted.high);
    return adapted;
}

void ToneMapSequence::adaptMap(Image& A) {
    if (m_mapReset || m_map.width() != A.width() || m_map.height() != A.height()) {
        m_map = A.clone();
        m_mapReset = false;
        return;
    }
    const float dt = float(1 / m_adaptation.fps);
    const float kLight =
        glsl::adaptationStep(true, dt, float(m_adaptation.tauLight), float(m_adaptation.tauDark));
    const float kDark =
        glsl::adaptationStep(false, dt, float(m_adaptation.tauLight), float(m_adaptation.tauDark));
    parallelRows(A.height(), [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            float* a = A.row(y);
            float* prev = m_map.row(y);
            for (int x = 0; x < A.width(); ++x) {
                const float d = a[x] - prev[x]; // log10: > 0 is brighter
                const float k = d > 0 ? kLight : kDark;
                prev[x] += k * d;
                a[x] = prev[x];
            }
        }
    });
}

Mantiuk08Curve ToneMapSequence::filterCurve(const Mantiuk08Curve& raw,
                                            const DisplayModel& display) {
    if (!m_filter || m_filterDisplay != display.describe()) {
        m_filter = std::make_unique<Mantiuk08TemporalFilter>(m_adaptation.fps, display);
        m_filterDisplay = display.describe();
    }
    return m_filter->filter(raw);
}

} // namespace chiaro
