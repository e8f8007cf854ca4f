#pragma once
// The luminance loops as SIMD kernels (core/simd.h: one per target, chosen at run time, the
// same bits on each): the statistics' row pass, which computeLuminanceStats
// (luminance_stats.h) calls per row before it adds the histogram, and the two interleaved
// loops of a luminance curve (apply.h): luminance in, colour scaled out. Strided loops
// over RGB(A) pixels are what the compiler vectorises worst; Highway's interleaved loads
// and stores do them at memory speed.
#include <cstdint>
#include <limits>

namespace chiaro::kernels {

struct RowLuminanceStats {
    double sum = 0;    ///< of L over the good pixels
    double logSum = 0; ///< of ln(delta + L) over the good pixels (fastLog)
    float min = std::numeric_limits<float>::infinity(); ///< of L > 0
    float max = 0;
    int bad = 0; ///< pixels with a NaN, an Inf or a negative channel
};

/// One row of `width` pixels of `channels` (3 or 4) floats. A pixel is good when its R, G
/// and B are finite and >= 0; then L = 0.2126 R + 0.7152 G + 0.0722 B (core/color.h).
/// bins[x] = L's histogram bin (LuminanceHistogram::binOf) for L > 0, and `dummyBin` for
/// black and bad pixels. Sums run in sixteen float lanes, pixel x in lane x mod 16, added
/// in lane order into doubles: the same bits on every target and for any split into rows.
/// lum[x] = L of a good pixel (luminanceSpan's bits), 0 of a bad one, when lum is not null.
RowLuminanceStats rowLuminanceStats(const float* row, int width, int channels, float delta,
                                    std::uint32_t dummyBin, std::uint32_t* bins,
                                    float* lum = nullptr);

/// out[x] = L of pixel x (as above, no validity test) for `count` pixels of `channels`
/// (3 or 4) floats.
void luminanceSpan(const float* src, int count, int channels, float* out);

/// dst (packed RGB) = each pixel's R, G, B times factor[x], clamped as
/// `v < 1 ? (v > 0 ? v : 0) : 1` (NaN gives 1), for `count` pixels of `channels` floats.
void scaleColourSpan(const float* src, int count, int channels, const float* factor, float* dst);

} // namespace chiaro::kernels
