#include "chiaro/tonemap/luminance_stats.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"
#include "chiaro/core/target_clones.h"
#include "chiaro/tonemap/luminance_kernels.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <tbb/enumerable_thread_specific.h>

namespace chiaro {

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

namespace {
LuminanceStats measure(const Image& image, const StatsOptions& options, Image* halfLuminance);
} // namespace

LuminanceStats computeLuminanceStats(const Image& image, const StatsOptions& options) {
    return measure(image, options, nullptr);
}

LuminanceStats computeLuminanceStats(const Image& image, const StatsOptions& options,
                                     Image& halfLuminance) {
    return measure(image, options, &halfLuminance);
}

CHIARO_AVX2_CLONES void halfResolutionMean(const float* r0, const float* r1, int width,
                                           float* dst) {
    const int pairs = width / 2;
    for (int x = 0; x < pairs; ++x)
        dst[x] = 0.25f * (r0[2 * x] + r0[2 * x + 1] + r1[2 * x] + r1[2 * x + 1]);
    if (width % 2) {
        const int e = width - 1;
        dst[pairs] = 0.25f * (r0[e] + r0[e] + r1[e] + r1[e]);
    }
}

namespace {
LuminanceStats measure(const Image& image, const StatsOptions& options, Image* halfLuminance) {
    if (image.channels() < 3) throw UsageError("luminance statistics need an RGB image");
    if (!(options.lowPercentile >= 0 && options.highPercentile <= 100 &&
          options.lowPercentile < options.highPercentile))
        throw UsageError(
            fmt::format("percentiles must satisfy 0 <= low < high <= 100 (got {} and {})",
                        options.lowPercentile, options.highPercentile));
    if (!(options.delta >= 1e-30)) throw UsageError("delta must be at least 1e-30");

    // Per thread: two interleaved histograms (even and odd pixels), so runs of equal bins
    // do not serialise on one counter; a trailing dummy bin takes black and bad pixels.
    struct Local {
        std::vector<std::uint32_t> hist[2] = {
            std::vector<std::uint32_t>(LuminanceHistogram::kBins + 1, 0),
            std::vector<std::uint32_t>(LuminanceHistogram::kBins + 1, 0)};
        BadPixelCounts bad;
        float min = std::numeric_limits<float>::infinity(), max = 0;
    };
    tbb::enumerable_thread_specific<Local> locals;
    const float delta = float(options.delta);
    const int ch = image.channels();
    const int W = image.width();
    const int H = image.height();
    std::vector<std::uint8_t> badRows(static_cast<std::size_t>(H), 0);
    // The half-resolution luminance pairs rows 2k and 2k + 1; the blocks start at even rows.
    static_assert(kRowsPerBlock % 2 == 0);
    if (halfLuminance) *halfLuminance = Image::uninitialised((W + 1) / 2, (H + 1) / 2, 1);
    // Sums are reduced per fixed row block, in order: the same result for any thread count.
    const Partial total = deterministicReduceRows(
        image.height(), Partial{},
        [&](int y0, int y1) {
            Local& local = locals.local();
            std::vector<std::uint32_t> bins(static_cast<std::size_t>(W));
            std::vector<float> lum[2];
            if (halfLuminance) lum[0].resize(std::size_t(W)), lum[1].resize(std::size_t(W));
            Partial part;
            for (int y = y0; y < y1; ++y) {
                float* l = halfLuminance ? lum[y % 2].data() : nullptr;
                const kernels::RowLuminanceStats r = kernels::rowLuminanceStats(
                    image.row(y), W, ch, delta, LuminanceHistogram::kBins, bins.data(), l);
                if (halfLuminance && (y % 2 == 1 || y == H - 1))
                    halfResolutionMean(lum[0].data(), lum[y % 2].data(), W,
                                       halfLuminance->row(y / 2));
                part.logSum += r.logSum;
                part.sum += r.sum;
                local.min = std::min(local.min, r.min), local.max = std::max(local.max, r.max);
                part.counted += std::uint64_t(W - r.bad);
                if (r.bad) { // which kind of bad pixel: only on the (rare) rows that have one
                    badRows[std::size_t(y)] = 1;
                    for (int x = 0; x < W; ++x)
                        classify(image.row(y) + std::size_t(x) * ch, local.bad);
                }
                std::uint32_t* h0 = local.hist[0].data();
                std::uint32_t* h1 = local.hist[1].data();
                int x = 0;
                for (; x + 1 < W; x += 2)
                    ++h0[bins[std::size_t(x)]], ++h1[bins[std::size_t(x + 1)]];
                if (x < W) ++h0[bins[std::size_t(x)]];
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
    std::uint64_t positive = 0;
    for (const Local& l : locals) {
        for (int b = 0; b < LuminanceHistogram::kBins; ++b) {
            const std::uint64_t c =
                std::uint64_t(l.hist[0][std::size_t(b)]) + l.hist[1][std::size_t(b)];
            s.histogram.counts[std::size_t(b)] += c;
            positive += c;
        }
        s.bad.nan += l.bad.nan, s.bad.inf += l.bad.inf, s.bad.negative += l.bad.negative;
        mn = std::min(mn, l.min), mx = std::max(mx, l.max);
    }
    s.positive = positive;
    s.zero = total.counted - positive;
    s.histogram.total = s.positive;
    s.min = s.positive ? mn : 0;
    s.max = s.positive ? mx : 0;
    s.mean = total.counted ? total.sum / double(total.counted) : 0;
    s.logAverage = total.counted ? std::exp(total.logSum / double(total.counted)) : options.delta;
    s.low = s.histogram.percentile(options.lowPercentile);
    s.high = s.histogram.percentile(options.highPercentile);
    if (s.bad.total() > 0) s.badRows = std::move(badRows);
    return s;
}
} // namespace

namespace {
// R, G and B finite and >= 0 (the sum is finite only when each is, and none is NaN).
inline bool isGood(const float* p) {
    return p[0] >= 0 && p[1] >= 0 && p[2] >= 0 && std::isfinite(p[0] + p[1] + p[2]);
}
} // namespace

void sanitizeSpan(float* pixels, int count, int channels, float largestFinite) {
    for (int x = 0; x < count; ++x) {
        float* p = pixels + std::size_t(x) * std::size_t(channels);
        if (isGood(p)) continue; // the common case
        for (int c = 0; c < 3; ++c) {
            if (std::isnan(p[c]))
                p[c] = 0;
            else if (std::isinf(p[c]))
                p[c] = p[c] > 0 ? largestFinite : 0;
            else if (p[c] < 0)
                p[c] = 0;
        }
    }
}

namespace {
// Largest finite value of the image, to stand in for +Inf (a clipped sun should stay the
// brightest), and whether it has an Inf at all.
struct Scan {
    float largest = 0;
    bool inf = false;
};
Scan scanLargestFinite(const Image& image) {
    return deterministicReduceRows(
        image.height(), Scan{},
        [&](int y0, int y1) {
            Scan s;
            for (int y = y0; y < y1; ++y) {
                const float* p = image.row(y);
                for (std::size_t i = 0; i < image.stride(); ++i) {
                    const bool finite = std::isfinite(p[i]);
                    s.inf |= std::isinf(p[i]);
                    s.largest = finite && p[i] > s.largest ? p[i] : s.largest;
                }
            }
            return s;
        },
        [](Scan a, const Scan& b) {
            return Scan{std::max(a.largest, b.largest), a.inf || b.inf};
        });
}

// Counts and replaces the bad pixels of the rows for which rowIsBad(y) holds.
template <class RowFilter>
BadPixelCounts sanitizeRows(Image& image, float largest, const RowFilter& rowIsBad) {
    const int ch = image.channels();
    return deterministicReduceRows(
        image.height(), BadPixelCounts{},
        [&](int y0, int y1) {
            BadPixelCounts bad;
            for (int y = y0; y < y1; ++y) {
                if (!rowIsBad(y)) continue;
                float* row = image.row(y);
                for (int x = 0; x < image.width(); ++x) {
                    float* p = row + std::size_t(x) * ch;
                    if (isGood(p)) continue;
                    classify(p, bad);
                    sanitizeSpan(p, 1, ch, largest);
                }
            }
            return bad;
        },
        [](BadPixelCounts a, const BadPixelCounts& b) {
            a.nan += b.nan, a.inf += b.inf, a.negative += b.negative;
            return a;
        });
}
} // namespace

BadPixelCounts sanitize(Image& image) {
    return sanitizeRows(image, scanLargestFinite(image).largest, [](int) { return true; });
}

BadPixelCounts sanitize(Image& image, const LuminanceStats& stats) {
    if (stats.badRows.empty()) return {};
    const float largest = stats.bad.inf > 0 ? scanLargestFinite(image).largest : 0.0f;
    return sanitizeRows(image, largest, [&](int y) { return stats.badRows[std::size_t(y)] != 0; });
}

nlohmann::json luminanceStatsJson(const LuminanceStats& s) {
    return {{"pixels", s.pixels},
            {"log_average", s.logAverage},
            {"delta", s.delta},
            {"min", s.min},
            {"max", s.max},
            {"mean", s.mean},
            {"low_percentile", s.lowPercentile},
            {"high_percentile", s.highPercentile},
            {"low", s.low},
            {"high", s.high},
            {"dynamic_range_stops", s.dynamicRangeStops()},
            {"robust_dynamic_range_stops", s.robustDynamicRangeStops()},
            {"dynamic_range_decades", s.dynamicRangeDecades()},
            {"nan", s.bad.nan},
            {"inf", s.bad.inf},
            {"negative", s.bad.negative},
            {"zero", s.zero}};
}

} // namespace chiaro
