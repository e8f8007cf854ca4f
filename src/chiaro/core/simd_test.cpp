#include "chiaro/core/error.h"
#include "chiaro/core/simd.h"

#include <algorithm>
#include <gtest/gtest.h>

using namespace chiaro;

TEST(Simd, ThePortableTargetIsAlwaysThereAndTheBestComesFirst) {
    const std::vector<std::string> targets = simdTargets();
    ASSERT_FALSE(targets.empty());
    EXPECT_EQ(targets.back(), portableSimdTarget()); // the portable one, last (worst)
    EXPECT_TRUE(targets.back() == "SCALAR" || targets.back() == "EMU128") << targets.back();
    EXPECT_EQ(simdTarget(), targets.front());
}

TEST(Simd, ForcingATargetDispatchesToItAndRestoresTheBest) {
    const std::string best = simdTarget();
    for (const std::string& t : simdTargets()) {
        const ForceSimdTarget force(t);
        EXPECT_EQ(simdTarget(), t);
    }
    EXPECT_EQ(simdTarget(), best);
    EXPECT_THROW(ForceSimdTarget("NEON"), UsageError);
}
