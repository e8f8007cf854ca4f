// The GPU tone-mapping pass against the CPU operators of the tone-mapping module: the same
// float image through both, 8-bit sRGB codes within one code (1/255) for every global
// curve.
#include "chiaro/gpu/context.h"
#include "chiaro/render/passes/tonemap/tonemap_pass.h"
#include "chiaro/testing/test_util.h"

#include <cmath>

using namespace chiaro;
using namespace chiaro::gpu;
using namespace chiaro::render;

namespace {
// ~20 stops of coloured HDR with a few black pixels.
Image testScene() {
    return chiaro::testing::makeImage(96, 64, [](int x, int y) {
        if (x == 5 && y % 7 == 0) return glm::vec3(0.0f);
        const float L = 1e-3f * std::exp2(20.0f * float(x) / 95.0f);
        return L * glm::vec3(0.6f + 0.4f * std::sin(0.3f * float(y)), 1.0f,
                             0.5f + 0.5f * std::cos(0.2f * float(y)));
    });
}
} // namespace

TEST(GpuToneMap, EqualsTheCpuOperatorWithinOneCodeForEveryGlobalCurve) {
    EglContext context;
    const Image scene = testScene();
    const ToneMapPass pass;
    const Texture2D hdr = uploadImage(scene);
    const Texture2D out(GL_RGBA8, scene.width(), scene.height());
    EncodeOptions encode; // 8-bit sRGB, no dither
    for (Operator op : allOperators()) {
        for (double saturation : {1.0, 0.7}) {
            ToneMapSettings settings;
            settings.saturation = saturation;
            settings.exposureEv = 0.5;
            const ToneMapResult cpu = toneMap(scene, op, settings, &encode);
            const auto curve = resolveGlobalCurve(op, settings, cpu.stats);
            if (!curve) continue; // local and histogram operators stay on the CPU
            pass.run(hdr, out, *curve);
            context.check("tone-mapping pass");
            const std::vector<std::uint8_t> gpu = readRgba8(out);
            int worst = 0;
            for (int y = 0; y < scene.height(); ++y)
                for (int x = 0; x < scene.width(); ++x)
                    for (int c = 0; c < 3; ++c) {
                        const std::size_t p =
                            std::size_t(y) * std::size_t(scene.width()) + std::size_t(x);
                        const int a = cpu.encoded.bytes8[3 * p + std::size_t(c)];
                        const int b = gpu[4 * p + std::size_t(c)];
                        worst = std::max(worst, std::abs(a - b));
                    }
            EXPECT_LE(worst, 1) << operatorName(op) << " saturation " << saturation;
            if (saturation == 1.0)
                std::cout << operatorName(op) << ": max |GPU - CPU| = " << worst << " code(s)\n";
        }
    }
}

// Dithering: a flat field between two codes comes out as a mix of the two whose mean is
// the true value (to a fraction of a code), for both dither patterns.
TEST(GpuToneMap, DitheredFlatFieldAveragesToTheTrueValue) {
    EglContext context;
    const float value = 100.3f / 255.0f; // linear output (no sRGB), 0.3 of the way up
    const Image flat =
        chiaro::testing::makeImage(64, 64, [&](int, int) { return glm::vec3(value); });
    const Texture2D hdr = uploadImage(flat), out(GL_RGBA8, 64, 64);
    ToneMapPass pass;
    GlobalToneCurve linear; // kToneLinear, scale 1: display = scene
    for (auto d : {ToneMapPass::Dither::Ordered, ToneMapPass::Dither::Noise}) {
        pass.dither = d;
        pass.run(hdr, out, linear, /*srgb=*/false);
        const auto codes = readRgba8(out);
        double mean = 0;
        int lo = 255, hi = 0;
        for (std::size_t i = 0; i < codes.size(); i += 4) {
            mean += codes[i];
            lo = std::min(lo, int(codes[i]));
            hi = std::max(hi, int(codes[i]));
        }
        mean /= double(codes.size() / 4);
        EXPECT_NEAR(mean, 100.3, 0.05) << int(d);
        EXPECT_EQ(lo, 100);
        EXPECT_EQ(hi, 101);
    }
}
