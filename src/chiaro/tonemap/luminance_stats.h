#pragma once
// Luminance statistics of a scene-referred image: what every tone-mapping operator
// measures before it maps. Luminance is Rec.709 (Y = 0.2126 R + 0.7152 G + 0.0722 B) in
// the image's own units.
//
// Log-average (Reinhard et al. 2002, eq. 1): exp((1/N) sum ln(delta + L)). The lecture's
// slide prints (1/N) exp(sum ...), a typo; the paper's form is the geometric mean, and
// delta keeps black pixels from sending it to zero.
//
// Percentiles come from a histogram keyed by the float's exponent and top 8 mantissa
// bits (65280 bins, bin width < 0.4% of the value), interpolated within the bin: one
// pass, no sort, identical for any thread count.
#include "chiaro/core/image.h"

#include <bit>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <vector>

namespace chiaro {

/// Pixels with a NaN, an infinite or a negative channel (a pixel counts once per kind).
struct BadPixelCounts {
    std::uint64_t nan = 0, inf = 0, negative = 0;
    std::uint64_t total() const { return nan + inf + negative; }
};

/// Replaces NaN and -Inf by 0, +Inf by the largest finite channel value of the image,
/// and negative values by 0. Returns what it found (counted as in BadPixelCounts).
BadPixelCounts sanitize(Image& image);

struct LuminanceStats;
/// The same for an image whose statistics are `stats`: only the rows they found bad pixels
/// in are touched, and the largest finite value is looked for only when there is an Inf.
BadPixelCounts sanitize(Image& image, const LuminanceStats& stats);

/// sanitize()'s replacement for `count` pixels of `channels` floats (R, G, B; alpha kept),
/// +Inf by `largestFinite`.
void sanitizeSpan(float* pixels, int count, int channels, float largestFinite);

struct StatsOptions {
    double delta = 1e-5;          ///< inside the log-average; in the image's units
    double lowPercentile = 1.0;   ///< of positive luminance, in [0,100]
    double highPercentile = 99.0; ///< of positive luminance, in [0,100], > low
};

class LuminanceHistogram {
  public:
    static constexpr int kShift = 15; // keep exponent + 8 mantissa bits
    static constexpr int kBins = (0x7f800000 >> kShift);
    static std::uint32_t binOf(float positiveFinite) {
        return std::bit_cast<std::uint32_t>(positiveFinite) >> kShift;
    }
    std::vector<std::uint64_t> counts = std::vector<std::uint64_t>(kBins, 0);
    std::uint64_t total = 0;
    /// Value below which p percent of the counted luminances lie (p in [0,100]).
    double percentile(double p) const;
};

struct LuminanceStats {
    std::uint64_t pixels = 0;
    std::uint64_t zero = 0;     ///< luminance exactly 0 (after ignoring bad pixels)
    std::uint64_t positive = 0; ///< luminance > 0 and finite
    BadPixelCounts bad;
    double min = 0, max = 0; ///< of positive luminance (0 when there is none)
    double mean = 0;         ///< arithmetic mean over finite, non-negative pixels
    double logAverage = 0;   ///< exp(mean(ln(delta + L)))
    double delta = 0;
    double lowPercentile = 1, highPercentile = 99;
    double low = 0, high = 0; ///< the luminance at those percentiles
    LuminanceHistogram histogram;
    /// Per row, 1 where the row has a bad pixel; empty when the image has none.
    std::vector<std::uint8_t> badRows;

    double dynamicRangeStops() const;       ///< log2(max / min), 0 without positive pixels
    double robustDynamicRangeStops() const; ///< log2(high / low)
    double dynamicRangeDecades() const { return dynamicRangeStops() * 0.30102999566398120; }
    double percentile(double p) const { return histogram.percentile(p); }
};

/// One pass over the image. Bad pixels are counted and left out of every statistic
/// (treat them with sanitize() before mapping).
LuminanceStats computeLuminanceStats(const Image& image, const StatsOptions& options = {});

/// The same, and the luminance at half resolution as it passes, for the local operators
/// that blur it (reinhard_local.h): halfLuminance becomes ceil(W/2) x ceil(H/2), one
/// channel, each pixel the mean 0.25 (a + b + c + d) of a 2x2 block of L in reading order,
/// the last column and row repeated where W or H is odd (halfResolutionMean's bits).
/// Bad pixels count as L = 0 there.
LuminanceStats computeLuminanceStats(const Image& image, const StatsOptions& options,
                                     Image& halfLuminance);

/// dst[x] = 0.25 (r0[2x] + r0[2x + 1] + r1[2x] + r1[2x + 1]) for x < ceil(width / 2), the
/// last column repeated where width is odd: a row of the 2x2 means of two rows.
void halfResolutionMean(const float* r0, const float* r1, int width, float* dst);

/// The statistics as JSON, as `tonemap --stats-json` and the Python module report them:
/// {pixels, log_average, delta, min, max, mean, low_percentile, high_percentile, low, high,
/// dynamic_range_stops, robust_dynamic_range_stops, dynamic_range_decades, nan, inf,
/// negative, zero}.
nlohmann::json luminanceStatsJson(const LuminanceStats& s);

} // namespace chiaro
