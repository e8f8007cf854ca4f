// core/fast_math.h for Highway vectors: the same operations in the same order, without
// FMA, so each lane gives exactly the bits of the scalar fastLog / fastExp2 / fastPow on
// every target (simd.h says why that matters). Included once per target from a kernel file
// after hwy/foreach_target.h; the guard below toggles with HWY_TARGET_TOGGLE.
#if defined(CHIARO_CORE_SIMD_MATH_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef CHIARO_CORE_SIMD_MATH_INL_H_
#undef CHIARO_CORE_SIMD_MATH_INL_H_
#else
#define CHIARO_CORE_SIMD_MATH_INL_H_
#endif

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace chiaro::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

/// fastLog: x = 2^e m, m in [sqrt(1/2), sqrt 2), ln m = 2 atanh((m-1)/(m+1)) to t^9.
template <class D, class V = hn::VFromD<D>>
HWY_INLINE V FastLog(D d, V x) {
    const hn::RebindToSigned<D> di;
    auto bits = hn::BitCast(di, x);
    const auto e = hn::ShiftRight<23>(hn::Sub(bits, hn::Set(di, 0x3f3504f3)));
    bits = hn::Sub(bits, hn::ShiftLeft<23>(e));
    const V m = hn::BitCast(d, bits);
    const V one = hn::Set(d, 1.0f);
    const V t = hn::Div(hn::Sub(m, one), hn::Add(m, one));
    const V t2 = hn::Mul(t, t);
    V series = hn::Add(hn::Set(d, 1.0f / 7), hn::Mul(t2, hn::Set(d, 1.0f / 9)));
    series = hn::Add(hn::Set(d, 1.0f / 5), hn::Mul(t2, series));
    series = hn::Add(hn::Set(d, 1.0f / 3), hn::Mul(t2, series));
    series = hn::Add(one, hn::Mul(t2, series));
    return hn::Add(hn::Mul(hn::ConvertTo(d, e), hn::Set(d, 0.69314718056f)),
                   hn::Mul(hn::Mul(hn::Set(d, 2.0f), t), series));
}

/// fastExp2 for y in [-126, 127] (0 below): y = i + f, 2^f by its Taylor series to degree 6.
template <class D, class V = hn::VFromD<D>>
HWY_INLINE V FastExp2(D d, V y) {
    const hn::RebindToSigned<D> di;
    // int(y + 1000.5) - 1000: truncation of a positive value, as the scalar code.
    auto i = hn::Sub(hn::ConvertTo(di, hn::Add(y, hn::Set(d, 1000.5f))), hn::Set(di, 1000));
    const V f = hn::Mul(hn::Sub(y, hn::ConvertTo(d, i)), hn::Set(d, 0.69314718056f));
    i = hn::Max(hn::Min(i, hn::Set(di, 127)), hn::Set(di, -126));
    V p = hn::Add(hn::Set(d, 1.0f / 120), hn::Mul(f, hn::Set(d, 1.0f / 720)));
    p = hn::Add(hn::Set(d, 1.0f / 24), hn::Mul(f, p));
    p = hn::Add(hn::Set(d, 1.0f / 6), hn::Mul(f, p));
    p = hn::Add(hn::Set(d, 0.5f), hn::Mul(f, p));
    p = hn::Add(hn::Set(d, 1.0f), hn::Mul(f, p));
    p = hn::Add(hn::Set(d, 1.0f), hn::Mul(f, p));
    const V scaled = hn::Mul(p, hn::BitCast(d, hn::ShiftLeft<23>(hn::Add(i, hn::Set(di, 127)))));
    // 0 below the normal range (and for NaN), as the scalar code's mask.
    return hn::IfThenElseZero(hn::Ge(y, hn::Set(d, -126.0f)), scaled);
}

template <class D, class V = hn::VFromD<D>>
HWY_INLINE V FastLog2(D d, V x) {
    return hn::Mul(FastLog(d, x), hn::Set(d, 1.44269504089f));
}

template <class D, class V = hn::VFromD<D>>
HWY_INLINE V FastPow(D d, V x, V p) {
    return FastExp2(d, hn::Mul(p, FastLog2(d, x)));
}

} // namespace chiaro::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif // include guard
