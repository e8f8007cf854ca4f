#pragma once
// Separable Gaussian blur of a one-channel image with mirrored borders (half-sample
// symmetric: the row ... 2 1 0 | 0 1 2 ...), so a constant image stays constant up to the
// border — zero padding, as in pfstmo's Reinhard 2002, darkens the edges.
//
// Kernels are the sampled, normalised Gaussian truncated at 3 sigma. Both passes run with
// the pixel index innermost (the vertical pass over whole rows, the horizontal pass over
// a mirrored copy of the row), so they vectorise. The row kernels are public so that
// operators can blur strips of an image while they stay in cache (reinhard_local.cpp).
#include "chiaro/core/image.h"

#include <vector>

namespace chiaro {

/// Normalised taps w[-r..r] (stored from index 0), r = max(1, ceil(3 sigma)), sigma > 0.
std::vector<float> gaussianKernel(float sigma);

/// Half-sample symmetric index into [0, n): reflects as often as needed (tiny images).
int mirrorIndex(int i, int n);

/// out[x] = sum_k w[k] rows[k][x] for the 2r+1 row pointers `rows` (row y-r .. y+r).
void convolveVertical(const float* const* rows, const std::vector<float>& w, int width, float* out);

/// out = in (*) w along the row, mirrored at both ends. `padded` holds width + 2r floats.
void convolveHorizontal(const float* in, const std::vector<float>& w, int width, float* padded,
                        float* out);

/// The same for a row that already lies in a padded buffer: p[0 .. width) are the samples
/// and r floats before and after them are writable; they are filled with the mirrored
/// samples first (no copy of the row).
void convolveHorizontalInPlace(float* p, const std::vector<float>& w, int width, float* out);

/// dst = src (1 channel) blurred with standard deviation sigma (pixels). dst is (re)used
/// when it already has src's shape. `scratch` is an intermediate buffer, likewise reused.
void gaussianBlur(const Image& src, float sigma, Image& dst, Image& scratch);

} // namespace chiaro
