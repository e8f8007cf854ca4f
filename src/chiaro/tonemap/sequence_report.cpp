#include "chiaro/tonemap/sequence_report.h"

#include "chiaro/core/color.h"
#include "chiaro/io/canvas.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <vector>

namespace chiaro {

SequenceFlicker sequenceFlicker(std::span<const SequenceFrame> frames) {
    SequenceFlicker f;
    double d = 0, in = 0;
    for (std::size_t i = 1; i < frames.size(); ++i) {
        const SequenceFrame &a = frames[i - 1], &b = frames[i];
        if (!(a.displayMean > 0 && b.displayMean > 0 && a.worldLogAverage > 0 &&
              b.worldLogAverage > 0))
            continue;
        d += std::abs(std::log2(b.displayMean / a.displayMean));
        in += std::abs(std::log2(b.worldLogAverage / a.worldLogAverage));
        ++f.pairs;
    }
    if (f.pairs > 0) {
        f.display = d / f.pairs;
        f.input = in / f.pairs;
    }
    return f;
}

double displayMeanLuminance(const ToneMapResult& r, const EncodeOptions* encode) {
    if (!r.display.empty()) {
        const Image& img = r.display;
        double sum = 0;
        for (int y = 0; y < img.height(); ++y) {
            const float* p = img.row(y);
            for (int x = 0; x < img.width(); ++x, p += img.channels())
                sum += img.channels() >= 3 ? double(glsl::luminance(glsl::vec3(p[0], p[1], p[2])))
                                           : double(p[0]);
        }
        return sum / double(img.pixelCount());
    }
    const EncodedImage& e = r.encoded;
    if (!encode || encode->hdr() || e.width == 0) return std::numeric_limits<double>::quiet_NaN();
    // Every code's linear value, once: 256 or 65536 entries.
    const int levels = e.bits == 8 ? 256 : 65536;
    std::vector<double> linear(static_cast<std::size_t>(levels));
    for (int c = 0; c < levels; ++c) {
        const float v = float(c) / float(levels - 1);
        linear[std::size_t(c)] = encode->transfer == Transfer::Srgb    ? glsl::srgbEotf(v)
                                 : encode->transfer == Transfer::Gamma ? std::pow(v, encode->gamma)
                                                                       : v;
    }
    const std::size_t pixels = std::size_t(e.width) * std::size_t(e.height);
    const int ch = e.channels;
    double sum = 0;
    for (std::size_t i = 0; i < pixels; ++i) {
        auto value = [&](int c) {
            return float(linear[e.bits == 8 ? e.bytes8[i * ch + c] : e.bytes16[i * ch + c]]);
        };
        sum += ch >= 3 ? double(glsl::luminance(glsl::vec3(value(0), value(1), value(2))))
                       : double(value(0));
    }
    return sum / double(pixels);
}

Image makeSequencePlot(std::span<const SequenceFrame> frames, const std::string& title, int width,
                       int height) {
    const glm::vec3 background(0.015f), ink(0.85f), grid(0.05f);
    const glm::vec3 world(0.45f, 0.45f, 0.45f), adapted(0.95f, 0.35f, 0.02f),
        display(0.05f, 0.35f, 0.85f);
    Canvas c(width, height, background);
    const int left = 70, right = 30, top = 40, gap = 50, bottom = 45;
    const int pw = width - left - right;
    const int h1 = (height - top - gap - bottom) * 3 / 5, h2 = height - top - gap - bottom - h1;
    const int top2 = top + h1 + gap;
    c.text(left, 24, title, ink, 16);
    if (frames.size() < 2) {
        c.text(left, top + h1 / 2, "fewer than two frames: nothing to plot", ink, 16);
        return std::move(c.image());
    }
    const double t0 = frames.front().seconds, t1 = std::max(frames.back().seconds, t0 + 1e-9);
    auto xOf = [&](double t) { return float(left + (t - t0) / (t1 - t0) * pw); };
    // Top: log10 of the world log-average and the adapted luminance.
    double lo = std::numeric_limits<double>::max(), hi = -lo;
    for (const SequenceFrame& f : frames)
        for (double v : {f.worldLogAverage, f.adapted})
            if (v > 0) lo = std::min(lo, std::log10(v)), hi = std::max(hi, std::log10(v));
    if (lo > hi) lo = -1, hi = 1;
    lo = std::floor(lo - 0.05), hi = std::ceil(hi + 0.05);
    auto yTop = [&](double v) {
        return float(top + h1 - (std::log10(std::max(v, 1e-30)) - lo) / (hi - lo) * h1);
    };
    for (int d = int(lo); d <= int(hi); ++d) {
        const float y = yTop(std::pow(10.0, d));
        c.line(float(left), y, float(left + pw), y, grid, 1.0f);
        c.text(left - 48, int(y) + 4, fmt::format("1e{}", d), ink, 12);
    }
    // Bottom: the display mean, 0 to the largest (at least 0.25).
    double dmax = 0.25;
    for (const SequenceFrame& f : frames)
        if (std::isfinite(f.displayMean)) dmax = std::max(dmax, f.displayMean * 1.1);
    auto yBottom = [&](double v) { return float(top2 + h2 - v / dmax * h2); };
    for (int q = 0; q <= 4; ++q) {
        const double v = dmax * q / 4;
        c.line(float(left), yBottom(v), float(left + pw), yBottom(v), grid, 1.0f);
        c.text(left - 48, int(yBottom(v)) + 4, fmt::format("{:.2f}", v), ink, 12);
    }
    for (std::size_t i = 1; i < frames.size(); ++i) {
        const SequenceFrame &a = frames[i - 1], &b = frames[i];
        const float xa = xOf(a.seconds), xb = xOf(b.seconds);
        if (a.worldLogAverage > 0 && b.worldLogAverage > 0)
            c.line(xa, yTop(a.worldLogAverage), xb, yTop(b.worldLogAverage), world, 2.0f);
        if (a.adapted > 0 && b.adapted > 0)
            c.line(xa, yTop(a.adapted), xb, yTop(b.adapted), adapted, 2.0f);
        if (std::isfinite(a.displayMean) && std::isfinite(b.displayMean))
            c.line(xa, yBottom(a.displayMean), xb, yBottom(b.displayMean), display, 2.0f);
    }
    c.text(left + 8, top + 16, "world log-average (input units, log)", world, 13);
    c.text(left + 8, top + 34, "adapted luminance", adapted, 13);
    c.text(left + 8, top2 + 16, "display mean luminance (display white = 1)", display, 13);
    for (int k = 0; k <= 4; ++k) {
        const double t = t0 + (t1 - t0) * k / 4;
        c.text(int(xOf(t)) - 14, height - bottom + 18, fmt::format("{:.2f}", t), ink, 12);
    }
    c.text(left + pw / 2 - 30, height - 10, "time, s", ink, 13);
    return std::move(c.image());
}

} // namespace chiaro
