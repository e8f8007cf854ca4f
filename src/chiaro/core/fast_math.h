#pragma once
// Vectorisable log/exp for hot pixel loops. glibc's logf/powf are scalar calls that stop
// GCC from vectorising a loop; these are plain arithmetic and bit operations, inlined,
// with accuracy stated and tested (fast_math_test.cpp):
//   fastLog(x):  |error| < 4e-7 absolute for normal positive x (about 1 float ulp of ln x)
//   fastExp2(y): relative error < 3e-7 for y in [-126, 127], 0 below
//   fastPow(x, p) = fastExp2(p log2 x): relative error < 1e-6 for moderate |p log2 x|
// Zero, negative, denormal, Inf and NaN inputs are the caller's to exclude.
#include <bit>
#include <cstdint>

namespace chiaro {

/// Natural logarithm. Reduces x = 2^e m with m in [sqrt(1/2), sqrt 2), then
/// ln m = 2 atanh(t), t = (m-1)/(m+1), |t| <= 0.1716: the series to t^9 is exact in float.
[[gnu::always_inline]] inline float fastLog(float x) {
    std::int32_t bits = std::bit_cast<std::int32_t>(x);
    // Subtracting the bits of sqrt(1/2) centres the mantissa range on 1.
    const std::int32_t offset = bits - 0x3f3504f3;
    const std::int32_t e = offset >> 23;
    bits -= e << 23;
    const float m = std::bit_cast<float>(bits);
    const float t = (m - 1.0f) / (m + 1.0f);
    const float t2 = t * t;
    const float series =
        1.0f + t2 * (1.0f / 3 + t2 * (1.0f / 5 + t2 * (1.0f / 7 + t2 * (1.0f / 9))));
    return float(e) * 0.69314718056f + 2.0f * t * series;
}

[[gnu::always_inline]] inline float fastLog2(float x) {
    return fastLog(x) * 1.44269504089f;
}

/// 2^y for y in [-126, 127] (above, the exponent saturates and the result is only a
/// bound; below, 0): y = i + f with f in [-1/2, 1/2]; 2^f by its Taylor series to degree 6.
/// Clamping is done on the integer part: float selects before the conversion make GCC 12
/// emit a branch and give up vectorising the caller's loop.
[[gnu::always_inline]] inline float fastExp2(float y) {
    int i = int(y + 1000.5f) - 1000; // round to nearest (valid for y > -1000)
    const float f = (y - float(i)) * 0.69314718056f;
    i = i > 127 ? 127 : i;
    i = i < -126 ? -126 : i;
    const float p =
        1.0f +
        f * (1.0f +
             f * (0.5f + f * (1.0f / 6 + f * (1.0f / 24 + f * (1.0f / 120 + f * (1.0f / 720))))));
    // Below 2^-126 the result is 0, as for exp2 of a large negative y (fastPow(0, y > 0) = 0,
    // as GLSL's pow): the comparison as a bit mask, which vectorises (a select does not).
    const float r = p * std::bit_cast<float>(std::int32_t(i + 127) << 23);
    return std::bit_cast<float>(std::bit_cast<std::uint32_t>(r) &
                                (0u - std::uint32_t(y >= -126.0f)));
}

[[gnu::always_inline]] inline float fastPow(float x, float p) {
    return fastExp2(p * fastLog2(x));
}

} // namespace chiaro
