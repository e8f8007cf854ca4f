#pragma once
// The separable Gaussian's two row passes as SIMD kernels (core/simd.h: one per target,
// chosen at run time, the same bits on each). gaussian.h's convolveVertical and
// convolveHorizontal call them.
//
// Each output is summed in registers over all taps, in one fixed order: the centre tap
// first, then the symmetric pairs from the outermost in,
//   out = w_r c + w_0 (a_0 + b_0) + w_1 (a_1 + b_1) + ... + w_{r-1} (a_{r-1} + b_{r-1}),
// each product rounded and added left to right (no FMA), so every target and the scalar
// tail give the same bits.
namespace chiaro::kernels {

/// out[x] = the sum above with c = rows[r][x], a_k = rows[k][x], b_k = rows[2r - k][x]
/// for the 2r + 1 row pointers (rows y - r .. y + r) and taps w[0 .. 2r].
void convolveVerticalSpan(const float* const* rows, const float* w, int r, int width, float* out);

/// The vertical pass of `count` kernels at once over the same 2R + 1 rows (rows y - R ..
/// y + R): out[j] as convolveVerticalSpan with taps w[j] of radius r[j] <= R would give,
/// bit for bit. The rows are loaded once and their pair sums a_k + b_k shared, instead of
/// loaded once per kernel. Any R: the pair sums are held for R <= kMaxMultiRadius (Reinhard
/// local's widest half-resolution kernel at its 8 scales, sigma_h 5.35 px, has radius 17);
/// wider (more scales, tiny images) it makes one pass per kernel.
constexpr int kMaxMultiRadius = 24;
void convolveVerticalMultiSpan(const float* const* rows, int R, const float* const* w, const int* r,
                               int count, int width, float* const* out);

/// out[x] = the sum above with c = p[x], a_k = p[x - (r - k)], b_k = p[x + (r - k)]: `p`
/// must be readable from p - r to p + width + r (a padded row).
void convolveHorizontalSpan(const float* p, const float* w, int r, int width, float* out);

/// A full-resolution row from a half-resolution one by 2x linear interpolation: pixel x
/// sits at (x + 0.5) / 2 - 0.5 half-resolution pixels, so
///   out[2m] = 3/4 h[m] + 1/4 h[m - 1],   out[2m + 1] = 3/4 h[m] + 1/4 h[m + 1],
/// with the edges repeated (out[0] = h[0]; where width = 2 halfWidth, the last pixel is
/// h[halfWidth - 1]). `width` is 2 halfWidth or 2 halfWidth - 1. Products rounded, then added (no
/// FMA).
void upsample2xSpan(const float* h, int halfWidth, int width, float* out);

} // namespace chiaro::kernels
