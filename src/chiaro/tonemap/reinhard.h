#pragma once
// Reinhard, Stark, Shirley, Ferwerda 2002, "Photographic tone reproduction for digital
// images" — the global operator — with the automatic parameter estimation of Reinhard,
// "Parameter estimation for photographic tone reproduction" (JGT 7(1), 2002).
//
//   L  = a / Lw_avg * Lw                           (eq. 2, Lw_avg = log-average)
//   Ld = L (1 + L / Lwhite^2) / (1 + L)             (eq. 4)
// Automatic key and white (the JGT paper; the lecture's slide "Выбор параметров"):
//   a      = 0.18 * 4^((2 log2 Lw_avg - log2 Lmin - log2 Lmax) / (log2 Lmax - log2 Lmin))
//   Lwhite = 1.5 * 2^(log2 Lmax - log2 Lmin - 5)
// Lmin and Lmax are robust percentiles of positive luminance (StatsOptions, default 1st
// and 99th), so a few hot or black pixels do not decide the mapping. Lwhite is in scaled
// luminance units (those of L). Where the image has no positive range (black, or one
// luminance everywhere) the estimate is undefined and the defaults a = 0.18, Lwhite =
// max(L) are used instead.
#include "chiaro/core/image.h"
#include "chiaro/tonemap/luminance_stats.h"
#include "chiaro/tonemap/tone_curves.h"

#include <optional>

namespace chiaro {

struct ReinhardParams {
    std::optional<double> key; ///< a in (0, 1]; empty = automatic (default)
    enum class White { Auto, Max, Value } white = White::Auto;
    double whiteValue = 1.0; ///< Lwhite when white == Value, scaled units, > 0
    /// Throws ParameterError naming the parameter that is outside its domain.
    void validate() const;
};

/// Throws ParameterError("key") unless the key is unset or in (0, 1].
void validateKey(std::optional<double> key);

/// The parameters after estimation.
struct ReinhardResolved {
    double key = 0.18, white = 1.0, logAverage = 1.0;
    bool keyEstimated = false, whiteEstimated = false;
    /// Scaled luminance L for world luminance Lw.
    double scale() const { return key / logAverage; }
};

/// a = 0.18 * 4^(...) of the JGT paper; lmin < lmax, both positive.
double reinhardAutoKey(double logAverage, double lmin, double lmax);
/// Lwhite = 1.5 * 2^(log2 lmax - log2 lmin - 5).
double reinhardAutoWhite(double lmin, double lmax);

ReinhardResolved resolveReinhard(const ReinhardParams& params, const LuminanceStats& stats);

/// Eq. 4 as a functor on scaled luminance L (for mapLuminance, whose input scale is
/// exposure * a / Lw_avg).
struct ReinhardCurve {
    float whiteSq;
    float operator()(float L) const { return reinhardExtended(L, whiteSq); }
};

/// Display-linear RGB in [0,1]. `exposure` multiplies the scaled luminance.
Image reinhardGlobal(const Image& scene, const ReinhardResolved& params, float exposure = 1,
                     float saturation = 1);

} // namespace chiaro
