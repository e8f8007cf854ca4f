#include "chiaro/tonemap/gaussian.h"

#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"
#include "chiaro/tonemap/gaussian_kernels.h"

#include <algorithm>
#include <cmath>

namespace chiaro {

std::vector<float> gaussianKernel(float sigma) {
    if (!(sigma > 0)) throw UsageError("Gaussian sigma must be positive");
    const int r = std::max(1, int(std::ceil(3.0f * sigma)));
    std::vector<float> w(std::size_t(2 * r + 1));
    double sum = 0;
    for (int i = -r; i <= r; ++i) {
        const double v = std::exp(-0.5 * double(i * i) / double(sigma * sigma));
        w[std::size_t(i + r)] = float(v);
        sum += v;
    }
    for (float& v : w) v = float(v / sum);
    return w;
}

int mirrorIndex(int i, int n) {
    if (n == 1) return 0;
    const int period = 2 * n;
    i %= period;
    if (i < 0) i += period;
    return i < n ? i : period - 1 - i;
}

namespace {

void ensureShape(Image& img, const Image& like) {
    if (img.width() != like.width() || img.height() != like.height() || img.channels() != 1)
        img = Image::uninitialised(like.width(), like.height(), 1);
}

} // namespace

void convolveVertical(const float* const* rows, const std::vector<float>& w, int width,
                      float* out) {
    kernels::convolveVerticalSpan(rows, w.data(), int(w.size() / 2), width, out);
}

void convolveHorizontal(const float* in, const std::vector<float>& w, int width, float* padded,
                        float* out) {
    const int r = int(w.size() / 2);
    std::copy_n(in, width, padded + r);
    convolveHorizontalInPlace(padded + r, w, width, out);
}

void convolveHorizontalInPlace(float* p, const std::vector<float>& w, int width, float* out) {
    const int r = int(w.size() / 2);
    // Only the 2r border samples need the (slow, modulo) mirror.
    for (int i = -r; i < 0; ++i) p[i] = p[mirrorIndex(i, width)];
    for (int i = width; i < width + r; ++i) p[i] = p[mirrorIndex(i, width)];
    kernels::convolveHorizontalSpan(p, w.data(), r, width, out);
}

void gaussianBlur(const Image& src, float sigma, Image& dst, Image& scratch) {
    if (src.channels() != 1) throw UsageError("gaussianBlur expects a one-channel image");
    if (&src == &dst || &src == &scratch || &dst == &scratch)
        throw UsageError("gaussianBlur needs distinct source, destination and scratch");
    ensureShape(dst, src);
    ensureShape(scratch, src);
    if (src.empty()) return;
    const std::vector<float> w = gaussianKernel(sigma);
    const int r = int(w.size() / 2), W = src.width(), H = src.height();
    parallelRows(H, [&](int y0, int y1) {
        std::vector<const float*> rows(w.size());
        for (int y = y0; y < y1; ++y) {
            for (int k = -r; k <= r; ++k) rows[std::size_t(k + r)] = src.row(mirrorIndex(y + k, H));
            convolveVertical(rows.data(), w, W, scratch.row(y));
        }
    });
    parallelRows(H, [&](int y0, int y1) {
        std::vector<float> padded(std::size_t(W + 2 * r));
        for (int y = y0; y < y1; ++y)
            convolveHorizontal(scratch.row(y), w, W, padded.data(), dst.row(y));
    });
}

} // namespace chiaro
