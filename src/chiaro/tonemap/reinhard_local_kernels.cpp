// Per-target scale choice of Reinhard local (reinhard_local_kernels.h); hwy/foreach_target.h
// compiles this file once per SIMD target.
#include "chiaro/tonemap/reinhard_local_kernels.h"

#include <cstddef>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "chiaro/tonemap/reinhard_local_kernels.cpp"
// clang-format off
#include <hwy/foreach_target.h> // IWYU pragma: keep
#include <hwy/highway.h>
// clang-format on

HWY_BEFORE_NAMESPACE();
namespace chiaro::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Lanes x .. x + Lanes(d): the scales are walked from the largest down, so the last one
// that passes the test — the smallest scale — is what remains. biasAt(i) is bias[i] in
// every lane.
template <class D, class Bias>
HWY_INLINE void SelectBlock(D d, const float* const* v, const Bias& biasAt, int scales, float eps,
                            float scale, std::size_t x, float* factor, float* index) {
    using V = hn::VFromD<D>;
    const V e = hn::Set(d, eps), one = hn::Set(d, 1.0f);
    V next = hn::LoadU(d, v[scales] + x);
    V chosen = hn::LoadU(d, v[scales - 1] + x);
    V at = hn::Set(d, float(scales - 1));
    for (int i = scales - 1; i >= 0; --i) {
        const V v1 = i == scales - 1 ? chosen : hn::LoadU(d, v[i] + x);
        const auto contrast =
            hn::Gt(hn::Abs(hn::Sub(v1, next)), hn::Mul(e, hn::Add(biasAt(i), v1)));
        chosen = hn::IfThenElse(contrast, v1, chosen);
        at = hn::IfThenElse(contrast, hn::Set(d, float(i)), at);
        next = v1;
    }
    hn::StoreU(hn::Div(hn::Set(d, scale), hn::Add(one, chosen)), d, factor + x);
    if (index) hn::StoreU(at, d, index + x);
}

void SelectScaleSpan(const float* const* v, const float* bias, int scales, float eps, float scale,
                     int width, float* factor, float* index) {
    const hn::ScalableTag<float> d;
    const hn::CappedTag<float, 1> d1;
    const std::size_t N = hn::Lanes(d), n = std::size_t(width);
    // The biases broadcast once per span, not once per vector (scales <= 16).
    hn::VFromD<decltype(d)> biasV[16];
    for (int i = 0; i < scales && i < 16; ++i) biasV[i] = hn::Set(d, bias[i]);
    const auto vectorBias = [&](int i) { return biasV[i]; };
    const auto scalarBias = [&](int i) { return hn::Set(d1, bias[i]); };
    std::size_t x = 0;
    for (; x + N <= n; x += N) SelectBlock(d, v, vectorBias, scales, eps, scale, x, factor, index);
    for (; x < n; ++x) SelectBlock(d1, v, scalarBias, scales, eps, scale, x, factor, index);
}

} // namespace chiaro::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace chiaro::kernels {
HWY_EXPORT(SelectScaleSpan);

void selectScaleSpan(const float* const* v, const float* bias, int scales, float eps, float scale,
                     int width, float* factor, float* index) {
    HWY_DYNAMIC_DISPATCH(SelectScaleSpan)(v, bias, scales, eps, scale, width, factor, index);
}
} // namespace chiaro::kernels
#endif
