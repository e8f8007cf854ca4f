#pragma once
// The global curves of global_tone_map.glsl as functors for apply.h's row loops: the
// luminance curves by their kTone* id with a GlobalToneCurve's parameters, the filmic
// curves one type each. Forced inline and defined with no target of their own, so that a
// SIMD kernel compiled per target (global_curve_kernels.cpp) may inline and vectorise them.
#include "chiaro/tonemap/global_tone_map.h"
#include "chiaro/tonemap/operators.h"
#include "chiaro/tonemap/tone_curves.h"

namespace chiaro::curves {

/// Ld of scaled world luminance L for a luminance-based curve (linear, reinhard,
/// ward-contrast, drago).
template <int kOp>
struct Luminance {
    const GlobalToneCurve& g;
    [[gnu::always_inline]] float operator()(float L) const {
        return glsl::globalLuminanceCurve(kOp, L, g.whiteSq, g.lwMax, g.bias, g.ldScale);
    }
};

#define CHIARO_CHANNEL_CURVE(Name, fn)                                                             \
    struct Name {                                                                                  \
        [[gnu::always_inline]] glm::vec3 operator()(glm::vec3 c) const { return fn(c); }           \
    };
CHIARO_CHANNEL_CURVE(Aces, glsl::acesNarkowicz)
CHIARO_CHANNEL_CURVE(AcesHill, glsl::acesHill)
CHIARO_CHANNEL_CURVE(Hable, glsl::hable)
CHIARO_CHANNEL_CURVE(PbrNeutral, glsl::pbrNeutral)
CHIARO_CHANNEL_CURVE(Agx, glsl::agx)
#undef CHIARO_CHANNEL_CURVE

} // namespace chiaro::curves
