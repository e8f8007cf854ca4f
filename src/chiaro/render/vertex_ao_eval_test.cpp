// The per-vertex harness: its scaling series (one point per torus, a method left out once its
// predicted next time passes the budget) and their plot; unknown methods refused.
#include "chiaro/core/error.h"
#include "chiaro/render/vertex_ao_eval.h"

#include <gtest/gtest.h>

namespace chiaro::render {

TEST(VertexAoEval, ScalingSeriesGrowAndStopAtTheBudget) {
    VertexAoEvalParams p;
    p.samples = 4;
    const auto series = measureScaling({"raytraced", "disks"}, {16, 32, 64}, p, 1e9);
    ASSERT_EQ(series.size(), 2u);
    for (const auto& s : series) {
        ASSERT_EQ(s.points.size(), 3u) << s.name;
        EXPECT_LT(s.points[0].vertices, s.points[1].vertices);
        EXPECT_LT(s.points[1].vertices, s.points[2].vertices);
        for (const auto& pt : s.points) EXPECT_GT(pt.seconds, 0.0);
    }
    // A budget no evaluation can meet: each method keeps its first point only.
    const auto tight = measureScaling({"disks"}, {16, 32, 64}, p, 1e-12);
    EXPECT_EQ(tight[0].points.size(), 1u);
    const Image plot = scalingPlot(series, 640, 400);
    EXPECT_EQ(plot.width(), 640);
    EXPECT_EQ(plot.height(), 400);
    EXPECT_THROW(measureScaling({"hemicubes"}, {16}, p, 1.0), UsageError);
}

} // namespace chiaro::render
