#include "chiaro/core/fast_math.h"

#include <cmath>
#include <gtest/gtest.h>

using namespace chiaro;

TEST(FastMath, LogIsAccurateOverTheFloatRange) {
    double worst = 0;
    for (double e = -125; e < 127; e += 0.00731) {
        const float x = float(std::exp2(e));
        worst = std::max(worst, std::fabs(double(fastLog(x)) - std::log(double(x))));
    }
    EXPECT_LT(worst, 4e-7 * 90); // absolute; ln x reaches +-88, where one ulp is ~8e-6
    for (float x = 0.5f; x < 2.0f; x += 1e-4f) // near 1, where absolute error matters most
        ASSERT_NEAR(fastLog(x), std::log(double(x)), 4e-7) << x;
}

TEST(FastMath, Exp2AndPowRelativeError) {
    double worst = 0;
    for (double y = -125.9; y < 126.9; y += 0.0137)
        worst = std::max(worst, std::fabs(fastExp2(float(y)) / std::exp2(double(float(y))) - 1));
    EXPECT_LT(worst, 3e-7);
    worst = 0;
    for (float x = 1e-6f; x <= 1.0f; x *= 1.01f)
        worst = std::max(worst, std::fabs(fastPow(x, 1 / 2.4f) / std::pow(double(x), 1 / 2.4) - 1));
    EXPECT_LT(worst, 1e-6);
}
