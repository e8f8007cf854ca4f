#pragma once
// Reinhard local's per-pixel scale choice (reinhard_local.h, eq. 7 and 9) as a SIMD kernel
// (core/simd.h: one per target, chosen at run time, the same bits on each).
//
// Why a kernel: the choice walks every scale for every pixel. Written as one pass per
// scale, each pass loads and stores the per-pixel state (chosen V1, done, scale index);
// here the state stays in registers and each scale costs one load of its blurred row.
namespace chiaro::kernels {

/// For pixel x of the rows v[0 .. scales] (the blurs V1 at scales 0 .. scales, so that
/// V2 at scale i is v[i + 1]):
///   i* = the first i < scales with |v[i] - v[i+1]| > eps (bias[i] + v[i]) — that is
///        |V| > eps without the division, as bias[i] + V1 > 0 — or scales - 1 if none;
///   factor[x] = scale / (1 + v[i*][x])    (Ld / Lw of eq. 9 for saturation 1);
///   index[x]  = i* when `index` is not null.
/// bias[i] = 2^phi a / s_i^2; 1 <= scales <= 16.
void selectScaleSpan(const float* const* v, const float* bias, int scales, float eps, float scale,
                     int width, float* factor, float* index);

} // namespace chiaro::kernels
