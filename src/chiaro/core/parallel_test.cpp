#include "chiaro/core/parallel.h"

#include <cmath>
#include <gtest/gtest.h>
#include <tbb/global_control.h>

using namespace chiaro;

namespace {
double sumOfLogs(int rows) {
    return deterministicReduceRows(
        rows, 0.0,
        [](int y0, int y1) {
            double s = 0;
            for (int y = y0; y < y1; ++y) s += std::log(1.0 + y * 1e-3) * 1e-7;
            return s;
        },
        [](double a, double b) { return a + b; });
}
} // namespace

TEST(Parallel, ReductionIsBitIdenticalForAnyThreadCount) {
    double one, two;
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
        one = sumOfLogs(100003);
    }
    {
        tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
        two = sumOfLogs(100003);
    }
    EXPECT_EQ(one, two);
}

TEST(Parallel, RowsCoverEverythingOnce) {
    std::vector<int> hits(1000, 0);
    parallelRows(1000, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) ++hits[std::size_t(y)];
    });
    for (int h : hits) EXPECT_EQ(h, 1);
}
