// Cross-check against pfstools' reference implementation (Debian pfstmo):
//   pfsin X.hdr | pfstmo_reinhard02 | pfsoutpfm out.pfm
// With fixed parameters (key 0.18, Lwhite = max scaled luminance, delta 1e-5) our global
// Reinhard output must match within 1e-3 relative. pfstools weighs luminance
// 0.212656/0.715158/0.072186 (its RGB->XYZ matrix), 1e-4 from Rec.709's rounded weights.
#include "chiaro/io/image_io.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/operators.h"

#include <cmath>
#include <cstdlib>
#include <gtest/gtest.h>

using namespace chiaro;

namespace {
bool havePfstools() {
    return std::system("command -v pfsin >/dev/null 2>&1 && command -v pfstmo_reinhard02 "
                       ">/dev/null 2>&1 && command -v pfsoutpfm >/dev/null 2>&1") == 0;
}
} // namespace

TEST(Pfstmo, ReinhardGlobalMatchesPfstmoReinhard02) {
    const auto input = chiaro::testing::sharedData("hdr/debevec_memorial.hdr");
    CHIARO_SKIP_WITHOUT(input);
    if (!havePfstools()) GTEST_SKIP() << "pfstools/pfstmo not installed: skipped";
    const auto dir = chiaro::testing::tempDir("pfstmo");
    const auto ref = dir / "pfstmo.pfm";
    const std::string cmd = "pfsin '" + input.string() +
                            "' | pfstmo_reinhard02 --key 0.18 | pfsoutpfm '" + ref.string() +
                            "' 2>/dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const Image expected = readImage(ref);
    const Image scene = readImage(input);
    ToneMapSettings s;
    s.stats.delta = 1e-5;
    s.reinhard.key = 0.18;
    s.reinhard.white = ReinhardParams::White::Max;
    const ToneMapResult ours = toneMap(scene, Operator::Reinhard, s);
    ASSERT_EQ(expected.width(), ours.display.width());
    ASSERT_EQ(expected.height(), ours.display.height());
    double worst = 0, sumSq = 0;
    std::size_t n = 0;
    for (int y = 0; y < scene.height(); ++y)
        for (int x = 0; x < scene.width(); ++x)
            for (int c = 0; c < 3; ++c) {
                const double e = expected.at(x, y, c), o = ours.display.at(x, y, c);
                if (e < 1e-4 || e >= 1.0)
                    continue; // relative error is meaningless near 0; 1 is clamped
                const double rel = std::fabs(o - e) / e;
                worst = std::max(worst, rel);
                sumSq += rel * rel, ++n;
            }
    std::cout << "[ pfstmo ] reinhard02 vs chiaro: max rel " << worst << ", rms rel "
              << std::sqrt(sumSq / double(n)) << " over " << n << " values\n";
    EXPECT_LT(worst, 1e-3);
}
