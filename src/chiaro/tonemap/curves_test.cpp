// Properties every tone curve must have (f(0) = 0, monotone, output in [0,1], responds to
// exposure, white maps to 1 where defined) and a few known values.
#include "chiaro/core/color.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/operators.h"
#include "chiaro/tonemap/tone_curves.h"

#include <cmath>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

using namespace chiaro;

TEST(ToneCurves, KnownValues) {
    // Narkowicz: f(1) = (2.51 + 0.03) / (2.43 + 0.59 + 0.14).
    EXPECT_NEAR(acesNarkowicz(glm::vec3(1)).x, 2.54 / 3.16, 1e-6);
    EXPECT_NEAR(hable(glm::vec3(glsl::kHableWhite / 2)).x, 1.0, 1e-5);
    EXPECT_NEAR(pbrNeutral(glm::vec3(0.5f)).x, 0.46f, 1e-6);   // identity minus the 0.04 toe
    EXPECT_NEAR(reinhardExtended(3.0f, 9.0f), 1.0f, 1e-6);     // L = Lwhite -> 1
    EXPECT_NEAR(reinhardExtended(1.0f, 1e30f), 0.5f, 1e-6);    // L / (1 + L)
    EXPECT_NEAR(wardContrastScale(50.0f, 100.0f), 1.0f, 1e-6); // adapted to Ldmax/2: m = 1
}

TEST(ToneCurves, PropertiesOfEveryOperator) {
    // A grey ramp over 24 stops; each operator's display luminance along it.
    const Image ramp = chiaro::testing::makeRamp(512, 1, 1e-4, 24);
    for (Operator op : allOperators()) {
        SCOPED_TRACE(std::string(operatorName(op)));
        ToneMapSettings s;
        const auto r = toneMap(ramp, op, s);
        float prev = -1;
        for (int x = 0; x < 512; ++x) {
            const float v = r.display.at(x, 0, 1);
            ASSERT_GE(v, 0.0f);
            ASSERT_LE(v, 1.0f);
            if (op != Operator::ReinhardLocal && op != Operator::Segmented) {
                ASSERT_GE(v, prev - 1e-6f) << x; // monotone (the local operators are not)
            }
            prev = v;
        }
        // f(0) = 0: a black pixel stays black.
        Image black(2, 1, 3);
        black.setRgb(1, 0, glm::vec3(1.0f));
        EXPECT_EQ(toneMap(black, op, s).display.at(0, 0, 0), 0.0f);
        // Responds to exposure: one stop up brightens the mid-tones.
        ToneMapSettings up = s;
        up.exposureEv = 1;
        const auto r2 = toneMap(ramp, op, up);
        EXPECT_GT(r2.display.at(200, 0, 1), r.display.at(200, 0, 1));
    }
}

TEST(ToneCurves, WhitePointMapsToOne) {
    EXPECT_NEAR(luminance(hable(glm::vec3(11.2f / 2))), 1.0f, 1e-5); // W after the 2x bias
    const Image ramp = chiaro::testing::makeRamp(64, 1, 1e-2, 10);
    ToneMapSettings s;
    s.reinhard.white = ReinhardParams::White::Max;
    EXPECT_NEAR(toneMap(ramp, Operator::Reinhard, s).display.at(63, 0, 1), 1.0f, 1e-5);
    const auto d = toneMap(ramp, Operator::Drago, s); // Ldmax = 100: Lwmax -> 1
    EXPECT_NEAR(d.display.at(63, 0, 1), 1.0f, 1e-4);
}

TEST(ToneCurves, SameOutputForOneAndTwoThreads) {
    const Image img = chiaro::testing::makeImage(203, 117, [](int x, int y) {
        return glm::vec3(std::exp2(float((x * 13 + y * 7) % 61) / 4.0f - 8.0f), 0.3f,
                         0.02f * float(y));
    });
    for (Operator op : allOperators()) {
        ToneMapSettings s;
        s.ward.sensitivity = s.ward.veil = s.ward.acuity = s.ward.scotopic = true;
        ToneMapResult a, b;
        {
            tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
            a = toneMap(img, op, s);
        }
        {
            tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
            b = toneMap(img, op, s);
        }
        for (int y = 0; y < img.height(); ++y)
            for (std::size_t i = 0; i < a.display.stride(); ++i)
                ASSERT_EQ(a.display.row(y)[i], b.display.row(y)[i]) << operatorName(op);
    }
}

TEST(ToneCurves, StreamedEncodingEqualsEncodingTheFloatResult) {
    // The streaming path (rows mapped and encoded in cache) must give the same codes as
    // mapping to a float image and encoding that, dither included.
    const Image img = chiaro::testing::makeImage(301, 67, [](int x, int y) {
        return glm::vec3(std::exp2(float((x * 5 + y * 3) % 53) / 3.0f - 9.0f), 0.2f,
                         0.01f * float(x));
    });
    EncodeOptions enc;
    enc.dither = Dither::Ordered;
    for (Operator op : allOperators()) {
        const ToneMapSettings s;
        const ToneMapResult streamed = toneMap(img, op, s, &enc);
        const EncodedImage reference = encodeImage(toneMap(img, op, s).display, enc);
        ASSERT_EQ(streamed.encoded.width, reference.width);
        for (std::size_t i = 0; i < std::size_t(img.width()) * img.height() * 3; ++i)
            ASSERT_EQ(streamed.encoded.bytes8[i], reference.bytes8[i])
                << operatorName(op) << " at " << i;
    }
}

namespace {
// Khronos PBR Neutral as the specification writes it, with its branches.
glm::vec3 pbrNeutralReference(glm::vec3 color) {
    const float startCompression = 0.8f - 0.04f, desaturation = 0.15f;
    const float x = std::min(color.x, std::min(color.y, color.z));
    const float offset = x < 0.08f ? x - 6.25f * x * x : 0.04f;
    color -= offset;
    const float peak = std::max(color.x, std::max(color.y, color.z));
    if (peak < startCompression) return color;
    const float d = 1.0f - startCompression;
    const float newPeak = 1.0f - d * d / (peak + d - startCompression);
    color *= newPeak / peak;
    const float g = 1.0f - 1.0f / (desaturation * (peak - newPeak) + 1.0f);
    return glm::mix(color, glm::vec3(newPeak), g);
}
} // namespace

TEST(ToneCurves, BranchFreePbrNeutralEqualsTheSpecification) {
    double worst = 0;
    for (int i = 0; i < 20000; ++i) {
        const glm::vec3 c(std::exp2(float(i % 97) / 8.0f - 8.0f),
                          std::exp2(float(i % 89) / 7.0f - 8.0f), float(i % 13) * 0.1f);
        const glm::vec3 a = pbrNeutral(c), b = pbrNeutralReference(c);
        worst = std::max({worst, double(std::fabs(a.x - b.x)), double(std::fabs(a.y - b.y)),
                          double(std::fabs(a.z - b.z))});
    }
    EXPECT_LT(worst, 2e-6);
}

// The registry is the one list of operators: each enum value once, with a name that parses
// back to it, and the GPU flag exactly where the operator has a global curve.
TEST(OperatorRegistry, ListsEveryOperatorOnceWithItsGpuCurve) {
    const auto& reg = chiaro::operatorRegistry();
    EXPECT_EQ(reg.size(), std::size_t(int(chiaro::Operator::Agx) + 1));
    for (const auto& info : reg) {
        EXPECT_EQ(chiaro::parseOperator(info.name), info.op) << info.name;
        EXPECT_EQ(&chiaro::operatorInfo(info.op), &info);
        EXPECT_EQ(info.gpu(), chiaro::globalCurve(info.op, {}).has_value()) << info.name;
        EXPECT_FALSE(info.summary.empty());
        for (const auto& p : info.parameters) {
            EXPECT_TRUE(p.defaultValue >= p.min && p.defaultValue <= p.max) << p.name;
            // The library's words (a front end spells its options): no leading dashes.
            EXPECT_NE(p.name.substr(0, 1), "-") << p.name;
        }
    }
    EXPECT_EQ(chiaro::operatorNames(true).size(), 9u);
}

// exposureScale() — the one place a curve's exposure is derived, by the CPU operators and the
// GPU pass alike — against values worked out by hand from the papers' formulas.
TEST(ExposureScale, KnownValuesPerOperator) {
    using chiaro::glsl::FrameLuminance;
    auto curve = [](chiaro::Operator op, chiaro::ToneMapSettings s = {}) {
        return *chiaro::globalCurve(op, s);
    };
    // Linear and the filmic curves: a / L_adapted (a = 0.18), times 2^EV.
    chiaro::ToneMapSettings ev1;
    ev1.exposureEv = 1;
    EXPECT_NEAR(exposureScale(curve(chiaro::Operator::Linear), {2, 0.1f, 10, 20}).scale, 0.09,
                1e-6);
    EXPECT_NEAR(exposureScale(curve(chiaro::Operator::Aces, ev1), {2, 0.1f, 10, 20}).scale, 0.18,
                1e-6);
    // Reinhard, automatic: a range symmetric about the log-average gives a = 0.18 (JGT 2002,
    // exponent 0), and 12 stops give Lwhite = 1.5 * 2^(12 - 5) = 192.
    const FrameLuminance symmetric{1, 1.0f / 64, 64, 100};
    auto e = exposureScale(curve(chiaro::Operator::Reinhard), symmetric);
    EXPECT_NEAR(e.scale, 0.18, 1e-6);
    EXPECT_NEAR(std::sqrt(e.whiteSq), 192.0, 1e-3);
    // ... at the top of the range: a = 0.72; white 'max': the brightest pixel, scaled.
    chiaro::ToneMapSettings maxWhite;
    maxWhite.reinhard.white = chiaro::ReinhardParams::White::Max;
    e = exposureScale(curve(chiaro::Operator::Reinhard, maxWhite), {64, 1.0f / 64, 64, 100});
    EXPECT_NEAR(e.scale, 0.72 / 64, 1e-7);
    EXPECT_NEAR(std::sqrt(e.whiteSq), 100 * 0.72 / 64, 1e-5);
    // No positive range (a flat frame): a = 0.18 and Lwhite = the largest scaled luminance.
    e = exposureScale(curve(chiaro::Operator::Reinhard), {5, 5, 5, 5});
    EXPECT_NEAR(e.scale, 0.18 / 5, 1e-7);
    EXPECT_NEAR(std::sqrt(e.whiteSq), 0.18, 1e-6);
    // Drago: luminance relative to the adaptation; Lwmax likewise; Ldmax / 100.
    e = exposureScale(curve(chiaro::Operator::Drago), {4, 0.1f, 50, 100});
    EXPECT_NEAR(e.scale, 0.25, 1e-7);
    EXPECT_NEAR(e.lwMax, 25.0, 1e-5);
    EXPECT_NEAR(e.ldScale, 1.0, 1e-7);
    // Ward 1994: m = ((1.219 + (Ldmax/2)^0.4) / (1.219 + Lwa^0.4))^2.5, display = m Lw / Ldmax.
    chiaro::ToneMapSettings nits1;
    nits1.wardContrast.nitsPerUnit = 1;
    const double m = std::pow((1.219 + std::pow(50.0, 0.4)) / (1.219 + std::pow(10.0, 0.4)), 2.5);
    EXPECT_NEAR(
        exposureScale(curve(chiaro::Operator::WardContrast, nits1), {10, 1, 100, 200}).scale,
        m / 100, 1e-6 * m);
}
