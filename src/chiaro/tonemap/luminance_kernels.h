#pragma once
// The luminance statistics' inner loop as a SIMD kernel (core/simd.h: one per target,
// chosen at run time, the same bits on each); computeLuminanceStats (luminance_stats.h)
// calls it per row and adds the histogram.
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
RowLuminanceStats rowLuminanceStats(const float* row, int width, int channels, float delta,
                                    std::uint32_t dummyBin, std::uint32_t* bins);

} // namespace chiaro::kernels
