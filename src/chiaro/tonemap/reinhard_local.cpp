#include "chiaro/tonemap/reinhard_local.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"
#include "chiaro/tonemap/apply.h"
#include "chiaro/tonemap/gaussian.h"

#include <cmath>

namespace chiaro {

Image reinhardLocal(const Image& scene, const ReinhardLocalParams& params,
                    const LuminanceStats& stats, float exposure, float saturation,
                    ReinhardLocalReport* report) {
    if (!(params.phi >= 1 && params.phi <= 20))
        throw UsageError(fmt::format("--phi {} out of range [1, 20]", params.phi));
    if (!(params.epsilon > 0 && params.epsilon < 1))
        throw UsageError(fmt::format("--epsilon {} out of range (0, 1)", params.epsilon));
    if (params.scales < 1 || params.scales > 16)
        throw UsageError(fmt::format("--scales {} out of range [1, 16]", params.scales));
    ReinhardParams global;
    global.key = params.key;
    const ReinhardResolved resolved = resolveReinhard(global, stats);

    const int W = scene.width(), H = scene.height(), ch = scene.channels();
    const float scale = float(resolved.scale()) * exposure;
    // Scaled luminance L (eq. 2).
    Image L = Image::uninitialised(W, H, 1);
    parallelRows(H, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            const float* src = scene.row(y);
            float* dst = L.row(y);
            for (int x = 0; x < W; ++x) dst[x] = scale * luminanceOf(src + std::size_t(x) * ch);
        }
    });

    constexpr double kAlpha1 = 0.35355339059327373; // 1 / (2 sqrt 2)
    constexpr double kRatio = 1.6;
    auto sigmaOf = [&](int i) { return float(kAlpha1 * std::pow(kRatio, i) / std::sqrt(2.0)); };

    Image v1 = Image::uninitialised(W, H, 1), v2 = Image::uninitialised(W, H, 1), scratch;
    Image chosen = Image::uninitialised(W, H, 1); // V1 at the chosen scale
    std::vector<std::uint8_t> scaleOf(std::size_t(W) * std::size_t(H), 0);
    std::vector<std::uint8_t> done(scaleOf.size(), 0);
    gaussianBlur(L, sigmaOf(0), v1, scratch);
    const float numerator = float(std::exp2(params.phi) * resolved.key);
    const float eps = float(params.epsilon);
    for (int i = 0; i < params.scales; ++i) {
        gaussianBlur(L, sigmaOf(i + 1), v2, scratch);
        const double s = std::pow(kRatio, i);
        const float bias = float(numerator / (s * s));
        const bool last = i == params.scales - 1;
        parallelRows(H, [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const float* a = v1.row(y);
                const float* b = v2.row(y);
                float* c = chosen.row(y);
                const std::size_t base = std::size_t(y) * std::size_t(W);
                for (int x = 0; x < W; ++x) {
                    if (done[base + x]) continue;
                    const float V = (a[x] - b[x]) / (bias + a[x]);
                    if (std::fabs(V) > eps || last) {
                        c[x] = a[x];
                        done[base + x] = 1;
                        scaleOf[base + x] = std::uint8_t(i);
                    }
                }
            }
        });
        std::swap(v1, v2);
    }

    Image out = Image::uninitialised(W, H, 3);
    parallelRows(H, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            const float* src = scene.row(y);
            const float* l = L.row(y);
            const float* c = chosen.row(y);
            float* dst = out.row(y);
            for (int x = 0; x < W; ++x) {
                const float* p = src + std::size_t(x) * ch;
                const float Lw = luminanceOf(p);
                scaleColour(p, Lw, l[x] / (1.0f + c[x]), saturation, dst + 3 * x); // eq. 9
            }
        }
    });
    if (report) {
        report->resolved = resolved;
        report->scaleHistogram.assign(std::size_t(params.scales), 0.0);
        for (auto s : scaleOf) report->scaleHistogram[s] += 1.0;
        for (double& f : report->scaleHistogram)
            f /= double(std::max<std::size_t>(1, scaleOf.size()));
    }
    return out;
}

} // namespace chiaro
