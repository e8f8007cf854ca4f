// Per-target Gaussian row passes (gaussian_kernels.h); hwy/foreach_target.h compiles this
// file once per SIMD target.
//
// Why kernels: the compiler's loop (out[x] += w_k (a[x] + b[x]) once per tap) loads and
// stores `out` for every tap; here four vectors of outputs stay in registers across all
// taps, so a tap costs its two loads. Four independent sums also hide the add latency.
#include "chiaro/tonemap/gaussian_kernels.h"

#include <cstddef>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "chiaro/tonemap/gaussian_kernels.cpp"
// clang-format off
#include <hwy/foreach_target.h> // IWYU pragma: keep
#include <hwy/highway.h>
// clang-format on

HWY_BEFORE_NAMESPACE();
namespace chiaro::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The sum of gaussian_kernels.h for `blocks` vectors at x, taps through tap(k, offset).
// centre(offset) and pair(k, offset) return the centre value and a_k + b_k there.
template <int kBlocks, class D, class Centre, class Pair>
HWY_INLINE void SumBlocks(D d, const float* w, int r, std::size_t x, float* out,
                          const Centre& centre, const Pair& pair) {
    using V = hn::VFromD<D>;
    const std::size_t N = hn::Lanes(d);
    V acc[kBlocks];
    const V wc = hn::Set(d, w[r]);
    for (int b = 0; b < kBlocks; ++b) acc[b] = hn::Mul(wc, centre(d, x + std::size_t(b) * N));
    for (int k = 0; k < r; ++k) {
        const V wk = hn::Set(d, w[k]);
        for (int b = 0; b < kBlocks; ++b)
            acc[b] = hn::Add(acc[b], hn::Mul(wk, pair(d, k, x + std::size_t(b) * N)));
    }
    for (int b = 0; b < kBlocks; ++b) hn::StoreU(acc[b], d, out + x + std::size_t(b) * N);
}

// Four vectors at a time, then one, then the last pixels with the scalar tag (the same
// operations in the same order: the same bits).
template <class Centre, class Pair>
HWY_INLINE void Convolve(const float* w, int r, int width, float* out, const Centre& centre,
                         const Pair& pair) {
    const hn::ScalableTag<float> d;
    const std::size_t N = hn::Lanes(d), n = std::size_t(width);
    std::size_t x = 0;
    for (; x + 4 * N <= n; x += 4 * N) SumBlocks<4>(d, w, r, x, out, centre, pair);
    for (; x + N <= n; x += N) SumBlocks<1>(d, w, r, x, out, centre, pair);
    const hn::CappedTag<float, 1> d1;
    for (; x < n; ++x) SumBlocks<1>(d1, w, r, x, out, centre, pair);
}

void ConvolveVerticalSpan(const float* const* rows, const float* w, int r, int width, float* out) {
    const float* c = rows[r];
    Convolve(
        w, r, width, out, [c](auto d, std::size_t x) { return hn::LoadU(d, c + x); },
        [rows, r](auto d, int k, std::size_t x) {
            return hn::Add(hn::LoadU(d, rows[k] + x), hn::LoadU(d, rows[2 * r - k] + x));
        });
}

// Pair sums of the rows at distance 1 .. R from the centre, held for every kernel.
constexpr int kMaxR = kMaxMultiRadius;

template <class D>
HWY_INLINE void VerticalMultiBlock(D d, const float* const* rows, int R, const float* const* w,
                                   const int* r, int count, std::size_t x, float* const* out) {
    using V = hn::VFromD<D>;
    V pair[kMaxR + 1];
    const V c = hn::LoadU(d, rows[R] + x);
    for (int k = 1; k <= R; ++k)
        pair[k] = hn::Add(hn::LoadU(d, rows[R - k] + x), hn::LoadU(d, rows[R + k] + x));
    for (int j = 0; j < count; ++j) {
        const float* wj = w[j];
        const int rj = r[j];
        V acc = hn::Mul(hn::Set(d, wj[rj]), c);
        for (int k = 0; k < rj; ++k) acc = hn::Add(acc, hn::Mul(hn::Set(d, wj[k]), pair[rj - k]));
        hn::StoreU(acc, d, out[j] + x);
    }
}

void ConvolveVerticalMultiSpan(const float* const* rows, int R, const float* const* w, const int* r,
                               int count, int width, float* const* out) {
    const hn::ScalableTag<float> d;
    const hn::CappedTag<float, 1> d1;
    const std::size_t N = hn::Lanes(d), n = std::size_t(width);
    std::size_t x = 0;
    for (; x + N <= n; x += N) VerticalMultiBlock(d, rows, R, w, r, count, x, out);
    for (; x < n; ++x) VerticalMultiBlock(d1, rows, R, w, r, count, x, out);
}

void ConvolveHorizontalSpan(const float* p, const float* w, int r, int width, float* out) {
    Convolve(
        w, r, width, out, [p](auto d, std::size_t x) { return hn::LoadU(d, p + x); },
        [p, r](auto d, int k, std::size_t x) {
            const std::ptrdiff_t off = r - k;
            return hn::Add(hn::LoadU(d, p + std::ptrdiff_t(x) - off),
                           hn::LoadU(d, p + std::ptrdiff_t(x) + off));
        });
}

// One pair of outputs (2m, 2m + 1) in the scalar tag, the same operations as the vectors.
HWY_INLINE void UpsamplePair(const float* h, int halfWidth, int width, int m, float* out) {
    const hn::CappedTag<float, 1> d1;
    const auto q = hn::Set(d1, 0.25f), t = hn::Set(d1, 0.75f);
    const auto c = hn::Mul(t, hn::LoadU(d1, h + m));
    if (2 * m < width)
        out[2 * m] = m == 0 ? h[0] : hn::GetLane(hn::Add(c, hn::Mul(q, hn::LoadU(d1, h + m - 1))));
    if (2 * m + 1 < width)
        out[2 * m + 1] = m + 1 < halfWidth
                             ? hn::GetLane(hn::Add(c, hn::Mul(q, hn::LoadU(d1, h + m + 1))))
                             : h[m];
}

void Upsample2xSpan(const float* h, int halfWidth, int width, float* out) {
    const hn::ScalableTag<float> d;
    const int N = int(hn::Lanes(d));
    const auto q = hn::Set(d, 0.25f), t = hn::Set(d, 0.75f);
    UpsamplePair(h, halfWidth, width, 0, out);
    int m = 1;
    // Vectors while h[m + N] (the last `next`) exists and both outputs of every lane do.
    for (; m + N < halfWidth && 2 * (m + N) <= width; m += N) {
        const auto c = hn::Mul(t, hn::LoadU(d, h + m));
        const auto even = hn::Add(c, hn::Mul(q, hn::LoadU(d, h + m - 1)));
        const auto odd = hn::Add(c, hn::Mul(q, hn::LoadU(d, h + m + 1)));
        hn::StoreInterleaved2(even, odd, d, out + 2 * m);
    }
    for (; 2 * m < width; ++m) UpsamplePair(h, halfWidth, width, m, out);
}

} // namespace chiaro::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace chiaro::kernels {
HWY_EXPORT(ConvolveVerticalSpan);
HWY_EXPORT(ConvolveHorizontalSpan);
HWY_EXPORT(Upsample2xSpan);
HWY_EXPORT(ConvolveVerticalMultiSpan);

void convolveVerticalSpan(const float* const* rows, const float* w, int r, int width, float* out) {
    HWY_DYNAMIC_DISPATCH(ConvolveVerticalSpan)(rows, w, r, width, out);
}

void convolveHorizontalSpan(const float* p, const float* w, int r, int width, float* out) {
    HWY_DYNAMIC_DISPATCH(ConvolveHorizontalSpan)(p, w, r, width, out);
}

void convolveVerticalMultiSpan(const float* const* rows, int R, const float* const* w, const int* r,
                               int count, int width, float* const* out) {
    if (R <= kMaxMultiRadius)
        return HWY_DYNAMIC_DISPATCH(ConvolveVerticalMultiSpan)(rows, R, w, r, count, width, out);
    for (int j = 0; j < count; ++j) // kernel j's 2 r_j + 1 rows are the middle of the 2R + 1
        convolveVerticalSpan(rows + (R - r[j]), w[j], r[j], width, out[j]);
}

void upsample2xSpan(const float* h, int halfWidth, int width, float* out) {
    HWY_DYNAMIC_DISPATCH(Upsample2xSpan)(h, halfWidth, width, out);
}
} // namespace chiaro::kernels
#endif
