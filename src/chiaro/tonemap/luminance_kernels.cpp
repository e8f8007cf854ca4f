// Per-target luminance statistics (luminance_kernels.h); hwy/foreach_target.h compiles
// this file once per SIMD target.
#include "chiaro/tonemap/luminance_kernels.h"

#include "chiaro/tonemap/luminance_stats.h"

#include <cstring>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "chiaro/tonemap/luminance_kernels.cpp"
// foreach_target.h must come first, then the per-target headers.
// clang-format off
#include <hwy/foreach_target.h> // IWYU pragma: keep
#include <hwy/highway.h>
#include "chiaro/core/simd_math-inl.h"
// clang-format on

HWY_BEFORE_NAMESPACE();
namespace chiaro::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// R, G, B of N pixels of 3 or 4 floats (alpha skipped).
template <class D, class V = hn::VFromD<D>>
HWY_INLINE void LoadRgb(D d, const float* p, int channels, V& r, V& g, V& b) {
    V a;
    if (channels == 4)
        hn::LoadInterleaved4(d, p, r, g, b, a);
    else
        hn::LoadInterleaved3(d, p, r, g, b);
}

// glm's dot: (0.2126 R + 0.7152 G) + 0.0722 B of the products, no FMA (core/color.h).
template <class D, class V = hn::VFromD<D>>
HWY_INLINE V Luminance(D d, V r, V g, V b) {
    return hn::Add(hn::Add(hn::Mul(r, hn::Set(d, 0.2126f)), hn::Mul(g, hn::Set(d, 0.7152f))),
                   hn::Mul(b, hn::Set(d, 0.0722f)));
}

constexpr int kSumLanes = 16; // the fixed lane layout of the sums (a multiple of every N)

struct Accumulators {
    HWY_ALIGN float sum[kSumLanes] = {};
    HWY_ALIGN float logSum[kSumLanes] = {};
};

// N pixels at `src` into the sums' lanes from `lane`; returns the number of bad pixels.
template <class D, class V = hn::VFromD<D>>
HWY_INLINE int Pixels(D d, const float* src, int channels, V delta, std::uint32_t dummyBin,
                      Accumulators& acc, int lane, V& mn, V& mx, std::uint32_t* bins,
                      float* lumOut) {
    const hn::RebindToUnsigned<D> du;
    V r, g, b;
    LoadRgb(d, src, channels, r, g, b);
    const V zero = hn::Zero(d), inf = hn::Set(d, std::numeric_limits<float>::infinity());
    // Comparisons with NaN are false, so NaN fails as well.
    const auto ok = hn::And(hn::And(hn::And(hn::Ge(r, zero), hn::Ge(g, zero)),
                                    hn::And(hn::Ge(b, zero), hn::Lt(r, inf))),
                            hn::And(hn::Lt(g, inf), hn::Lt(b, inf)));
    const V lum = Luminance(d, r, g, b);
    const V l = hn::IfThenElseZero(ok, lum);
    if (lumOut) hn::StoreU(l, d, lumOut);
    const V logs = hn::IfThenElseZero(ok, chiaro::HWY_NAMESPACE::FastLog(d, hn::Add(delta, l)));
    hn::Store(hn::Add(hn::Load(d, acc.sum + lane), l), d, acc.sum + lane);
    hn::Store(hn::Add(hn::Load(d, acc.logSum + lane), logs), d, acc.logSum + lane);
    const auto positive = hn::Gt(l, zero);
    mn = hn::Min(mn, hn::IfThenElse(positive, l, inf));
    mx = hn::Max(mx, l);
    const auto bin = hn::ShiftRight<LuminanceHistogram::kShift>(hn::BitCast(du, l));
    hn::StoreU(hn::IfThenElse(hn::RebindMask(du, positive), bin, hn::Set(du, dummyBin)), du, bins);
    return int(hn::CountTrue(d, hn::Not(ok)));
}

RowLuminanceStats RowStats(const float* row, int width, int channels, float delta,
                           std::uint32_t dummyBin, std::uint32_t* bins, float* lum) {
    const hn::ScalableTag<float> d;
    const int N = int(hn::Lanes(d));
    constexpr int kMaxLanes = int(HWY_MAX_BYTES / sizeof(float));
    Accumulators acc;
    const auto vdelta = hn::Set(d, delta);
    auto mn = hn::Set(d, std::numeric_limits<float>::infinity());
    auto mx = hn::Zero(d);
    RowLuminanceStats s;
    int x = 0;
    for (; x + N <= width; x += N)
        s.bad += Pixels(d, row + std::size_t(x) * channels, channels, vdelta, dummyBin, acc,
                        x % kSumLanes, mn, mx, bins + x, lum ? lum + x : nullptr);
    if (x < width) { // the last pixels in one vector padded with bad (NaN) pixels
        HWY_ALIGN float tail[4 * kMaxLanes];
        std::uint32_t tailBins[kMaxLanes];
        HWY_ALIGN float tailLum[kMaxLanes];
        std::fill(tail, tail + 4 * kMaxLanes, std::numeric_limits<float>::quiet_NaN());
        std::memcpy(tail, row + std::size_t(x) * channels,
                    sizeof(float) * std::size_t(width - x) * std::size_t(channels));
        s.bad += Pixels(d, tail, channels, vdelta, dummyBin, acc, x % kSumLanes, mn, mx, tailBins,
                        tailLum) -
                 (N - (width - x));
        if (lum) std::memcpy(lum + x, tailLum, sizeof(float) * std::size_t(width - x));
        std::memcpy(bins + x, tailBins, sizeof(std::uint32_t) * std::size_t(width - x));
    }
    for (int k = 0; k < kSumLanes; ++k) s.sum += acc.sum[k], s.logSum += acc.logSum[k];
    s.min = hn::GetLane(hn::MinOfLanes(d, mn));
    s.max = hn::GetLane(hn::MaxOfLanes(d, mx));
    return s;
}

template <class D>
HWY_INLINE hn::VFromD<D> LoadLuminance(D d, const float* p, int ch) {
    hn::VFromD<D> r, g, b;
    LoadRgb(d, p, ch, r, g, b);
    return Luminance(d, r, g, b);
}

void LuminanceSpan(const float* src, int n, int ch, float* out) {
    const hn::ScalableTag<float> d;
    const hn::CappedTag<float, 1> d1; // the last pixels: the same operations, one lane
    const int N = int(hn::Lanes(d));
    int x = 0;
    for (; x + N <= n; x += N)
        hn::StoreU(LoadLuminance(d, src + std::size_t(x) * ch, ch), d, out + x);
    for (; x < n; ++x) hn::StoreU(LoadLuminance(d1, src + std::size_t(x) * ch, ch), d1, out + x);
}

// v < 1 ? (v > 0 ? v : 0) : 1, apply.h's clamp (NaN -> 1).
template <class D, class V>
HWY_INLINE V ClampUnit(D d, V v) {
    const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
    return hn::IfThenElse(hn::Lt(v, one), hn::IfThenElse(hn::Gt(v, zero), v, zero), one);
}

template <class D>
HWY_INLINE void ScaleColours(D d, const float* p, int ch, const float* factor, float* dst) {
    using V = hn::VFromD<D>;
    V r, g, b;
    LoadRgb(d, p, ch, r, g, b);
    const V f = hn::LoadU(d, factor);
    hn::StoreInterleaved3(ClampUnit(d, hn::Mul(r, f)), ClampUnit(d, hn::Mul(g, f)),
                          ClampUnit(d, hn::Mul(b, f)), d, dst);
}

void ScaleColourSpan(const float* src, int n, int ch, const float* factor, float* dst) {
    const hn::ScalableTag<float> d;
    const hn::CappedTag<float, 1> d1;
    const int N = int(hn::Lanes(d));
    int x = 0;
    for (; x + N <= n; x += N)
        ScaleColours(d, src + std::size_t(x) * ch, ch, factor + x, dst + 3 * std::size_t(x));
    for (; x < n; ++x)
        ScaleColours(d1, src + std::size_t(x) * ch, ch, factor + x, dst + 3 * std::size_t(x));
}

} // namespace chiaro::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace chiaro::kernels {
HWY_EXPORT(RowStats);
HWY_EXPORT(LuminanceSpan);
HWY_EXPORT(ScaleColourSpan);

void luminanceSpan(const float* src, int count, int channels, float* out) {
    HWY_DYNAMIC_DISPATCH(LuminanceSpan)(src, count, channels, out);
}

void scaleColourSpan(const float* src, int count, int channels, const float* factor, float* dst) {
    HWY_DYNAMIC_DISPATCH(ScaleColourSpan)(src, count, channels, factor, dst);
}

RowLuminanceStats rowLuminanceStats(const float* row, int width, int channels, float delta,
                                    std::uint32_t dummyBin, std::uint32_t* bins, float* lum) {
    return HWY_DYNAMIC_DISPATCH(RowStats)(row, width, channels, delta, dummyBin, bins, lum);
}
} // namespace chiaro::kernels
#endif
