#include "chiaro/tonemap/luminance_stats.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <tbb/enumerable_thread_specific.h>

namespace chiaro {

int LuminanceHistogram::binOf(float v) {
    return int(std::bit_cast<std::uint32_t>(v) >> kShift);
}

double LuminanceHistogram::percentile(double p) const {
    if (total == 0) return 0;
    const double rank = std::clamp(p, 0.0, 100.0) / 100.0 * double(total);
    double cumulative = 0;
    for (int b = 0; b < kBins; ++b) {
        const auto c = double(counts[std::size_t(b)]);
        if (c == 0) continue;
        if (cumulative + c >= rank || cumulative + c >= double(total)) {
            const double lo = std::bit_cast<float>(std::uint32_t(b) << kShift);
            const double hi = std::bit_cast<float>(std::uint32_t(b + 1) << kShift);
            const double t = std::clamp((rank - cumulative) / c, 0.0, 1.0);
            return lo + t * (hi - lo);
        }
        cumulative += c;
    }
    return 0;
}

double LuminanceStats::dynamicRangeStops() const {
    return positive > 0 && min > 0 ? std::log2(max / min) : 0.0;
}
double LuminanceStats::robustDynamicRangeStops() const {
    return positive > 0 && low > 0 ? std::log2(high / low) : 0.0;
}

namespace {

// Classifies one pixel; returns false (and counts) when it is bad.
inline bool classify(const float* p, BadPixelCounts& bad) {
    bool nan = false, inf = false, neg = false;
    for (int c = 0; c < 3; ++c) {
        nan |= std::isnan(p[c]);
        inf |= std::isinf(p[c]);
        neg |= p[c] < 0.0f;
    }
    bad.nan += nan, bad.inf += inf, bad.negative += neg && !nan;
    return !(nan || inf || neg);
}

struct Partial {
    double logSum = 0, sum = 0;
    std::uint64_t counted = 0;
};

} // namespace

LuminanceStats computeLuminanceStats(const Image& image, const StatsOptions& options) {
    if (image.channels() < 3) throw UsageError("luminance statistics need an RGB image");
    if (!(options.lowPercentile >= 0 && options.highPercentile <= 100 &&
          options.lowPercentile < options.highPercentile))
        throw UsageError(
            fmt::format("percentiles must satisfy 0 <= low < high <= 100 (got {} and {})",
                        options.lowPercentile, options.highPercentile));
    if (!(options.delta > 0)) throw UsageError("delta must be positive");

    struct Local {
        LuminanceHistogram hist;
        BadPixelCounts bad;
        float min = std::numeric_limits<float>::infinity(), max = 0;
        std::uint64_t zero = 0;
    };
    tbb::enumerable_thread_specific<Local> locals;
    const float delta = float(options.delta);
    const int ch = image.channels();
    // Sums are reduced per fixed row block, in order: the same result for any thread count.
    const Partial total = deterministicReduceRows(
        image.height(), Partial{},
        [&](int y0, int y1) {
            Local& local = locals.local();
            Partial part;
            for (int y = y0; y < y1; ++y) {
                const float* row = image.row(y);
                double rowLog = 0, rowSum = 0;
                for (int x = 0; x < image.width(); ++x) {
                    const float* p = row + std::size_t(x) * ch;
                    if (!classify(p, local.bad)) continue;
                    const float L = luminanceOf(p);
                    ++part.counted;
                    rowLog += std::log(double(delta + L));
                    rowSum += L;
                    if (L > 0.0f) {
                        ++local.hist.counts[std::size_t(LuminanceHistogram::binOf(L))];
                        local.min = std::min(local.min, L);
                        local.max = std::max(local.max, L);
                    } else {
                        ++local.zero;
                    }
                }
                part.logSum += rowLog, part.sum += rowSum;
            }
            return part;
        },
        [](Partial a, const Partial& b) {
            a.logSum += b.logSum, a.sum += b.sum, a.counted += b.counted;
            return a;
        });

    LuminanceStats s;
    s.pixels = image.pixelCount();
    s.delta = options.delta;
    s.lowPercentile = options.lowPercentile;
    s.highPercentile = options.highPercentile;
    float mn = std::numeric_limits<float>::infinity(), mx = 0;
    for (const Local& l : locals) {
        for (int b = 0; b < LuminanceHistogram::kBins; ++b)
            s.histogram.counts[std::size_t(b)] += l.hist.counts[std::size_t(b)];
        s.bad.nan += l.bad.nan, s.bad.inf += l.bad.inf, s.bad.negative += l.bad.negative;
        s.zero += l.zero;
        mn = std::min(mn, l.min), mx = std::max(mx, l.max);
    }
    s.positive = total.counted - s.zero;
    s.histogram.total = s.positive;
    s.min = s.positive ? mn : 0;
    s.max = s.positive ? mx : 0;
    s.mean = total.counted ? total.sum / double(total.counted) : 0;
    s.logAverage = total.counted ? std::exp(total.logSum / double(total.counted)) : options.delta;
    s.low = s.histogram.percentile(options.lowPercentile);
    s.high = s.histogram.percentile(options.highPercentile);
    return s;
}

BadPixelCounts sanitize(Image& image) {
    const int ch = image.channels();
    // Largest finite value, to stand in for +Inf (a clipped sun should stay the brightest).
    float largest = 0;
    for (int y = 0; y < image.height(); ++y) {
        const float* p = image.row(y);
        for (std::size_t i = 0; i < image.stride(); ++i)
            if (std::isfinite(p[i])) largest = std::max(largest, p[i]);
    }
    BadPixelCounts bad;
    for (int y = 0; y < image.height(); ++y) {
        float* row = image.row(y);
        for (int x = 0; x < image.width(); ++x) {
            float* p = row + std::size_t(x) * ch;
            classify(p, bad);
            for (int c = 0; c < std::min(ch, 3); ++c) {
                if (std::isnan(p[c]))
                    p[c] = 0;
                else if (std::isinf(p[c]))
                    p[c] = p[c] > 0 ? largest : 0;
                else if (p[c] < 0)
                    p[c] = 0;
            }
        }
    }
    return bad;
}

} // namespace chiaro
