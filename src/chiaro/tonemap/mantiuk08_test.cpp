// Mantiuk 2008 display-adaptive tone mapping: the display model, the vision model's closed
// forms, the curve's properties, and pfstools' implementation (pfstmo_mantiuk08) as the
// reference.
#include "chiaro/core/error.h"
#include "chiaro/io/image_io.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/mantiuk08.h"
#include "chiaro/tonemap/operators.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <numbers>

using namespace chiaro;

TEST(Mantiuk08, DisplayModelPresetsAndSpecs) {
    const DisplayModel lcd = DisplayModel::parse("lcd");
    EXPECT_DOUBLE_EQ(lcd.peak, 200);
    // Ld(0) = black + k / pi E_amb; Ld(1) = peak + k / pi E_amb.
    EXPECT_NEAR(lcd.luminance(0), 0.8 + 0.01 * 60 / std::numbers::pi, 1e-12);
    EXPECT_NEAR(lcd.luminance(1), 200 + 0.01 * 60 / std::numbers::pi, 1e-12);
    EXPECT_NEAR(lcd.luminance(0.5), std::pow(0.5, 2.2) * 199.2 + lcd.offset(), 1e-12);
    const DisplayModel m = DisplayModel::parse("g=2.4:l=1000:b=0.05:k=0.02:a=5");
    EXPECT_DOUBLE_EQ(m.gamma, 2.4);
    EXPECT_DOUBLE_EQ(m.ambientLux, 5);
    EXPECT_EQ(DisplayModel::parse(m.describe()).describe(), m.describe());
    EXPECT_DOUBLE_EQ(DisplayModel::parse("l=500").black, 0.8); // the rest from lcd
    EXPECT_THROW(DisplayModel::parse("oled"), UsageError);
    EXPECT_THROW(DisplayModel::parse("g=2.2:q=1"), UsageError);
    EXPECT_THROW(DisplayModel::parse("g=abc"), UsageError);
    EXPECT_THROW(DisplayModel::parse("l=0.5:b=0.8").validate(), ParameterError);
    EXPECT_THROW(DisplayModel::parse("b=0:a=0").validate(), ParameterError);
}

TEST(Mantiuk08, TransducerGivesOneJndAtTheDetectionThreshold) {
    // At the threshold contrast W = 1/S (SC = 1) the transducer's fit gives one JND:
    // 3.291 (2^(1/3) - 1) / (0.2599 4.433^0.8) = 1.000 (the fit's normalisation).
    for (double S : {5.0, 50.0, 300.0}) {
        const double Gt = std::log10(1 + 1 / S);
        EXPECT_NEAR(contrastTransducer(Gt, S), 1.0, 2e-3) << S;
        EXPECT_DOUBLE_EQ(contrastTransducer(-Gt, S), -contrastTransducer(Gt, S));
        EXPECT_LT(contrastTransducer(Gt, S), contrastTransducer(2 * Gt, S));
    }
    EXPECT_EQ(contrastTransducer(0, 100), 0);
}

TEST(Mantiuk08, CsfPeaksAtMidFrequenciesAndGrowsWithLuminance) {
    double best = 0, bestRho = 0;
    for (double rho = 0.25; rho < 32; rho *= 1.1)
        if (dalyCsf(rho, 100) > best) best = dalyCsf(rho, 100), bestRho = rho;
    EXPECT_GT(bestRho, 1.5);
    EXPECT_LT(bestRho, 6);
    EXPECT_GT(best, 100); // Daly's P = 250 scaling: peak thresholds below 1%
    EXPECT_LT(best, 400);
    double prev = 0;
    for (double La : {0.01, 0.1, 1.0, 10.0, 100.0, 1000.0}) {
        EXPECT_GT(dalyCsf(4, La), prev) << La;
        prev = dalyCsf(4, La);
    }
    EXPECT_EQ(dalyCsf(0, 100), 0);
}

// (Against pfstmo's own filter: Mantiuk08.SequenceCurvesMatchPfstmosTemporalFilter.)
TEST(Mantiuk08, TemporalFilterPassesConstantsAndSettlesAStepAtHalfAHertz) {
    // The filter's DC gain is 1: a constant curve passes unchanged, at any frame rate.
    const DisplayModel dm = DisplayModel::parse("lcd");
    Mantiuk08Curve c;
    for (std::size_t i = 0; i < c.y.size(); ++i)
        c.y[i] = std::log10(dm.luminance(0)) + 0.01 * double(i);
    for (double fps : {25.0, 60.0, 7.0}) {
        Mantiuk08TemporalFilter f(fps, dm);
        for (int frame = 0; frame < 5; ++frame) {
            const Mantiuk08Curve out = f.filter(c);
            for (std::size_t i = 0; i < c.y.size(); ++i)
                ASSERT_NEAR(out.y[i], std::min(c.y[i], std::log10(dm.luminance(1))), 1e-9);
        }
    }
    // A step from curve A to B: the response rises smoothly (no overshoot beyond a few %),
    // half way after about 0.5-1 s at 25 fps (cut-off 0.5 Hz).
    Mantiuk08TemporalFilter f(25, dm);
    Mantiuk08Curve a, b;
    a.y.fill(0.5), b.y.fill(1.5);
    f.filter(a);
    int half = -1;
    double peak = 0;
    for (int frame = 1; frame < 150; ++frame) {
        const double v = f.filter(b).y[0];
        peak = std::max(peak, v);
        if (half < 0 && v >= 1.0) half = frame;
    }
    EXPECT_GE(half, 12);
    EXPECT_LE(half, 30);
    EXPECT_LT(peak, 1.5 + 0.1);
}

namespace {

/// A scene of `decades` of luminance: a horizontal log ramp with a fine texture, cd/m².
Image rampScene(int W, int H, double lo, double decades, double texture) {
    Image img(W, H, 3);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const double t = double(x) / (W - 1);
            const double tex = texture * (((x / 3 + y / 3) % 2) ? 1 : -1);
            const float L = float(lo * std::pow(10.0, decades * t + tex));
            for (int c = 0; c < 3; ++c) img.at(x, y, c) = L;
        }
    return img;
}

Mantiuk08Curve curveOf(const Image& scene, const Mantiuk08Params& p) {
    return mantiuk08Curve(contrastHistogram(scene, p.nitsPerUnit, p.pixelsPerDegree), p);
}

int nodeAt(double log10L) {
    return int(std::lround((log10L - ContrastHistogram::kLowest) / ContrastHistogram::kStep));
}

} // namespace

TEST(Mantiuk08, CurveIsMonotoneWithinTheDisplayAndSpendsItsRangeOnAnHdrScene) {
    Mantiuk08Params p;
    p.nitsPerUnit = 1;
    const Image scene = rampScene(256, 64, 0.01, 6, 0.05); // 0.01 ... 1e4 cd/m²
    const Mantiuk08Curve c = curveOf(scene, p);
    EXPECT_TRUE(c.converged);
    const double yMin = std::log10(p.display.luminance(0)),
                 yMax = std::log10(p.display.luminance(1));
    for (std::size_t i = 0; i < c.y.size(); ++i) {
        EXPECT_GE(c.y[i], yMin - 1e-9) << i;
        EXPECT_LE(c.y[i], yMax + 1e-9) << i;
        if (i > 0) {
            EXPECT_GE(c.y[i], c.y[i - 1] - 1e-12) << i;
        }
    }
    // Six decades into 2.3: the whole display range is used, the top at the peak.
    EXPECT_NEAR(c.y[std::size_t(nodeAt(4.2))] - c.y[std::size_t(nodeAt(-2.2))], yMax - yMin, 0.02);
    EXPECT_NEAR(c.y[std::size_t(nodeAt(4.2))], yMax, 1e-9);
}

TEST(Mantiuk08, ALowRangeSceneKeepsItsContrastAndEnhancementExaggeratesIt) {
    // 0.8 decades on a display of 2.3: nothing needs compressing. Judged at its own
    // luminance (scene adaptation auto) the curve reproduces the scene's contrast where the
    // display's luminance is close to the scene's; at pfstmo's 1000 cd/m² the scene's
    // contrasts weigh more JNDs than the dimmer display's, which it then expands.
    Mantiuk08Params p;
    p.nitsPerUnit = 1;
    p.sceneAdaptation.reset();
    const Image scene = rampScene(256, 64, 10, 1, 0.02);
    auto span = [&](const Mantiuk08Params& q) {
        const Mantiuk08Curve c = curveOf(scene, q);
        return c.y[std::size_t(nodeAt(1.9))] - c.y[std::size_t(nodeAt(1.1))];
    };
    const double own = span(p); // measured 0.71
    EXPECT_NEAR(own, 0.8, 0.8 * 0.15);
    p.sceneAdaptation = 1000;
    EXPECT_GT(span(p), 1.5 * own); // measured 1.47
    p.sceneAdaptation.reset();
    p.contrastEnhancement = 1.5;
    EXPECT_GT(span(p), 1.4 * own); // measured 1.46
}

TEST(Mantiuk08, FlatBlackAndTinyImagesMapWithoutFailing) {
    Mantiuk08Params p;
    for (auto [w, h] : {std::pair{1, 1}, {1, 9}, {9, 1}, {3, 2}}) {
        Image flat(w, h, 3);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 3; ++c) flat.at(x, y, c) = 0.3f;
        Mantiuk08Report rep;
        const Image out = mantiuk08(flat, p, 1, 1, &rep);
        ASSERT_EQ(out.width(), w);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                EXPECT_GE(out.at(x, y, 0), 0.0f);
                EXPECT_LE(out.at(x, y, 0), 1.0f);
                EXPECT_TRUE(std::isfinite(out.at(x, y, 0)));
            }
    }
    const Image black(16, 16, 3);
    const Image out = mantiuk08(black, p);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(out.at(5, 5, c), 0.0f);
}

TEST(Mantiuk08, OutputIsTheDisplaysLinearValueOfTheCurve) {
    // A grey pixel's output v satisfies Ld(v) = the curve at its luminance: the display
    // model inverted, (Ld - Ld(0)) / (Lpeak - Lblack), with gamma left to the file.
    Mantiuk08Params p;
    p.nitsPerUnit = 1;
    const Image scene = rampScene(256, 64, 0.1, 4, 0.05);
    Mantiuk08Report rep;
    const Image out = mantiuk08(scene, p, 1, 1, &rep);
    for (int x : {10, 100, 200}) {
        const double L = scene.at(x, 0, 0);
        const double Ld = std::pow(10.0, rep.curve.displayLuminance(std::log10(L)));
        const double v = (Ld - p.display.offset()) / (p.display.peak - p.display.black);
        EXPECT_NEAR(out.at(x, 0, 0), std::clamp(v, 0.0, 1.0), 2e-4 + 1e-3 * v) << x;
    }
}

namespace {
bool havePfstmoMantiuk08() {
    return std::system("command -v pfsin >/dev/null 2>&1 && command -v pfstmo_mantiuk08 "
                       ">/dev/null 2>&1") == 0;
}

/// pfstmo's --output-tone-curve: rows "frame,log10 L,log10 Ld,pixel".
std::vector<std::array<double, 3>> readPfstmoCurve(const std::filesystem::path& p) {
    std::vector<std::array<double, 3>> rows;
    FILE* f = std::fopen(p.c_str(), "r");
    if (!f) return rows;
    double frame, x, y, v;
    while (std::fscanf(f, "%lf,%lf,%lf,%lf", &frame, &x, &y, &v) == 4)
        rows.push_back({frame, x, y});
    std::fclose(f);
    return rows;
}

/// log10 of the image's positive luminance range (times scale).
std::pair<double, double> logRange(const Image& img, double scale = 1) {
    double lo = 1e30, hi = 0;
    for (int y = 0; y < img.height(); ++y)
        for (int x = 0; x < img.width(); ++x) {
            const double L = luminanceOf(img.row(y) + std::size_t(x) * img.channels()) * scale;
            if (L > 0) lo = std::min(lo, L), hi = std::max(hi, L);
        }
    return {std::log10(lo), std::log10(hi)};
}
} // namespace

// The reference: pfsin F | pfstmo_mantiuk08 --output-tone-curve (pfstools 2.2, default
// display lcd, 30 ppd, scene adaptation 1000 cd/m²). Its input is cd/m²: nitsPerUnit 1.
// Compared at the curve's nodes inside the image's luminance range, in log10 display
// luminance. Measured: memorial max 1e-4, Desk 0.0034, Blender interior 0.047.
TEST(Mantiuk08, CurveMatchesPfstmoMantiuk08OnTheSharedImages) {
    if (!havePfstmoMantiuk08()) GTEST_SKIP() << "pfstmo_mantiuk08 not installed: skipped";
    int compared = 0;
    for (const char* name :
         {"hdr/debevec_memorial.hdr", "hdr/openexr_Desk.exr", "hdr/blender_interior.exr"}) {
        const auto input = chiaro::testing::sharedData(name);
        if (!std::filesystem::exists(input)) continue;
        const auto dir = chiaro::testing::tempDir("mantiuk08_pfstmo");
        const auto csv = dir / "tc.csv";
        const std::string cmd = "pfsin '" + input.string() +
                                "' 2>/dev/null | pfstmo_mantiuk08 --quiet --output-tone-curve '" +
                                csv.string() + "' >/dev/null 2>&1";
        ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
        const auto ref = readPfstmoCurve(csv);
        ASSERT_EQ(ref.size(), std::size_t(ContrastHistogram::kNodes)) << name;
        Image scene = readImage(input);
        sanitize(scene);
        Mantiuk08Params p;
        p.nitsPerUnit = 1;
        const Mantiuk08Curve c = curveOf(scene, p);
        const auto [lo, hi] = logRange(scene);
        std::vector<double> diff;
        for (std::size_t i = 0; i < ref.size(); ++i)
            if (ref[i][1] >= lo && ref[i][1] <= hi) diff.push_back(std::fabs(c.y[i] - ref[i][2]));
        ASSERT_GT(diff.size(), 20u) << name;
        std::sort(diff.begin(), diff.end());
        const double median = diff[diff.size() / 2], worst = diff.back();
        std::cout << "[ pfstmo ] mantiuk08 vs chiaro on " << name << ": log10 Ld median " << median
                  << ", max " << worst << " over " << diff.size() << " nodes\n";
        EXPECT_LE(median, 0.05) << name;
        EXPECT_LE(worst, 0.15) << name;
        ++compared;
    }
    if (compared == 0) GTEST_SKIP() << "no shared HDR images: skipped";
}

// A sequence: three frames (the memorial at 1, 1/8 and 8 times) through pfstmo's temporal
// filter (25 fps, always on) and chiaro's; the curves of every frame agree.
TEST(Mantiuk08, SequenceCurvesMatchPfstmosTemporalFilter) {
    if (!havePfstmoMantiuk08()) GTEST_SKIP() << "pfstmo_mantiuk08 not installed: skipped";
    const auto input = chiaro::testing::sharedData("hdr/debevec_memorial.hdr");
    CHIARO_SKIP_WITHOUT(input);
    const auto dir = chiaro::testing::tempDir("mantiuk08_sequence");
    const Image base = readImage(input);
    std::string files;
    std::vector<Image> frames;
    for (float k : {1.0f, 0.125f, 8.0f}) {
        Image f = base.clone();
        for (int y = 0; y < f.height(); ++y)
            for (int x = 0; x < f.width() * f.channels(); ++x) f.row(y)[x] *= k;
        const auto path = dir / ("frame" + std::to_string(frames.size()) + ".pfm");
        writeImage(path, f);
        files += " '" + path.string() + "'";
        frames.push_back(std::move(f));
    }
    const auto csv = dir / "tc.csv";
    const std::string cmd = "pfsin" + files + " 2>/dev/null | pfstmo_mantiuk08 --quiet --fps 25 " +
                            "--output-tone-curve '" + csv.string() + "' >/dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const auto ref = readPfstmoCurve(csv);
    ASSERT_EQ(ref.size(), 3u * ContrastHistogram::kNodes);
    Mantiuk08Params p;
    p.nitsPerUnit = 1;
    Mantiuk08TemporalFilter filter(25, p.display);
    double worst = 0;
    for (std::size_t f = 0; f < frames.size(); ++f) {
        Image scene = frames[f].clone();
        sanitize(scene);
        const Mantiuk08Curve c = filter.filter(curveOf(scene, p));
        const auto [lo, hi] = logRange(scene);
        for (std::size_t i = 0; i < c.y.size(); ++i) {
            const auto& r = ref[f * ContrastHistogram::kNodes + i];
            if (r[1] >= lo && r[1] <= hi) worst = std::max(worst, std::fabs(c.y[i] - r[2]));
        }
    }
    std::cout << "[ pfstmo ] mantiuk08 sequence vs chiaro: max log10 Ld difference " << worst
              << "\n";
    EXPECT_LE(worst, 0.02);
}
