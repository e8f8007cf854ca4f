#include "chiaro/tonemap/reinhard.h"

#include "chiaro/core/error.h"
#include "chiaro/tonemap/apply.h"
#include "chiaro/tonemap/global_tone_map.h"
#include "chiaro/tonemap/tone_curves.h"

#include <cmath>
#include <limits>

namespace chiaro {

// The formulas are those of shaders/common/global_tone_map.glsl, which the GPU uses too.
double reinhardAutoKey(double logAverage, double lmin, double lmax) {
    return glsl::reinhardAutoKey(float(logAverage), float(lmin), float(lmax));
}

double reinhardAutoWhite(double lmin, double lmax) {
    return glsl::reinhardAutoWhite(float(lmin), float(lmax));
}

void validateKey(std::optional<double> key) {
    if (key && !(*key > 0 && *key <= 1))
        throw ParameterError("key", fmt::format("must be within (0, 1] (got {})", *key));
}

void ReinhardParams::validate() const {
    validateKey(key);
    if (white == White::Value && !(whiteValue > 0))
        throw ParameterError("white", fmt::format("must be positive (got {})", whiteValue));
}

ReinhardResolved resolveReinhard(const ReinhardParams& params, const LuminanceStats& stats) {
    params.validate();
    ReinhardResolved r;
    r.logAverage = stats.logAverage > 0 ? stats.logAverage : 1.0;
    const bool haveRange = stats.positive > 0 && stats.low > 0 && stats.high > stats.low;
    if (params.key) {
        r.key = *params.key;
    } else if (haveRange) {
        r.key = reinhardAutoKey(r.logAverage, stats.low, stats.high);
        r.keyEstimated = true;
    }
    const double maxScaled = stats.max * r.scale();
    switch (params.white) {
    case ReinhardParams::White::Auto:
        if (haveRange) {
            r.white = reinhardAutoWhite(stats.low, stats.high);
            r.whiteEstimated = true;
        } else {
            r.white = maxScaled > 0 ? maxScaled : 1.0;
        }
        break;
    case ReinhardParams::White::Max:
        r.white = maxScaled > 0 ? maxScaled : 1.0;
        break;
    case ReinhardParams::White::Value:
        r.white = params.whiteValue;
        break;
    }
    return r;
}

Image reinhardGlobal(const Image& scene, const ReinhardResolved& params, float exposure,
                     float saturation) {
    const float scale = float(params.scale());
    const float whiteSq = float(params.white * params.white);
    return mapLuminance(scene, exposure * scale, saturation, ReinhardCurve{whiteSq});
}

} // namespace chiaro
