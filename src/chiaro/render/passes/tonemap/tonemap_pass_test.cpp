// The GPU tone-mapping pass against the CPU operators of the tone-mapping module: the same
// float image through both — the GPU resolving the exposure from the image's statistics
// with the shared exposureScale() — 8-bit sRGB codes within one code (1/255) for every
// global curve; and the pass's parameter block laid out as its C++ mirror.
#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/render/passes/tonemap/tonemap_pass.h"
#include "chiaro/testing/test_util.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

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
    ToneMapPass pass;
    const Texture2D hdr = uploadImage(scene);
    const Texture2D out(GL_RGBA8, scene.width(), scene.height());
    EncodeOptions encode; // 8-bit sRGB, no dither
    for (Operator op : allOperators()) {
        for (double saturation : {1.0, 0.7}) {
            ToneMapSettings settings;
            settings.saturation = saturation;
            settings.exposureEv = 0.5;
            const ToneMapResult cpu = toneMap(scene, op, settings, &encode);
            const auto curve = globalCurve(op, settings);
            if (!curve) continue; // local and histogram operators stay on the CPU
            pass.run(hdr, out, *curve, frameLuminance(cpu.stats));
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
    glsl::GlobalCurve linear = *globalCurve(Operator::Linear, {});
    linear.key = 1; // scale = key / adapted = 1: display = scene
    for (auto d : {Dither::Ordered, Dither::BlueNoise}) {
        pass.dither = d;
        pass.run(hdr, out, linear, {1.0f, 0.0f, 0.0f, 1.0f}, /*srgb=*/false);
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

// The parameter block is uploaded as the bytes of ToneMapBlock: every member's std140 offset,
// as the driver reports it, must be the C++ offset.
TEST(GpuToneMap, ParameterBlockLayoutMatchesItsCppMirror) {
    EglContext context;
    const ToneMapPass pass;
    const GLuint program = pass.program().id();
#define CHIARO_EXPECT_OFFSET(glslName, member)                                                     \
    EXPECT_EQ(pass.program().blockMemberOffset(glslName), int(offsetof(ToneMapBlock, member)))     \
        << glslName
    CHIARO_EXPECT_OFFSET("curve.op", curve.op);
    CHIARO_EXPECT_OFFSET("curve.key", curve.key);
    CHIARO_EXPECT_OFFSET("curve.whiteMode", curve.whiteMode);
    CHIARO_EXPECT_OFFSET("curve.white", curve.white);
    CHIARO_EXPECT_OFFSET("curve.exposure", curve.exposure);
    CHIARO_EXPECT_OFFSET("curve.nitsPerUnit", curve.nitsPerUnit);
    CHIARO_EXPECT_OFFSET("curve.ldmax", curve.ldmax);
    CHIARO_EXPECT_OFFSET("curve.saturation", curve.saturation);
    CHIARO_EXPECT_OFFSET("curve.bias", curve.bias);
    CHIARO_EXPECT_OFFSET("frame.adapted", frame.adapted);
    CHIARO_EXPECT_OFFSET("frame.low", frame.low);
    CHIARO_EXPECT_OFFSET("frame.high", frame.high);
    CHIARO_EXPECT_OFFSET("frame.maxLuminance", frame.maxLuminance);
    CHIARO_EXPECT_OFFSET("tmOutput.signal", output.signal);
    CHIARO_EXPECT_OFFSET("tmOutput.peakNits", output.peakNits);
    CHIARO_EXPECT_OFFSET("tmOutput.codeStep", output.codeStep);
    CHIARO_EXPECT_OFFSET("tmOutput.dither", output.dither);
    CHIARO_EXPECT_OFFSET("tmOutput.blueShift", output.blueShift);
    CHIARO_EXPECT_OFFSET("tmOutput.frameSource", output.frameSource);
#undef CHIARO_EXPECT_OFFSET
    const GLuint block = glGetProgramResourceIndex(program, GL_UNIFORM_BLOCK, "ToneMapBlock");
    ASSERT_NE(block, GL_INVALID_INDEX);
    const GLenum prop = GL_BUFFER_DATA_SIZE;
    GLint size = 0;
    glGetProgramResourceiv(program, GL_UNIFORM_BLOCK, block, 1, &prop, 1, nullptr, &size);
    EXPECT_LE(size, int(sizeof(ToneMapBlock)));
}

// The blue shift in the pass is the CPU's: a dim (mesopic) frame within one code of
// `toneMap` with blueShift, and visibly bluer than without.
TEST(GpuToneMap, BlueShiftEqualsTheCpu) {
    EglContext context;
    const Image scene = chiaro::testing::makeImage(64, 32, [](int x, int y) {
        const float l = 0.02f * std::exp2(6.0f * float(x) / 63.0f); // La ~ 0.1 cd/m²
        return l * glm::vec3(1.0f, 0.5f + 0.01f * float(y), 0.2f);
    });
    ToneMapPass pass;
    const Texture2D hdr = uploadImage(scene);
    const Texture2D out(GL_RGBA8, scene.width(), scene.height());
    EncodeOptions encode;
    ToneMapSettings settings;
    settings.blueShift = true;
    settings.ward.nitsPerUnit = 1; // the renderer's units: cd/m² (the curve's nitsPerUnit)
    const ToneMapResult cpu = toneMap(scene, Operator::Reinhard, settings, &encode);
    ASSERT_GT(cpu.parameters["blue_shift"]["rod_weight"].get<double>(), 0.3);
    pass.blueShift = true;
    pass.run(hdr, out, *globalCurve(Operator::Reinhard, settings), frameLuminance(cpu.stats));
    const std::vector<std::uint8_t> shifted = readRgba8(out);
    pass.blueShift = false;
    pass.run(hdr, out, *globalCurve(Operator::Reinhard, settings), frameLuminance(cpu.stats));
    const std::vector<std::uint8_t> plain = readRgba8(out);
    int worst = 0, bluer = 0;
    for (std::size_t p = 0; p < scene.pixelCount(); ++p) {
        for (std::size_t c = 0; c < 3; ++c)
            worst = std::max(
                worst, std::abs(int(cpu.encoded.bytes8[3 * p + c]) - int(shifted[4 * p + c])));
        bluer = std::max(bluer, int(shifted[4 * p + 2]) - int(plain[4 * p + 2]));
    }
    EXPECT_LE(worst, 1);
    EXPECT_GT(bluer, 20);
}

namespace {
/// Display codes of the GPU output against the CPU's: the mean and 99th percentile of the
/// absolute differences over every channel, in codes of 255, and the largest.
struct CodeDiff {
    double mean = 0;
    int p99 = 0, max = 0;
};
CodeDiff codeDiff(const std::uint8_t* cpuRgb, const std::vector<std::uint8_t>& gpuRgba) {
    std::vector<int> diff;
    double sum = 0;
    for (std::size_t p = 0; p < gpuRgba.size() / 4; ++p)
        for (std::size_t c = 0; c < 3; ++c) {
            const int d = std::abs(int(cpuRgb[3 * p + c]) - int(gpuRgba[4 * p + c]));
            diff.push_back(d);
            sum += d;
        }
    std::sort(diff.begin(), diff.end());
    return {sum / double(diff.size()), diff[diff.size() * 99 / 100], diff.back()};
}
} // namespace

// Reinhard's local operator on the GPU (the pass's local mode) against the CPU operator on
// the same image and frame luminance: display codes within the stated tolerance (mean at
// most 1 code of 255, 99th percentile at most 4; llvmpipe measures a mean of 3e-4 codes and
// at most 1), with and without colour saturation, for sizes even and odd (the
// half-resolution blurs' edges).
TEST(GpuToneMap, ReinhardLocalEqualsTheCpuOperator) {
    EglContext context;
    for (auto [w, h] : {std::pair{240, 160}, {211, 97}}) {
        const Image scene = chiaro::testing::makeImage(w, h, [](int x, int y) {
            // Regions 1000:1 apart with a hashed texture (a separable pattern would put whole
            // rows exactly at the scale threshold), a bright window, a gradient.
            const float region = x < 90 ? 0.02f : (y < 40 ? 30.0f : 1.0f);
            const std::uint32_t hsh =
                (std::uint32_t(x) * 73856093u) ^ (std::uint32_t(y) * 19349663u);
            const float tex = 0.7f + 0.6f * float((hsh >> 8) % 1024u) / 1023.0f;
            return region * tex * glm::vec3(0.9f, 1.0f, 0.8f + 0.002f * float(x));
        });
        const Texture2D hdr = uploadImage(scene);
        const Texture2D out(GL_RGBA8, w, h);
        EncodeOptions encode;
        for (double saturation : {1.0, 0.8}) {
            ToneMapSettings settings;
            settings.saturation = saturation;
            const ToneMapResult cpu = toneMap(scene, Operator::ReinhardLocal, settings, &encode);
            ToneMapPass pass;
            pass.setLocal(settings.reinhardLocal);
            pass.run(hdr, out, *globalCurve(Operator::Reinhard, settings),
                     frameLuminance(cpu.stats));
            context.check("local tone-mapping pass");
            const CodeDiff d = codeDiff(cpu.encoded.bytes8.get(), readRgba8(out));
            std::cout << "reinhard-local " << w << "x" << h << " saturation " << saturation
                      << ": GPU vs CPU mean " << d.mean << " codes, p99 " << d.p99 << ", max "
                      << d.max << "\n";
            EXPECT_LE(d.mean, 1.0);
            EXPECT_LE(d.p99, 4);
        }
    }
    ToneMapPass pass;
    ReinhardLocalParams tooMany;
    tooMany.scales = 13;
    EXPECT_THROW(pass.setLocal(tooMany), ParameterError);
}

// Durand 2002 on the GPU's bilateral grid against the CPU operator on the same image: display
// codes within the stated tolerance (mean at most 1 code of 255, 99th percentile at most 4),
// B_1 and B_99 of the histogram within 0.01 ln units of the CPU's exact selection, for sizes
// even and odd, with and without colour saturation, a frame of 20 stops with black pixels
// and one whose cells are single pixels (sigma_s = 1).
TEST(GpuToneMap, DurandEqualsTheCpuOperator) {
    EglContext context;
    // Regions 1000:1 apart with a hashed texture, a bright window; a window of it.
    auto regions = [](int w, int h, int x0, int y0) {
        return chiaro::testing::makeImage(w, h, [=](int xi, int yi) {
            const int x = xi + x0, y = yi + y0;
            const float region = x < 90 ? 0.02f : (y < 40 ? 30.0f : 1.0f);
            const std::uint32_t hsh =
                (std::uint32_t(x) * 73856093u) ^ (std::uint32_t(y) * 19349663u);
            const float tex = 0.7f + 0.6f * float((hsh >> 8) % 1024u) / 1023.0f;
            return region * tex * glm::vec3(0.9f, 1.0f, 0.8f + 0.002f * float(x));
        });
    };
    struct Case {
        const char* name;
        Image scene;
        std::optional<double> sigmaS;
    };
    std::vector<Case> cases;
    cases.push_back({"regions 240x160", regions(240, 160, 0, 0), std::nullopt});
    cases.push_back({"regions 211x97", regions(211, 97, 3, 5), std::nullopt});
    cases.push_back({"20 stops 96x64", testScene(), std::nullopt});
    cases.push_back({"sigma_s 1, 61x43", regions(61, 43, 80, 20), 1.0});
    for (const Case& c : cases) {
        const Texture2D hdr = uploadImage(c.scene);
        const Texture2D out(GL_RGBA8, c.scene.width(), c.scene.height());
        EncodeOptions encode;
        for (double saturation : {1.0, 0.8}) {
            ToneMapSettings settings;
            settings.saturation = saturation;
            settings.durand.sigmaS = c.sigmaS;
            const ToneMapResult cpu = toneMap(c.scene, Operator::Durand02, settings, &encode);
            ToneMapPass pass;
            pass.setDurand(settings.durand);
            pass.run(hdr, out, *globalCurve(Operator::Linear, settings), frameLuminance(cpu.stats));
            context.check("Durand tone-mapping pass");
            const CodeDiff d = codeDiff(cpu.encoded.bytes8.get(), readRgba8(out));
            const DurandGpu::Report r = *pass.durandReport();
            const auto& P = cpu.parameters;
            std::cout << "durand02 " << c.name << " saturation " << saturation
                      << ": GPU vs CPU mean " << d.mean << " codes, p99 " << d.p99 << ", max "
                      << d.max << "; B1 " << r.baseLow << " vs " << P["base_low"] << ", B99 "
                      << r.baseHigh << " vs " << P["base_high"] << "\n";
            EXPECT_LE(d.mean, 1.0) << c.name;
            EXPECT_LE(d.p99, 4) << c.name;
            EXPECT_NEAR(r.baseLow, P["base_low"].get<double>(), 0.01) << c.name;
            EXPECT_NEAR(r.baseHigh, P["base_high"].get<double>(), 0.01) << c.name;
            EXPECT_NEAR(r.compression, P["compression"].get<double>(), 1e-3) << c.name;
            EXPECT_NEAR(r.saturation, P["colour_saturation"].get<double>(), 1e-3) << c.name;
        }
    }
}

// A black frame comes out black; a grid that would not fit is refused before it is made.
TEST(GpuToneMap, DurandBlackFrameAndGridLimit) {
    EglContext context;
    const Image black(37, 21, 3);
    const Texture2D hdr = uploadImage(black);
    const Texture2D out(GL_RGBA8, 37, 21);
    ToneMapPass pass;
    pass.setDurand({});
    ToneMapSettings settings;
    pass.run(hdr, out, *globalCurve(Operator::Linear, settings), glsl::FrameLuminance{});
    const std::vector<std::uint8_t> codes = readRgba8(out);
    for (std::size_t i = 0; i < codes.size(); ++i) {
        if (i % 4 != 3) {
            ASSERT_EQ(codes[i], 0) << i;
        }
    }
    DurandParams tiny;
    tiny.sigmaS = 1.0;
    EXPECT_THROW(durandGridParams(8192, 8192, tiny, 1), ParameterError);
    EXPECT_NO_THROW(durandGridParams(3840, 2160, DurandParams{}, 1));
}

TEST(GpuToneMap, DurandBlockLayoutMatchesItsCppMirror) {
    EglContext context;
    const DurandGpu durand(DurandParams{}, HdrTarget{}, {});
    const gpu::Program& program = durand.outputProgram();
#define CHIARO_EXPECT_OFFSET(member)                                                               \
    EXPECT_EQ(program.blockMemberOffset("grid." #member), int(offsetof(DurandBlock, grid.member))) \
        << #member
    CHIARO_EXPECT_OFFSET(width);
    CHIARO_EXPECT_OFFSET(height);
    CHIARO_EXPECT_OFFSET(gridWidth);
    CHIARO_EXPECT_OFFSET(gridHeight);
    CHIARO_EXPECT_OFFSET(maxDepth);
    CHIARO_EXPECT_OFFSET(sampleStride);
    CHIARO_EXPECT_OFFSET(spatialRadius);
    CHIARO_EXPECT_OFFSET(rangeRadius);
    CHIARO_EXPECT_OFFSET(cell);
    CHIARO_EXPECT_OFFSET(invCell);
    CHIARO_EXPECT_OFFSET(cellRange);
    CHIARO_EXPECT_OFFSET(invCellRange);
    CHIARO_EXPECT_OFFSET(maxRange);
    CHIARO_EXPECT_OFFSET(fixedScale);
    CHIARO_EXPECT_OFFSET(baseContrast);
    CHIARO_EXPECT_OFFSET(saturation);
#undef CHIARO_EXPECT_OFFSET
}

// With the frame from the GPU's buffers, the anchor follows the eye: adapted to a quarter of
// the measured luminance, the picture is 4^cf brighter (linear display values, away from
// clipping) than adapted to the frame itself, which is the still image.
TEST(GpuToneMap, DurandAnchorFollowsTheAdaptation) {
    EglContext context;
    const Image scene = testScene();
    const Texture2D hdr = uploadImage(scene);
    const Texture2D out(GL_RGBA8, scene.width(), scene.height());
    ToneMapSettings settings;
    settings.exposureEv = -3; // the brightened picture stays below 1
    const glsl::GlobalCurve curve = *globalCurve(Operator::Linear, settings);
    ToneMapPass pass;
    pass.setDurand({});
    pass.run(hdr, out, curve, glsl::FrameLuminance{}, false);
    const std::vector<std::uint8_t> still = readRgba8(out);
    auto meanOf = [](const std::vector<std::uint8_t>& v) {
        double sum = 0;
        for (std::size_t i = 0; i < v.size(); ++i)
            if (i % 4 != 3) sum += v[i];
        return sum / double(v.size() / 4 * 3);
    };
    const float logAverage = 2.5f; // any: only the ratio matters
    for (float adaptedOverMeasured : {1.0f, 0.25f}) {
        // The ratio is the adaptation buffer's (adapted, target, EV100, exposure, measured);
        // the luminance result's log-average plays no part.
        const float result[8] = {9 * logAverage, 0, 0, 0, 0, logAverage, 0, 0};
        const float adaptation[5] = {logAverage * adaptedOverMeasured, logAverage, 0, 0,
                                     logAverage};
        const Buffer luminance(sizeof(result), result), adapt(sizeof(adaptation), adaptation);
        pass.runAuto(hdr, out, curve, luminance, adapt, false);
        const std::vector<std::uint8_t> moved = readRgba8(out);
        const double cf = pass.durandReport()->compression;
        const double ratio = meanOf(moved) / meanOf(still);
        std::cout << "adapted/measured " << adaptedOverMeasured << ": cf " << cf
                  << ", picture brighter by " << ratio << " (4^cf = " << std::pow(4.0, cf) << ")\n";
        EXPECT_NEAR(ratio, std::pow(1.0 / adaptedOverMeasured, cf), 0.03 * ratio);
    }
}
