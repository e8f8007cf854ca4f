#include "chiaro/metrics/tmqi.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace chiaro {

namespace {

constexpr double kA = 0.8012, kAlpha = 0.3046, kBeta = 0.7088;
constexpr double kC1 = 0.01, kC2 = 10;
constexpr std::array<double, 5> kScaleWeights = {0.0448, 0.2856, 0.3001, 0.2363, 0.1333};
constexpr int kWindow = 11;
constexpr double kWindowSigma = 1.5;

/// A plane of doubles (HDR luminance stretched to 2^32 needs them: its squares are ~1e19).
struct Plane {
    int w = 0, h = 0;
    std::vector<double> v;
    Plane(int w_, int h_) : w(w_), h(h_), v(std::size_t(w_) * std::size_t(h_)) {}
    double& at(int x, int y) { return v[std::size_t(y) * std::size_t(w) + std::size_t(x)]; }
    double at(int x, int y) const { return v[std::size_t(y) * std::size_t(w) + std::size_t(x)]; }
};

std::array<double, kWindow> gaussianWindow() {
    std::array<double, kWindow> g{};
    double sum = 0;
    for (int i = 0; i < kWindow; ++i) {
        const double d = i - kWindow / 2;
        g[std::size_t(i)] = std::exp(-d * d / (2 * kWindowSigma * kWindowSigma));
        sum += g[std::size_t(i)];
    }
    for (double& x : g) x /= sum;
    return g;
}

/// The window's weighted mean of f(a, b) where it fits ('valid'): (w-10) x (h-10).
template <class F>
Plane filterValid(const Plane& a, const Plane& b, F&& f) {
    static const std::array<double, kWindow> g = gaussianWindow();
    const int ow = a.w - kWindow + 1, oh = a.h - kWindow + 1;
    Plane rows(ow, a.h), out(ow, oh);
    parallelRows(a.h, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < ow; ++x) {
                double s = 0;
                for (int k = 0; k < kWindow; ++k)
                    s += g[std::size_t(k)] * f(a.at(x + k, y), b.at(x + k, y));
                rows.at(x, y) = s;
            }
    });
    parallelRows(oh, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < ow; ++x) {
                double s = 0;
                for (int k = 0; k < kWindow; ++k) s += g[std::size_t(k)] * rows.at(x, y + k);
                out.at(x, y) = s;
            }
    });
    return out;
}

double normalCdf(double x, double mu, double sigma) {
    return 0.5 * std::erfc(-(x - mu) / (sigma * std::sqrt(2.0)));
}

/// Mean local structural fidelity at one scale, f cycles/degree.
double localFidelity(const Plane& hdr, const Plane& ldr, double f) {
    const Plane mu1 = filterValid(hdr, ldr, [](double a, double) { return a; });
    const Plane mu2 = filterValid(hdr, ldr, [](double, double b) { return b; });
    const Plane e11 = filterValid(hdr, ldr, [](double a, double) { return a * a; });
    const Plane e22 = filterValid(hdr, ldr, [](double, double b) { return b * b; });
    const Plane e12 = filterValid(hdr, ldr, [](double a, double b) { return a * b; });
    const double csf = 100 * 2.6 * (0.0192 + 0.114 * f) * std::exp(-std::pow(0.114 * f, 1.1));
    const double u = 128 / (1.4 * csf), s = u / 3;
    double sum = 0;
    for (std::size_t i = 0; i < mu1.v.size(); ++i) {
        const double s1 = std::sqrt(std::max(0.0, e11.v[i] - mu1.v[i] * mu1.v[i]));
        const double s2 = std::sqrt(std::max(0.0, e22.v[i] - mu2.v[i] * mu2.v[i]));
        const double s12 = e12.v[i] - mu1.v[i] * mu2.v[i];
        const double p1 = normalCdf(s1, u, s), p2 = normalCdf(s2, u, s);
        sum += (2 * p1 * p2 + kC1) / (p1 * p1 + p2 * p2 + kC1) * (s12 + kC2) / (s1 * s2 + kC2);
    }
    return sum / double(mu1.v.size());
}

/// 2x2 block means (the last odd row/column averaged with itself: MATLAB's symmetric edge).
Plane downsample(const Plane& p) {
    Plane out((p.w + 1) / 2, (p.h + 1) / 2);
    for (int y = 0; y < out.h; ++y)
        for (int x = 0; x < out.w; ++x) {
            const int x0 = 2 * x, y0 = 2 * y;
            const int x1 = std::min(x0 + 1, p.w - 1), y1 = std::min(y0 + 1, p.h - 1);
            out.at(x, y) = 0.25 * (p.at(x0, y0) + p.at(x1, y0) + p.at(x0, y1) + p.at(x1, y1));
        }
    return out;
}

} // namespace

double tmqiNaturalness(double meanLuma, double meanBlockStd, double* brightness, double* contrast) {
    constexpr double mu = 115.94, sigma = 27.99;       // brightness: Gaussian
    constexpr double a = 4.4, b = 10.1, scale = 64.29; // contrast: Beta of std / 64.29
    const double pb = std::exp(-(meanLuma - mu) * (meanLuma - mu) / (2 * sigma * sigma));
    const double x = meanBlockStd / scale, mode = (a - 1) / (a + b - 2);
    // The Beta pdf over its value at the mode: the normalising constant cancels.
    const double pc =
        x <= 0 || x >= 1 ? 0.0 : std::pow(x / mode, a - 1) * std::pow((1 - x) / (1 - mode), b - 1);
    if (brightness) *brightness = pb;
    if (contrast) *contrast = pc;
    return pb * pc;
}

TmqiResult tmqi(const Image& hdr, const Image& display) {
    const int W = hdr.width(), H = hdr.height();
    if (display.width() != W || display.height() != H)
        throw UsageError(fmt::format("TMQI: the display image is {}x{}, the HDR one {}x{}",
                                     display.width(), display.height(), W, H));
    if (W < kTmqiMinSide || H < kTmqiMinSide)
        throw UsageError(fmt::format("TMQI needs at least {0}x{0} pixels (its 11-pixel window at "
                                     "the fifth scale); the image is {1}x{2}",
                                     kTmqiMinSide, W, H));
    Plane Lh(W, H), Ld(W, H);
    double lmin = std::numeric_limits<double>::infinity(), lmax = -lmin;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const double L = luminanceOf(hdr.row(y) + std::size_t(x) * hdr.channels());
            Lh.at(x, y) = L;
            lmin = std::min(lmin, L), lmax = std::max(lmax, L);
            Ld.at(x, y) = 255.0 * luminanceOf(display.row(y) + std::size_t(x) * display.channels());
        }
    // The reference code's stretch to 32 bits (a flat image stays 0).
    const double k = lmax > lmin ? std::round((4294967296.0 - 1) / (lmax - lmin)) : 0.0;
    for (double& v : Lh.v) v = k * (v - lmin);

    TmqiResult r;
    r.S = 1;
    double f = 32;
    Plane a = std::move(Lh), b = std::move(Ld);
    // N from the full-resolution display luma, before the pyramid replaces it.
    double sum = 0;
    for (double v : b.v) sum += v;
    r.meanLuma = sum / double(b.v.size());
    double stdSum = 0;
    int blocks = 0;
    for (int by = 0; by + kWindow <= H; by += kWindow)
        for (int bx = 0; bx + kWindow <= W; bx += kWindow) {
            double m = 0, m2 = 0;
            for (int y = by; y < by + kWindow; ++y)
                for (int x = bx; x < bx + kWindow; ++x)
                    m += b.at(x, y), m2 += b.at(x, y) * b.at(x, y);
            constexpr double n = kWindow * kWindow;
            const double var = std::max(0.0, (m2 - m * m / n) / (n - 1)); // MATLAB's std: N - 1
            stdSum += std::sqrt(var), ++blocks;
        }
    r.meanBlockStd = stdSum / blocks;
    r.N = tmqiNaturalness(r.meanLuma, r.meanBlockStd, &r.brightness, &r.contrast);
    for (std::size_t l = 0; l < kScaleWeights.size(); ++l) {
        f /= 2;
        r.scales[l] = localFidelity(a, b, f);
        r.S *= std::pow(std::max(r.scales[l], 0.0), kScaleWeights[l]);
        if (l + 1 < kScaleWeights.size()) a = downsample(a), b = downsample(b);
    }
    r.Q = kA * std::pow(r.S, kAlpha) + (1 - kA) * std::pow(r.N, kBeta);
    return r;
}

TmqiResult tmqi(const Image& hdr, const EncodedImage& display) {
    Image d(display.width, display.height, 3);
    const float inv = display.bits == 8 ? 1.0f / 255 : 1.0f / 65535;
    for (int y = 0; y < display.height; ++y)
        for (int x = 0; x < display.width; ++x)
            for (int c = 0; c < 3; ++c) {
                const std::size_t i =
                    (std::size_t(y) * std::size_t(display.width) + std::size_t(x)) *
                        std::size_t(display.channels) +
                    std::size_t(c);
                d.at(x, y, c) =
                    float(display.bits == 8 ? display.bytes8[i] : display.bytes16[i]) * inv;
            }
    return tmqi(hdr, d);
}

TmqiResult tmqiOfLinearDisplay(const Image& hdr, const Image& displayLinear) {
    Image d(displayLinear.width(), displayLinear.height(), 3);
    for (int y = 0; y < d.height(); ++y)
        for (int x = 0; x < d.width(); ++x)
            for (int c = 0; c < 3; ++c)
                d.at(x, y, c) = srgbOetf(std::clamp(displayLinear.at(x, y, c), 0.0f, 1.0f));
    return tmqi(hdr, d);
}

} // namespace chiaro
