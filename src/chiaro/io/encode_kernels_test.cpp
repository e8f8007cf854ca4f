// The display encoder's SIMD kernels: each target gives the portable target's bits, and
// the sRGB codes are the exact curve's within the stated error.
#include "chiaro/core/color.h"
#include "chiaro/core/simd.h"
#include "chiaro/io/encode.h"

#include <cmath>
#include <gtest/gtest.h>
#include <limits>
#include <random>

using namespace chiaro;

namespace {

// A 40-stop sweep, 2^-30 .. 2^10, plus the values a renderer can leave behind (NaN,
// +-Inf, negatives, denormals, exact 0 and 1); 4 channels and an odd width so the RGBA
// load and the padded tail run too.
Image sweep(int channels) {
    std::vector<float> v;
    for (int i = 0; i <= 40 * 64; ++i) v.push_back(std::exp2(-30.0f + float(i) / 64.0f));
    const float inf = std::numeric_limits<float>::infinity();
    for (float s : {0.0f, 1.0f, -1.0f, -0.0f, inf, -inf, std::numeric_limits<float>::quiet_NaN(),
                    1e-40f, 0.0031308f, 0.5f, 0.99999994f, 1.0000001f})
        v.push_back(s);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    for (int i = 0; i < 4000; ++i) v.push_back(u(rng));
    const int w = int(v.size() / 3) | 1;
    Image img(w, 1, channels);
    for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c) img.at(x, 0, c) = v[(std::size_t(3 * x + c)) % v.size()];
    return img;
}

std::vector<EncodeOptions> allOptions() {
    std::vector<EncodeOptions> all;
    for (Transfer t : {Transfer::Srgb, Transfer::Gamma, Transfer::Linear})
        for (int bits : {8, 16})
            for (Dither d : {Dither::None, Dither::Ordered, Dither::BlueNoise}) {
                EncodeOptions o;
                o.transfer = t, o.bits = bits, o.dither = d;
                all.push_back(o);
            }
    return all;
}

} // namespace

TEST(EncodeKernels, EveryTargetGivesThePortableTargetsBits) {
    for (int channels : {3, 4})
        for (const EncodeOptions& o : allOptions()) {
            const Image img = sweep(channels);
            EncodedImage reference;
            {
                const ForceSimdTarget portable(portableSimdTarget());
                reference = encodeImage(img, o);
            }
            for (const std::string& target : simdTargets()) {
                const ForceSimdTarget force(target);
                const EncodedImage e = encodeImage(img, o);
                const std::size_t n = std::size_t(e.width) * 3;
                int differ = 0;
                for (std::size_t i = 0; i < n; ++i)
                    differ += o.bits == 8 ? e.bytes8[i] != reference.bytes8[i]
                                          : e.bytes16[i] != reference.bytes16[i];
                EXPECT_EQ(differ, 0)
                    << target << ", " << channels << " channels, bits " << o.bits << ", transfer "
                    << int(o.transfer) << ", dither " << int(o.dither);
            }
        }
}

namespace {
double exactSrgbCode(double v, double maxCode) {
    const double clamped = std::isnan(v) ? 0.0 : std::clamp(v, 0.0, 1.0);
    return (clamped <= 0.0031308 ? 12.92 * clamped : 1.055 * std::pow(clamped, 1 / 2.4) - 0.055) *
           maxCode;
}
} // namespace

TEST(EncodeKernels, SrgbCodesAreTheExactCurvesWithinTheStatedError) {
    // Stated: 8-bit codes without dither are exact (the bucket table); the OETF polynomial
    // of the other codes is within 4.4e-4 of an 8-bit code and 0.12 of a 16-bit code, so a
    // 16-bit code differs from the correctly rounded one only within that distance of a
    // rounding boundary, and never by more than 1.
    const Image img = sweep(3);
    for (int bits : {8, 16}) {
        EncodeOptions o;
        o.bits = bits;
        const EncodedImage e = encodeImage(img, o);
        const double maxCode = bits == 8 ? 255 : 65535, bound = bits == 8 ? 4.4e-4 : 0.12;
        for (int x = 0; x < e.width; ++x)
            for (int c = 0; c < 3; ++c) {
                const double v = img.at(x, 0, c);
                const double exact = exactSrgbCode(v, maxCode);
                const double got = bits == 8 ? e.bytes8[std::size_t(3 * x + c)]
                                             : e.bytes16[std::size_t(3 * x + c)];
                const double rounded = std::floor(exact + 0.5);
                if (bits == 8) {
                    EXPECT_EQ(got, rounded) << v;
                }
                if (got != rounded) {
                    EXPECT_LE(std::abs(got - rounded), 1) << v;
                    EXPECT_LE(std::abs(exact - std::floor(exact) - 0.5), bound) << v;
                }
            }
    }
}

TEST(EncodeKernels, EightBitSrgbIsExactAtEveryCodeBoundary) {
    // The code is a step function of v: exact everywhere iff exact on both sides of each
    // of its 255 steps. The floats nearest each step (v with 255 OETF(v) = k - 1/2), four
    // ulps either side, on every target.
    std::vector<float> values;
    for (int k = 1; k <= 255; ++k) {
        const double e = (k - 0.5) / 255;
        const double t = e <= 12.92 * 0.0031308 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4);
        float f = float(t);
        for (int i = 0; i < 4; ++i) f = std::nextafter(f, 0.0f);
        for (int i = 0; i < 9; ++i, f = std::nextafter(f, 2.0f)) values.push_back(f);
    }
    Image img(int(values.size()), 1, 1);
    for (int x = 0; x < img.width(); ++x) img.at(x, 0) = values[std::size_t(x)];
    for (const std::string& target : simdTargets()) {
        const ForceSimdTarget force(target);
        const EncodedImage e = encodeImage(img, {});
        int wrong = 0;
        for (int x = 0; x < img.width(); ++x)
            wrong += e.bytes8[std::size_t(x)] !=
                     std::floor(exactSrgbCode(values[std::size_t(x)], 255) + 0.5);
        EXPECT_EQ(wrong, 0) << target << " of " << values.size();
    }
}

TEST(EncodeKernels, RowsWithMoreChannelsEncodeTheirFirstThree) {
    // DisplayEncoder::encodeRow takes any pixel stride >= 3 (an AOV, a G-buffer row).
    const Image rgb = sweep(3);
    const int w = rgb.width();
    std::vector<float> wide(std::size_t(w) * 6, -7.0f);
    for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c) wide[std::size_t(6 * x + c)] = rgb.at(x, 0, c);
    const DisplayEncoder encoder(EncodeOptions{});
    std::vector<std::uint8_t> a(std::size_t(w) * 3), b(std::size_t(w) * 3);
    encoder.encodeRow(rgb.row(0), w, 3, 0, a.data());
    encoder.encodeRow(wide.data(), w, 6, 0, b.data());
    EXPECT_EQ(a, b);
}
