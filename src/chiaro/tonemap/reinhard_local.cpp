#include "chiaro/tonemap/reinhard_local.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"
#include "chiaro/core/target_clones.h"
#include "chiaro/tonemap/apply.h"
#include "chiaro/tonemap/gaussian.h"
#include "chiaro/tonemap/gaussian_kernels.h"
#include "chiaro/tonemap/luminance_kernels.h"
#include "chiaro/tonemap/reinhard_local_kernels.h"

#include <algorithm>
#include <cmath>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace chiaro {

namespace {

// Scaled luminance at half resolution: 2x2 means (edge pixels repeated), then times
// scale, as computeLuminanceStats gives them unscaled (the same bits either way).
Image halfResolutionLuminance(const Image& scene, float scale, Image* measured) {
    const int W = scene.width(), H = scene.height(), ch = scene.channels();
    const int w = (W + 1) / 2, h = (H + 1) / 2;
    const bool given =
        measured && measured->width() == w && measured->height() == h && measured->channels() == 1;
    Image half = given ? std::move(*measured) : Image::uninitialised(w, h, 1);
    parallelRows(h, [&](int y0, int y1) {
        std::vector<float> l0(static_cast<std::size_t>(W)), l1(static_cast<std::size_t>(W));
        for (int y = y0; y < y1; ++y) {
            float* d = half.row(y);
            if (!given) {
                kernels::luminanceSpan(scene.row(2 * y), W, ch, l0.data());
                kernels::luminanceSpan(scene.row(std::min(2 * y + 1, H - 1)), W, ch, l1.data());
                halfResolutionMean(l0.data(), l1.data(), W, d);
            }
            for (int x = 0; x < w; ++x) d[x] *= scale;
        }
    });
    return half;
}

CHIARO_AVX2_CLONES void lerpRows(const float* a, const float* b, float t, int n, float* out) {
    for (int x = 0; x < n; ++x) out[x] = a[x] + t * (b[x] - a[x]);
}

// counts[i] += the pixels of the row that chose scale i. Four sets of counters take turns:
// neighbours mostly choose the same scale, and one counter would make every increment
// wait for the previous one (5x slower).
void countScales(const float* index, std::size_t n, int scales, std::uint64_t* counts) {
    constexpr int kMaxScales = 16; // ReinhardLocalParams::validate
    std::uint32_t c[4][kMaxScales] = {};
    std::size_t k = 0;
    for (; k + 4 <= n; k += 4)
        for (std::size_t j = 0; j < 4; ++j) ++c[j][int(index[k + j])];
    for (; k < n; ++k) ++c[0][int(index[k])];
    for (int i = 0; i < scales; ++i)
        counts[i] += std::uint64_t(c[0][i]) + c[1][i] + c[2][i] + c[3][i];
}

// The half-resolution rows that 2x linear upsampling reads for full-resolution row y:
// pixel y sits at (y + 0.5) / 2 - 0.5 (edges repeated).
struct HalfRowPair {
    int a, b;
    float t;
};

HalfRowPair halfRowsOf(int y, int halfHeight) {
    const float fy = std::clamp((float(y) + 0.5f) * 0.5f - 0.5f, 0.0f, float(halfHeight - 1));
    const int a = int(fy);
    return {a, std::min(a + 1, halfHeight - 1), fy - float(a)};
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
                   ReinhardLocalReport* report, const DisplayEncoder* encoder, DisplayOutput& out,
                   Image* halfLuminance) {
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
    struct Blur {
        std::vector<float> kernel; ///< taps at full resolution, or at half when half >= 0
        int half = -1;             ///< index among the half-resolution blurs
    };
    std::vector<Blur> blur(static_cast<std::size_t>(blurs));
    const bool halfRes = std::min(W, H) >= 8;
    int rmax = 1, rhalf = 1, halfCount = 0;
    for (Blur& b : blur) {
        const auto i = int(&b - blur.data());
        const float sigma = float(kAlpha1 * std::pow(kRatio, i) / std::sqrt(2.0));
        if (sigma < kHalfResSigma || !halfRes) {
            b.kernel = gaussianKernel(sigma);
            rmax = std::max(rmax, int(b.kernel.size() / 2));
        } else {
            b.kernel = gaussianKernel(std::sqrt(sigma * sigma - 1.0f) * 0.5f);
            b.half = halfCount++;
            rhalf = std::max(rhalf, int(b.kernel.size() / 2));
        }
    }
    // The full-resolution kernels, for the shared vertical pass.
    std::vector<const float*> fullTaps;
    std::vector<int> fullRadii;
    std::vector<const float*> halfTaps; // and the half-resolution ones, likewise
    std::vector<int> halfRadii;
    for (const Blur& b : blur) {
        auto& taps = b.half < 0 ? fullTaps : halfTaps;
        auto& radii = b.half < 0 ? fullRadii : halfRadii;
        taps.push_back(b.kernel.data()), radii.push_back(int(b.kernel.size() / 2));
    }
    const Image halfL =
        halfCount > 0 ? halfResolutionLuminance(scene, scale, halfLuminance) : Image();
    const int hW = halfL.width(), hH = halfL.height();
    const float numerator = float(std::exp2(params.phi) * resolved.key);
    const float eps = float(params.epsilon);
    std::vector<float> bias(std::size_t(params.scales)); // 2^phi a / s^2 of eq. 7
    for (std::size_t i = 0; i < bias.size(); ++i) {
        const double si = std::pow(kRatio, double(i));
        bias[i] = float(numerator / (si * si));
    }

    // The image is processed in bands of rows, each band top to bottom. A band keeps
    // rings of rows: the scaled luminance of the rows that the vertical pass at row y
    // reads (y - rmax .. y + rmax) and the two rows of each half-resolution blur that row
    // y interpolates. Each row is computed once per band as the band moves down, and each
    // row goes through all scales while its blurs, V1, V2 and the choice are a few
    // row-sized buffers in L1/L2. Nothing of the scale space is ever stored full-size.
    constexpr int kBand = 64;
    constexpr int kHalfRing = 3;
    const int lumRing = 2 * rmax + 1;
    struct Workspace {
        std::vector<float> lum, halfRows, halfVerticalRows, line;
        std::vector<float*> halfVertical; ///< the half-resolution blurs' vertical pass
        std::vector<float> blurRows, factor, index, rowOut;
        std::vector<float*> rows; ///< row y of each blur, in blurRows
        std::vector<float> verticalRows;
        std::vector<float*> vertical; ///< the full-resolution blurs' vertical pass
        std::vector<std::uint64_t> scaleCounts;
        std::vector<const float*> rowPtrs;
    };
    tbb::enumerable_thread_specific<Workspace> workspaces;
    if (encoder)
        out.encoded = encoder->allocate(W, H);
    else
        out.display = Image::uninitialised(W, H, 3);
    const int bands = (H + kBand - 1) / kBand;
    tbb::parallel_for(0, bands, [&](int band) {
        const int y0 = band * kBand, y1 = std::min(H, y0 + kBand);
        const auto w = std::size_t(W), hw = std::size_t(hW);
        Workspace& ws = workspaces.local();
        if (ws.factor.size() != w) {
            ws.lum.resize(std::size_t(lumRing) * w);
            ws.halfRows.resize(std::size_t(halfCount * kHalfRing) * hw);
            // Padded by rhalf on each side for the horizontal pass.
            const std::size_t hpw = hw + 2 * std::size_t(rhalf);
            ws.halfVerticalRows.resize(halfTaps.size() * hpw);
            for (std::size_t i = 0; i < halfTaps.size(); ++i)
                ws.halfVertical.push_back(ws.halfVerticalRows.data() + i * hpw +
                                          std::size_t(rhalf));
            ws.line.resize(hw);
            ws.blurRows.resize(blur.size() * w), ws.factor.resize(w), ws.index.resize(w);
            for (std::size_t i = 0; i < blur.size(); ++i)
                ws.rows.push_back(ws.blurRows.data() + i * w);
            // Padded by rmax on each side for the horizontal pass.
            const std::size_t pw = w + 2 * std::size_t(rmax);
            ws.verticalRows.resize(fullTaps.size() * pw);
            for (std::size_t i = 0; i < fullTaps.size(); ++i)
                ws.vertical.push_back(ws.verticalRows.data() + i * pw + std::size_t(rmax));
            ws.rowOut.resize(3 * w);
            ws.scaleCounts.assign(std::size_t(params.scales), 0);
            ws.rowPtrs.resize(std::size_t(2 * std::max(rmax, rhalf) + 1));
        }
        // Scaled luminance L (eq. 2) of row y (mirrored at the image's edges), in its slot.
        auto lumRow = [&](int y) {
            return ws.lum.data() + std::size_t((y - y0 + rmax) % lumRing) * w;
        };
        int nextLum = y0 - rmax;
        auto advanceLum = [&](int upTo) {
            for (; nextLum <= upTo; ++nextLum) {
                float* dst = lumRow(nextLum);
                kernels::luminanceSpan(scene.row(mirrorIndex(nextLum, H)), W, ch, dst);
                for (int x = 0; x < W; ++x) dst[x] *= scale;
            }
        };
        // Half-resolution row hy of every half-resolution blur, in its slot.
        auto halfRow = [&](const Blur& b, int hy) {
            return ws.halfRows.data() + std::size_t(b.half * kHalfRing + hy % kHalfRing) * hw;
        };
        int nextHalf = halfCount ? halfRowsOf(y0, hH).a : 0;
        auto advanceHalf = [&](int upTo) {
            for (; nextHalf <= upTo; ++nextHalf) {
                for (int k = -rhalf; k <= rhalf; ++k)
                    ws.rowPtrs[std::size_t(k + rhalf)] = halfL.row(mirrorIndex(nextHalf + k, hH));
                kernels::convolveVerticalMultiSpan(ws.rowPtrs.data(), rhalf, halfTaps.data(),
                                                   halfRadii.data(), int(halfTaps.size()), hW,
                                                   ws.halfVertical.data());
                for (const Blur& b : blur)
                    if (b.half >= 0)
                        convolveHorizontalInPlace(ws.halfVertical[std::size_t(b.half)], b.kernel,
                                                  hW, halfRow(b, nextHalf));
            }
        };
        // Row y of every blur: the full-resolution ones share one vertical pass.
        auto blurRows = [&](int y) {
            advanceLum(y + rmax);
            const HalfRowPair p = halfCount ? halfRowsOf(y, hH) : HalfRowPair{};
            if (halfCount) advanceHalf(p.b);
            for (int k = -rmax; k <= rmax; ++k) ws.rowPtrs[std::size_t(k + rmax)] = lumRow(y + k);
            kernels::convolveVerticalMultiSpan(ws.rowPtrs.data(), rmax, fullTaps.data(),
                                               fullRadii.data(), int(fullTaps.size()), W,
                                               ws.vertical.data());
            for (std::size_t i = 0, j = 0; i < blur.size(); ++i) {
                const Blur& b = blur[i];
                if (b.half < 0) {
                    convolveHorizontalInPlace(ws.vertical[j++], b.kernel, W, ws.rows[i]);
                    continue;
                }
                lerpRows(halfRow(b, p.a), halfRow(b, p.b), p.t, hW, ws.line.data());
                kernels::upsample2xSpan(ws.line.data(), hW, W, ws.rows[i]);
            }
        };
        for (int y = y0; y < y1; ++y) {
            blurRows(y);
            kernels::selectScaleSpan(ws.rows.data(), bias.data(), params.scales, eps, scale, W,
                                     ws.factor.data(), report ? ws.index.data() : nullptr);
            if (report) countScales(ws.index.data(), w, params.scales, ws.scaleCounts.data());
            const float* src = scene.row(y);
            float* dst = encoder ? ws.rowOut.data() : out.display.row(y);
            // factor = Ld / Lw = (L / (1 + V1)) / (L / scale) = scale / (1 + V1), eq. 9.
            if (saturation == 1.0f) {
                kernels::scaleColourSpan(src, W, ch, ws.factor.data(), dst);
            } else {
                for (int x = 0; x < W; ++x) {
                    const float Lw = luminanceOf(src + std::size_t(x) * ch);
                    scaleColour(src + std::size_t(x) * ch, Lw, Lw * ws.factor[std::size_t(x)],
                                saturation, dst + 3 * x);
                }
            }
            if (encoder) encoder->encodeRowInto(dst, W, 3, y, out.encoded);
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
