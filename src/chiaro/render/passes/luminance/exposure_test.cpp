// GPU luminance measurement against the CPU statistics, and the eye adaptation's step
// response against the closed form.
#include "chiaro/gpu/context.h"
#include "chiaro/render/passes/adaptation/adaptation_pass.h"
#include "chiaro/render/passes/luminance/luminance_pass.h"
#include "chiaro/render/passes/tonemap/tonemap_pass.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/luminance_stats.h"

#include <cmath>

using namespace chiaro;
using namespace chiaro::gpu;
using namespace chiaro::render;

namespace {
Image uniformImage(int w, int h, float L) {
    return chiaro::testing::makeImage(w, h, [L](int, int) { return glm::vec3(L); });
}
} // namespace

TEST(GpuLuminance, MatchesTheCpuStatistics) {
    EglContext context;
    LuminancePass pass;
    // 24 stops of coloured pixels with some black ones, at a size that is not a multiple
    // of the work-group.
    const Image img = chiaro::testing::makeImage(333, 187, [](int x, int y) {
        if ((x * 7 + y * 3) % 29 == 0) return glm::vec3(0.0f);
        const float t = float((x * 131 + y * 71) % 997) / 996.0f;
        return 1e-4f * std::exp2(24.0f * t) * glm::vec3(1.0f, 0.8f + 0.2f * t, 0.6f);
    });
    const LuminanceStats cpu = computeLuminanceStats(img);
    const Texture2D tex = uploadImage(img);
    pass.run(tex, {});
    context.check("luminance passes");
    const LuminanceResult gpu = pass.read();
    EXPECT_NEAR(gpu.logAverage / cpu.logAverage, 1.0, 1e-3)
        << gpu.logAverage << " vs " << cpu.logAverage;
    EXPECT_NEAR(gpu.minLuminance / cpu.min, 1.0, 1e-5);
    EXPECT_NEAR(gpu.maxLuminance / cpu.max, 1.0, 1e-5);
    EXPECT_EQ(gpu.positivePixels, float(cpu.positive));
    EXPECT_LE(std::abs(std::log2(gpu.lowLuminance / cpu.low)), kLuminanceBinStops)
        << gpu.lowLuminance << " vs " << cpu.low;
    EXPECT_LE(std::abs(std::log2(gpu.highLuminance / cpu.high)), kLuminanceBinStops)
        << gpu.highLuminance << " vs " << cpu.high;
}

TEST(GpuLuminance, OneBrightPixelDoesNotSwingTheTrimmedAverage) {
    EglContext context;
    LuminancePass pass;
    Image img = uniformImage(64, 64, 2.0f);
    img.setRgb(10, 10, glm::vec3(1e5f));
    pass.run(uploadImage(img), {});
    const LuminanceResult r = pass.read();
    EXPECT_LE(std::abs(std::log2(r.trimmedAverage / 2.0f)), kLuminanceBinStops);
    EXPECT_NEAR(r.maxLuminance, 1e5f, 1.0f);
}

// A step from 1 to 16 cd/m²: log2 La(t) = 4 − 4 exp(−t/τ_light); back to 1 with τ_dark.
TEST(GpuAdaptation, StepResponseIsExponentialWithSeparateTimeConstants) {
    EglContext context;
    LuminancePass luminance;
    AdaptationPass adaptation;
    const AdaptationPass::Params params; // τ_light 0.4 s, τ_dark 4 s
    const Texture2D dim = uploadImage(uniformImage(32, 32, 1.0f));
    const Texture2D bright = uploadImage(uniformImage(32, 32, 16.0f));
    luminance.run(dim, {});
    adaptation.run(luminance, 0.0f, params, /*reset=*/true);
    // The trimmed average is taken at bin centres: within half a bin (0.08 stops) of 1.
    EXPECT_LE(std::abs(std::log2(adaptation.read().adaptedLuminance)),
              0.5f * kLuminanceBinStops + 1e-5f);
    EXPECT_EQ(adaptation.read().adaptedLuminance, luminance.read().trimmedAverage); // reset
    const float start = std::log2(adaptation.read().adaptedLuminance);
    const float dt = 0.05f;
    luminance.run(bright, {});
    const float target = std::log2(luminance.read().trimmedAverage);
    for (int k = 1; k <= 20; ++k) {
        adaptation.run(luminance, dt, params, false);
        const float expected =
            target + (start - target) * std::exp(-float(k) * dt / params.tauLight);
        EXPECT_NEAR(std::log2(adaptation.read().adaptedLuminance), expected, 1e-3f)
            << "frame " << k;
    }
    const float high = std::log2(adaptation.read().adaptedLuminance);
    luminance.run(dim, {});
    const float darkTarget = std::log2(luminance.read().trimmedAverage);
    for (int k = 1; k <= 10; ++k) {
        adaptation.run(luminance, 0.2f, params, false);
        const float expected =
            darkTarget + (high - darkTarget) * std::exp(-float(k) * 0.2f / params.tauDark);
        EXPECT_NEAR(std::log2(adaptation.read().adaptedLuminance), expected, 1e-3f)
            << "dark frame " << k;
    }
    const AdaptationState s = adaptation.read();
    EXPECT_NEAR(s.exposure, params.key / s.adaptedLuminance, 1e-6f);
    EXPECT_NEAR(s.ev100, std::log2(s.adaptedLuminance * 100.0f / 12.5f), 1e-5f);
    context.check("adaptation");
}

// The adaptation pass's parameter block is uploaded as the bytes of AdaptationBlock: every
// member's std140 offset, as the driver reports it, must be the C++ offset.
TEST(Adaptation, ParameterBlockLayoutMatchesItsCppMirror) {
    gpu::EglContext context;
    const AdaptationPass pass;
#define CHIARO_EXPECT_OFFSET(member)                                                               \
    EXPECT_EQ(pass.program().blockMemberOffset("uAdapt." #member),                                 \
              int(offsetof(AdaptationBlock, params.member)))                                       \
        << #member
    CHIARO_EXPECT_OFFSET(dt);
    CHIARO_EXPECT_OFFSET(tauLight);
    CHIARO_EXPECT_OFFSET(tauDark);
    CHIARO_EXPECT_OFFSET(minLuminance);
    CHIARO_EXPECT_OFFSET(maxLuminance);
    CHIARO_EXPECT_OFFSET(key);
    CHIARO_EXPECT_OFFSET(reset);
    CHIARO_EXPECT_OFFSET(targetLogAverage);
#undef CHIARO_EXPECT_OFFSET
}

// The luminance measurement's parameter block is uploaded as the bytes of LuminanceBlock.
TEST(Luminance, ParameterBlockLayoutMatchesItsCppMirror) {
    gpu::EglContext context;
    const LuminancePass pass;
#define CHIARO_EXPECT_OFFSET(member)                                                               \
    EXPECT_EQ(pass.resolveProgram().blockMemberOffset("uLuminance." #member),                      \
              int(offsetof(LuminanceBlock, params.member)))                                        \
        << #member
    CHIARO_EXPECT_OFFSET(delta);
    CHIARO_EXPECT_OFFSET(lowPercentile);
    CHIARO_EXPECT_OFFSET(highPercentile);
    CHIARO_EXPECT_OFFSET(pixelCount);
#undef CHIARO_EXPECT_OFFSET
}
