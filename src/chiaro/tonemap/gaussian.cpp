#include "chiaro/tonemap/gaussian.h"

#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"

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

namespace {

// Half-sample symmetric index into [0, n): reflects as often as needed (tiny images).
inline int mirror(int i, int n) {
    if (n == 1) return 0;
    const int period = 2 * n;
    i %= period;
    if (i < 0) i += period;
    return i < n ? i : period - 1 - i;
}

void ensureShape(Image& img, const Image& like) {
    if (img.width() != like.width() || img.height() != like.height() || img.channels() != 1)
        img = Image::uninitialised(like.width(), like.height(), 1);
}

__attribute__((target_clones("avx2", "default"))) void
verticalPass(const Image& src, const std::vector<float>& w, Image& dst) {
    const int r = int(w.size() / 2), W = src.width(), H = src.height();
    parallelRows(H, [&](int y0, int y1) {
        std::vector<const float*> rows(w.size());
        for (int y = y0; y < y1; ++y) {
            for (int k = -r; k <= r; ++k) rows[std::size_t(k + r)] = src.row(mirror(y + k, H));
            float* out = dst.row(y);
            const float* centre = rows[std::size_t(r)];
            for (int x = 0; x < W; ++x) out[x] = w[std::size_t(r)] * centre[x];
            for (int k = 0; k < r; ++k) { // symmetric taps, paired
                const float wk = w[std::size_t(k)];
                const float* a = rows[std::size_t(k)];
                const float* b = rows[std::size_t(2 * r - k)];
                for (int x = 0; x < W; ++x) out[x] += wk * (a[x] + b[x]);
            }
        }
    });
}

__attribute__((target_clones("avx2", "default"))) void
horizontalPass(const Image& src, const std::vector<float>& w, Image& dst) {
    const int r = int(w.size() / 2), W = src.width();
    parallelRows(src.height(), [&](int y0, int y1) {
        std::vector<float> padded(std::size_t(W + 2 * r));
        for (int y = y0; y < y1; ++y) {
            const float* in = src.row(y);
            for (int i = -r; i < W + r; ++i) padded[std::size_t(i + r)] = in[mirror(i, W)];
            const float* p = padded.data() + r;
            float* out = dst.row(y);
            for (int x = 0; x < W; ++x) out[x] = w[std::size_t(r)] * p[x];
            for (int k = 0; k < r; ++k) {
                const float wk = w[std::size_t(k)];
                const int off = r - k;
                for (int x = 0; x < W; ++x) out[x] += wk * (p[x - off] + p[x + off]);
            }
        }
    });
}

} // namespace

void gaussianBlur(const Image& src, float sigma, Image& dst, Image& scratch) {
    if (src.channels() != 1) throw UsageError("gaussianBlur expects a one-channel image");
    if (&src == &dst || &src == &scratch || &dst == &scratch)
        throw UsageError("gaussianBlur needs distinct source, destination and scratch");
    ensureShape(dst, src);
    ensureShape(scratch, src);
    if (src.empty()) return;
    const std::vector<float> w = gaussianKernel(sigma);
    verticalPass(src, w, scratch);
    horizontalPass(scratch, w, dst);
}

} // namespace chiaro
