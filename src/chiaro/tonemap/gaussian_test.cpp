#include "chiaro/core/simd.h"
#include "chiaro/tonemap/gaussian.h"
#include "chiaro/tonemap/gaussian_kernels.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <gtest/gtest.h>
#include <random>
#include <vector>

using namespace chiaro;

namespace {
// Direct 2-D convolution with the same mirrored border: the reference.
float directAt(const Image& src, int x, int y, float sigma) {
    const int r = int(std::ceil(3 * sigma));
    auto mirror = [](int i, int n) { return i < 0 ? -i - 1 : (i >= n ? 2 * n - 1 - i : i); };
    double sum = 0, wsum = 0;
    for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
            const double w = std::exp(-0.5 * (dx * dx + dy * dy) / (sigma * sigma));
            sum += w * src.at(mirror(x + dx, src.width()), mirror(y + dy, src.height()));
            wsum += w;
        }
    return float(sum / wsum);
}
} // namespace

TEST(Gaussian, MatchesDirectConvolutionWithMirroredBorders) {
    Image src(61, 47, 1);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0, 1);
    for (int y = 0; y < 47; ++y)
        for (int x = 0; x < 61; ++x) src.at(x, y) = u(rng);
    Image dst, scratch;
    for (float sigma : {0.25f, 1.0f, 2.6f, 6.7f}) {
        gaussianBlur(src, sigma, dst, scratch);
        double worst = 0;
        for (int y = 0; y < 47; y += 3)
            for (int x = 0; x < 61; x += 3)
                worst =
                    std::max(worst, double(std::fabs(dst.at(x, y) - directAt(src, x, y, sigma))));
        EXPECT_LT(worst, 1e-5) << "sigma " << sigma;
    }
}

TEST(Gaussian, ConstantStaysConstantUpToTheBorder) {
    Image src(40, 30, 1);
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x) src.at(x, y) = 3.0f;
    Image dst, scratch;
    gaussianBlur(src, 10.7f, dst, scratch); // the largest Reinhard scale, wider than the image
    for (int y = 0; y < 30; ++y)
        for (int x = 0; x < 40; ++x) ASSERT_NEAR(dst.at(x, y), 3.0f, 1e-5f);
}

TEST(Gaussian, KernelIsNormalisedWithTheRightVariance) {
    const auto w = gaussianKernel(4.0f);
    double sum = 0, var = 0;
    const int r = int(w.size() / 2);
    for (int i = -r; i <= r; ++i)
        sum += w[std::size_t(i + r)], var += w[std::size_t(i + r)] * i * i;
    EXPECT_NEAR(sum, 1.0, 1e-6);
    EXPECT_NEAR(var, 16.0, 16.0 * 0.03); // truncation at 3 sigma loses ~3% of the variance
}

// The row passes are SIMD kernels: every target gives the portable target's bits, for
// widths around the vector sizes (the 4-vector, 1-vector and scalar tails) and for narrow
// and wide kernels.
TEST(Gaussian, EveryTargetGivesThePortableTargetsBits) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> stops(-20.0f, 20.0f);
    for (int width : {1, 7, 16, 31, 64, 67, 1003})
        for (float sigma : {0.4f, 2.6f, 10.7f}) {
            Image src(width, 23, 1);
            for (int y = 0; y < src.height(); ++y)
                for (int x = 0; x < width; ++x) src.at(x, y) = std::exp2(stops(rng));
            Image reference, scratch;
            {
                const ForceSimdTarget portable(portableSimdTarget());
                gaussianBlur(src, sigma, reference, scratch);
            }
            for (const std::string& target : simdTargets()) {
                const ForceSimdTarget force(target);
                Image dst;
                gaussianBlur(src, sigma, dst, scratch);
                EXPECT_EQ(std::memcmp(dst.data(), reference.data(),
                                      sizeof(float) * dst.stride() * std::size_t(dst.height())),
                          0)
                    << target << ", width " << width << ", sigma " << sigma;
            }
        }
}

TEST(Gaussian, UpsamplingARampInterpolatesBetweenPixelCentres) {
    // h[m] = m: full-resolution pixel x sits at (x + 0.5) / 2 - 0.5, so the even pixels
    // read m - 1/4 and the odd ones m + 1/4 (exact in floats), the edges repeat h.
    for (int width : {1, 2, 3, 4, 17, 18, 33, 64, 101}) {
        const int halfWidth = (width + 1) / 2;
        std::vector<float> h(static_cast<std::size_t>(halfWidth)),
            out(static_cast<std::size_t>(width), -1.0f);
        for (int m = 0; m < halfWidth; ++m) h[std::size_t(m)] = float(m);
        kernels::upsample2xSpan(h.data(), halfWidth, width, out.data());
        for (int x = 0; x < width; ++x) {
            const float expected =
                std::clamp((float(x) + 0.5f) * 0.5f - 0.5f, 0.0f, float(halfWidth - 1));
            EXPECT_EQ(out[std::size_t(x)], expected) << "width " << width << ", x " << x;
        }
    }
}

TEST(Gaussian, UpsamplingGivesThePortableTargetsBitsOnEveryTarget) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<float> stops(-20.0f, 20.0f);
    for (int width : {1, 2, 7, 16, 31, 33, 64, 67, 1003}) {
        const int halfWidth = (width + 1) / 2;
        std::vector<float> h(static_cast<std::size_t>(halfWidth)),
            reference(static_cast<std::size_t>(width));
        for (float& v : h) v = std::exp2(stops(rng));
        {
            const ForceSimdTarget portable(portableSimdTarget());
            kernels::upsample2xSpan(h.data(), halfWidth, width, reference.data());
        }
        for (const std::string& target : simdTargets()) {
            const ForceSimdTarget force(target);
            std::vector<float> out(static_cast<std::size_t>(width));
            kernels::upsample2xSpan(h.data(), halfWidth, width, out.data());
            EXPECT_EQ(std::memcmp(out.data(), reference.data(), sizeof(float) * out.size()), 0)
                << target << ", width " << width;
        }
    }
}

TEST(Gaussian, SharedVerticalPassEqualsOnePassPerKernelOnEveryTarget) {
    // Reinhard local's five full-resolution scales and its four half-resolution ones (the
    // widest of radius 17) through one shared vertical pass give the bits of separate
    // passes, on every target; so do kernels wider than the pass holds (one pass each).
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> stops(-20.0f, 20.0f);
    const int width = 1003;
    const std::vector<std::vector<float>> sets = {
        {0.25f, 0.4f, 0.64f, 1.02f, 1.64f}, {1.1f, 2.0f, 3.3f, 5.35f}, {0.4f, 3.3f, 10.0f}};
    for (const std::vector<float>& sigmas : sets) {
        std::vector<std::vector<float>> taps;
        for (float sigma : sigmas) taps.push_back(gaussianKernel(sigma));
        std::vector<const float*> w;
        std::vector<int> r;
        for (const auto& t : taps) w.push_back(t.data()), r.push_back(int(t.size() / 2));
        const int R = r.back();
        std::vector<std::vector<float>> rows(std::size_t(2 * R + 1), std::vector<float>(width));
        for (auto& row : rows)
            for (float& v : row) v = std::exp2(stops(rng));
        std::vector<const float*> rowPtrs;
        for (const auto& row : rows) rowPtrs.push_back(row.data());
        for (const std::string& target : simdTargets()) {
            const ForceSimdTarget force(target);
            std::vector<std::vector<float>> out(taps.size(), std::vector<float>(width));
            std::vector<float*> outPtrs;
            for (auto& o : out) outPtrs.push_back(o.data());
            kernels::convolveVerticalMultiSpan(rowPtrs.data(), R, w.data(), r.data(), int(w.size()),
                                               width, outPtrs.data());
            for (std::size_t j = 0; j < taps.size(); ++j) {
                std::vector<float> one(width);
                kernels::convolveVerticalSpan(rowPtrs.data() + (R - r[j]), w[j], r[j], width,
                                              one.data());
                EXPECT_EQ(std::memcmp(one.data(), out[j].data(), sizeof(float) * one.size()), 0)
                    << target << ", radius " << R << ", kernel " << j;
            }
        }
    }
}
