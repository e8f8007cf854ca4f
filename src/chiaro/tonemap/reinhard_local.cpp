#include "chiaro/tonemap/reinhard_local.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"
#include "chiaro/core/target_clones.h"
#include "chiaro/tonemap/apply.h"
#include "chiaro/tonemap/gaussian.h"

#include <algorithm>
#include <cmath>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace chiaro {

namespace {

// Scaled luminance at half resolution, 2x2 box averages (edge pixels repeated).
Image halfResolutionLuminance(const Image& scene, float scale) {
    const int W = scene.width(), H = scene.height(), ch = scene.channels();
    const int w = (W + 1) / 2, h = (H + 1) / 2;
    Image half = Image::uninitialised(w, h, 1);
    parallelRows(h, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            const float* r0 = scene.row(2 * y);
            const float* r1 = scene.row(std::min(2 * y + 1, H - 1));
            float* d = half.row(y);
            for (int x = 0; x < w; ++x) {
                const std::size_t a = std::size_t(2 * x) * ch,
                                  b = std::size_t(std::min(2 * x + 1, W - 1)) * ch;
                d[x] = 0.25f * scale *
                       (luminanceOf(r0 + a) + luminanceOf(r0 + b) + luminanceOf(r1 + a) +
                        luminanceOf(r1 + b));
            }
        }
    });
    return half;
}

CHIARO_AVX2_CLONES void lerpRows(const float* a, const float* b, float t, int n, float* out) {
    for (int x = 0; x < n; ++x) out[x] = a[x] + t * (b[x] - a[x]);
}

// 2x linear upsampling of a row: full-resolution pixel x sits at (x + 0.5) / 2 - 0.5 in
// half-resolution pixels, so even pixels take 3/4 of m and 1/4 of m - 1, odd ones 3/4
// of m and 1/4 of m + 1 (edges repeated).
CHIARO_AVX2_CLONES void upsampleLine(const float* h, int halfWidth, int width, float* out) {
    out[0] = h[0];
    for (int m = 1; 2 * m < width; ++m) out[2 * m] = 0.75f * h[m] + 0.25f * h[m - 1];
    int m = 0;
    for (; 2 * m + 1 < width && m + 1 < halfWidth; ++m)
        out[2 * m + 1] = 0.75f * h[m] + 0.25f * h[m + 1];
    if (2 * m + 1 < width) out[2 * m + 1] = h[m]; // last odd pixel of an even row: edge repeated
}

// Row y of the full-resolution image bilinearly interpolated from the half-resolution one.
void upsampleRow(const Image& half, int y, int width, float* line, float* out) {
    const float fy = std::clamp((float(y) + 0.5f) * 0.5f - 0.5f, 0.0f, float(half.height() - 1));
    const int ya = int(fy), yb = std::min(ya + 1, half.height() - 1);
    lerpRows(half.row(ya), half.row(yb), fy - float(ya), half.width(), line);
    upsampleLine(line, half.width(), width, out);
}

// Eq. 7 and the scale choice for pixels not yet decided (done[k] = 0), branch-free and
// all in float so it vectorises (no reduction in the loop: the chosen scale index is
// recorded per pixel and counted once per strip).
CHIARO_AVX2_CLONES void selectScale(const float* v1, const float* v2, std::size_t n, float bias,
                                    float eps, bool last, float scaleIndex, float* chosen,
                                    float* done, float* chosenScale) {
    const float force = last ? 1.0f : 0.0f;
    for (std::size_t k = 0; k < n; ++k) {
        // |V| > eps without the division: bias + V1 > 0.
        const float contrast = std::fabs(v1[k] - v2[k]) > eps * (bias + v1[k]) ? 1.0f : force;
        const float take = (1.0f - done[k]) * contrast;
        chosen[k] += take * (v1[k] - chosen[k]);
        chosenScale[k] += take * scaleIndex;
        done[k] += take;
    }
}

// dst = clamp(src * scale / (1 + v1)) per pixel, for saturation 1.
CHIARO_AVX2_CLONES void scaleRow(const float* src, int width, int ch, const float* v1, float scale,
                                 float* dst) {
    for (int x = 0; x < width; ++x) {
        const float f = scale / (1.0f + v1[x]);
        for (int c = 0; c < 3; ++c) {
            const float v = src[x * ch + c] * f;
            dst[3 * x + c] = v < 1.0f ? (v > 0.0f ? v : 0.0f) : 1.0f;
        }
    }
}

} // namespace

Image reinhardLocal(const Image& scene, const ReinhardLocalParams& params,
                    const LuminanceStats& stats, float exposure, float saturation,
                    ReinhardLocalReport* report) {
    DisplayOutput out;
    reinhardLocal(scene, params, stats, exposure, saturation, report, nullptr, out);
    return std::move(out.display);
}

void ReinhardLocalParams::validate() const {
    if (!(phi >= 1 && phi <= 20))
        throw ParameterError("phi", fmt::format("must be within [1, 20] (got {})", phi));
    if (!(epsilon > 0 && epsilon < 1))
        throw ParameterError("epsilon", fmt::format("must be within (0, 1) (got {})", epsilon));
    if (scales < 1 || scales > 16)
        throw ParameterError("scales", fmt::format("must be within [1, 16] (got {})", scales));
    validateKey(key);
}

void reinhardLocal(const Image& scene, const ReinhardLocalParams& params,
                   const LuminanceStats& stats, float exposure, float saturation,
                   ReinhardLocalReport* report, const DisplayEncoder* encoder, DisplayOutput& out) {
    params.validate();
    ReinhardParams global;
    global.key = params.key;
    const ReinhardResolved resolved = resolveReinhard(global, stats);

    const int W = scene.width(), H = scene.height(), ch = scene.channels();
    const float scale = float(resolved.scale()) * exposure;
    constexpr double kAlpha1 = 0.35355339059327373; // 1 / (2 sqrt 2)
    constexpr double kRatio = 1.6;
    const int blurs = params.scales + 1;
    // Scales with sigma >= 2 px are blurred at half resolution and sampled back
    // bilinearly: the 2x2 box (variance 1/4 px^2) and the 2x bilinear upsampling (3/4)
    // are taken out of the half-resolution sigma, sigma_h^2 = (sigma^2 - 1) / 4. Their
    // kernels are the widest (up to 67 taps), so this is most of the operator's cost.
    constexpr float kHalfResSigma = 2.0f;
    const auto blurCount = static_cast<std::size_t>(blurs);
    std::vector<std::vector<float>> kernels(blurCount);
    std::vector<Image> halfBlurs(blurCount);
    Image halfL;
    int rmax = 1;
    for (int i = 0; i < blurs; ++i) {
        const float sigma = float(kAlpha1 * std::pow(kRatio, i) / std::sqrt(2.0));
        if (sigma < kHalfResSigma || std::min(W, H) < 8) {
            kernels[std::size_t(i)] = gaussianKernel(sigma);
            rmax = std::max(rmax, int(kernels[std::size_t(i)].size() / 2));
            continue;
        }
        if (halfL.empty())
            halfL = halfResolutionLuminance(scene, float(resolved.scale()) * exposure);
        Image scratch;
        gaussianBlur(halfL, std::sqrt(sigma * sigma - 1.0f) * 0.5f, halfBlurs[std::size_t(i)],
                     scratch);
    }
    const float numerator = float(std::exp2(params.phi) * resolved.key);
    const float eps = float(params.epsilon);

    // The image is processed in strips of rows, every scale of a strip while it is in
    // cache: the scaled luminance of the strip and its halo, the current and next blur,
    // and the chosen V1. Nothing of the scale space is ever stored full-size.
    constexpr int kStrip = 16;
    struct Workspace {
        std::vector<float> lum, tmp, v1, v2, chosen, padded;
        std::vector<float> done, line, rowOut, chosenScale;
        std::vector<std::uint64_t> scaleCounts;
        std::vector<const float*> rowPtrs;
    };
    tbb::enumerable_thread_specific<Workspace> workspaces;
    if (encoder)
        out.encoded = encoder->allocate(W, H);
    else
        out.display = Image::uninitialised(W, H, 3);
    const int strips = (H + kStrip - 1) / kStrip;
    tbb::parallel_for(0, strips, [&](int strip) {
        const int y0 = strip * kStrip, y1 = std::min(H, y0 + kStrip), rows = y1 - y0;
        const int haloRows = rows + 2 * rmax;
        Workspace& ws = workspaces.local();
        const std::size_t n = std::size_t(kStrip) * std::size_t(W);
        if (ws.v1.size() != n) {
            ws.lum.resize(std::size_t(kStrip + 2 * rmax) * std::size_t(W));
            ws.tmp.resize(std::size_t(W)), ws.v1.resize(n), ws.v2.resize(n), ws.chosen.resize(n);
            ws.done.resize(n), ws.line.resize(std::size_t(W / 2 + 2)), ws.chosenScale.resize(n);
            ws.padded.resize(std::size_t(W + 2 * rmax));
            ws.scaleCounts.assign(std::size_t(params.scales), 0);
            ws.rowPtrs.resize(std::size_t(2 * rmax + 1));
            ws.rowOut.resize(std::size_t(W) * 3);
        }
        // Scaled luminance L (eq. 2) of the strip and its mirrored halo rows.
        for (int j = 0; j < haloRows; ++j) {
            const float* src = scene.row(mirrorIndex(y0 - rmax + j, H));
            float* dst = ws.lum.data() + std::size_t(j) * W;
            for (int x = 0; x < W; ++x) dst[x] = scale * luminanceOf(src + std::size_t(x) * ch);
        }
        auto blurStrip = [&](int i, std::vector<float>& dst) {
            if (!halfBlurs[std::size_t(i)].empty()) {
                for (int y = 0; y < rows; ++y)
                    upsampleRow(halfBlurs[std::size_t(i)], y0 + y, W, ws.line.data(),
                                dst.data() + std::size_t(y) * W);
                return;
            }
            const std::vector<float>& w = kernels[std::size_t(i)];
            const int r = int(w.size() / 2);
            for (int y = 0; y < rows; ++y) {
                for (int k = -r; k <= r; ++k)
                    ws.rowPtrs[std::size_t(k + r)] = ws.lum.data() + std::size_t(y + rmax + k) * W;
                convolveVertical(ws.rowPtrs.data(), w, W, ws.tmp.data());
                convolveHorizontal(ws.tmp.data(), w, W, ws.padded.data(),
                                   dst.data() + std::size_t(y) * W);
            }
        };
        // chosen starts at 0, so chosen += 1 * (V1 - chosen) stores V1 exactly.
        std::fill_n(ws.done.begin(), std::size_t(rows) * W, 0.0f);
        std::fill_n(ws.chosen.begin(), std::size_t(rows) * W, 0.0f);
        std::fill_n(ws.chosenScale.begin(), std::size_t(rows) * W, 0.0f);
        blurStrip(0, ws.v1);
        for (int i = 0; i < params.scales; ++i) {
            blurStrip(i + 1, ws.v2);
            const double s = std::pow(kRatio, i);
            const float bias = float(numerator / (s * s));
            const bool last = i == params.scales - 1;
            selectScale(ws.v1.data(), ws.v2.data(), std::size_t(rows) * W, bias, eps, last,
                        float(i), ws.chosen.data(), ws.done.data(), ws.chosenScale.data());
            std::swap(ws.v1, ws.v2);
        }
        if (report)
            for (std::size_t k = 0; k < std::size_t(rows) * W; ++k)
                ++ws.scaleCounts[std::size_t(ws.chosenScale[k])];
        for (int y = 0; y < rows; ++y) {
            const float* src = scene.row(y0 + y);
            const float* l = ws.lum.data() + std::size_t(y + rmax) * W;
            const float* c = ws.chosen.data() + std::size_t(y) * W;
            float* dst = encoder ? ws.rowOut.data() : out.display.row(y0 + y);
            if (saturation == 1.0f) {
                // Ld / Lw = (L / (1 + V1)) / (L / scale) = scale / (1 + V1), eq. 9.
                scaleRow(src, W, ch, c, scale, dst);
            } else {
                for (int x = 0; x < W; ++x)
                    scaleColour(src + std::size_t(x) * ch, luminanceOf(src + std::size_t(x) * ch),
                                l[x] / (1.0f + c[x]), saturation, dst + 3 * x); // eq. 9
            }
            if (encoder) encoder->encodeRowInto(dst, W, 3, y0 + y, out.encoded);
        }
    });
    if (report) {
        report->resolved = resolved;
        report->scaleHistogram.assign(std::size_t(params.scales), 0.0);
        for (const Workspace& ws : workspaces)
            for (std::size_t i = 0; i < ws.scaleCounts.size(); ++i)
                report->scaleHistogram[i] += double(ws.scaleCounts[i]);
        for (double& f : report->scaleHistogram)
            f /= double(std::max<std::size_t>(1, scene.pixelCount()));
    }
}

} // namespace chiaro
