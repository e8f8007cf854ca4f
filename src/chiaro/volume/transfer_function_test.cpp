// Transfer functions' tables against their definitions: the extinction interpolated between
// points, its running integral in closed form, the relative form resolved, the gradient
// opacity's factor and Kniss et al.'s triangle widget over (value, |∇v|), and the JSON file's
// one-line refusals.
#include "chiaro/core/error.h"
#include "chiaro/volume/transfer_function.h"

#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace chiaro;

namespace {

float sigmaOf(float alpha, float unit = 1.0f) {
    return -std::log(1.0f - alpha) / unit;
}

TransferFunction ramp() {
    TransferFunction t;
    t.points = {{0.0f, glm::vec3(0.0f), 0.0f}, {10.0f, glm::vec3(1.0f), 0.5f}};
    return t;
}

} // namespace

TEST(TransferFunction, TableInterpolatesExtinctionAndItsIntegralIsExact) {
    TransferFunction t = ramp();
    t.unitDistance = 2.0f; // opacity 0.5 per 2 units
    const std::vector<glm::vec4> table = t.table(11, /*worldPerUnit=*/3.0f);
    ASSERT_EQ(table.size(), 11u);
    const float s1 = sigmaOf(0.5f, 2.0f) * 3.0f; // per world unit at v = 10
    for (int i = 0; i <= 10; ++i) {
        EXPECT_NEAR(table[i].w, s1 * float(i) / 10.0f, 1e-6f) << i;
        EXPECT_NEAR(table[i].x, float(i) / 10.0f, 1e-6f);
    }
    // Σ(v) = ∫ σ dv = s1 v² / 20 (σ linear: the trapezoids are exact); A = ∫ σ a dv with
    // a = v/10: s1 v³ / 300 within the trapezoids' error.
    const std::vector<glm::vec4> sum = TransferFunction::integral(table, 0.0f, 10.0f);
    for (int i = 0; i <= 10; ++i) {
        const float v = float(i);
        EXPECT_NEAR(sum[i].w, s1 * v * v / 20.0f, 1e-5f);
        EXPECT_NEAR(sum[i].x, s1 * v * v * v / 300.0f, 0.02f * s1 * 10.0f);
    }
    EXPECT_FALSE(t.twoDimensional());
    EXPECT_EQ(t.rows(), 1);
}

TEST(TransferFunction, RelativeValuesAndGradientsScaleByTheP1ToP99Span) {
    TransferFunction t = ramp();
    t.points = {{0.0f, glm::vec3(0.0f), 0.0f}, {1.0f, glm::vec3(1.0f), 0.5f}};
    t.relative = true;
    t.gradientOpacity = {{0.0f, 0.0f}, {0.1f, 1.0f}};
    t.widgets = {{.value = 0.5f, .width = 0.2f, .gradientLo = 0.0f, .gradientHi = 0.5f}};
    VolumeStats s;
    s.min = -1000;
    s.max = 3000;
    s.percentiles = {{1, -1000.0f}, {99, 1000.0f}};
    const TransferFunction a = t.resolved(s);
    EXPECT_FALSE(a.relative);
    EXPECT_EQ(a.lo(), -1000.0f);
    EXPECT_EQ(a.hi(), 1000.0f);
    EXPECT_EQ(a.gradientOpacity[1].gradient, 200.0f);
    EXPECT_EQ(a.widgets[0].value, 0.0f);
    EXPECT_EQ(a.widgets[0].width, 400.0f);
    EXPECT_EQ(a.gradientMax(), 1000.0f);
}

TEST(TransferFunction, GradientOpacityScalesEachRowsOpacity) {
    TransferFunction t = ramp();
    t.gradientOpacity = {{10.0f, 0.0f}, {30.0f, 1.0f}}; // 0 below 10, 1 above 30
    ASSERT_TRUE(t.twoDimensional());
    EXPECT_EQ(t.gradientMax(), 30.0f);
    const int n = 11, rows = t.rows();
    const std::vector<glm::vec4> table = t.table(n);
    ASSERT_EQ(table.size(), std::size_t(n * rows));
    for (int r = 0; r < rows; ++r) {
        const float g = 30.0f * float(r) / float(rows - 1);
        const float factor = std::clamp((g - 10.0f) / 20.0f, 0.0f, 1.0f);
        for (int i = 0; i < n; ++i) {
            // The opacity the interpolated σ stands for, times the factor.
            const float alpha = 1.0f - std::exp(-sigmaOf(0.5f) * float(i) / 10.0f);
            EXPECT_NEAR(table[r * n + i].w, sigmaOf(factor * alpha), 1e-5f) << r << " " << i;
        }
    }
    // Row by row integrals: the last row's is the one-dimensional function's.
    const auto one = TransferFunction::integral(ramp().table(n), 0, 10);
    const auto two = TransferFunction::integral(table, 0, 10, rows);
    for (int i = 0; i < n; ++i) {
        EXPECT_NEAR(two[(rows - 1) * n + i].w, one[i].w, 1e-5f);
        EXPECT_EQ(two[i].w, 0.0f);
    }
}

TEST(TransferFunction, TriangleWidgetIsATentWideningWithTheGradient) {
    TransferFunction t;
    t.points = {{-100.0f, glm::vec3(0.5f), 0.0f}, {100.0f, glm::vec3(0.5f), 0.0f}};
    const glm::vec3 red(1, 0, 0);
    t.widgets = {{.value = 0.0f,
                  .width = 80.0f,
                  .gradientLo = 16.0f,
                  .gradientHi = 64.0f,
                  .color = red,
                  .opacity = 0.6f}};
    const int n = 201, rows = t.rows(); // a texel a unit of value
    ASSERT_EQ(rows, kGradientRows);
    const std::vector<glm::vec4> table = t.table(n);
    const auto at = [&](float v, int r) { return table[std::size_t(r) * n + int(v + 100.0f)]; };
    const int top = rows - 1; // |∇v| = 64: the full width, ±40
    EXPECT_NEAR(at(0, top).w, sigmaOf(0.6f), 1e-6f);
    EXPECT_NEAR(at(20, top).w, sigmaOf(0.3f), 1e-6f);
    EXPECT_NEAR(at(-20, top).w, sigmaOf(0.3f), 1e-6f);
    EXPECT_EQ(at(40, top).w, 0.0f);
    EXPECT_EQ(glm::vec3(at(0, top)), red); // only the widget absorbs there: its colour
    // Half way up the gradient (|∇v| = 32, row 31.5 → row 31 at 31.49): about ±20 wide.
    const int mid = 31;
    const float g = 64.0f * float(mid) / float(rows - 1), half = 40.0f * g / 64.0f;
    EXPECT_NEAR(at(10, mid).w, sigmaOf(0.6f * (1.0f - 10.0f / half)), 1e-5f);
    EXPECT_EQ(at(25, mid).w, 0.0f);
    // Below its gradient range: nothing, whatever the value.
    for (int r = 0; r < rows; ++r)
        if (64.0f * float(r) / float(rows - 1) < 16.0f) {
            EXPECT_EQ(at(0, r).w, 0.0f) << r;
        }
    // Where nothing absorbs the albedo is the points'.
    EXPECT_EQ(at(90, top).x, 0.5f);
}

TEST(TransferFunction, JsonFileAndItsOneLineRefusals) {
    const fs::path dir = fs::temp_directory_path() / fmt::format("chiaro-tf-{}", ::getpid());
    fs::create_directories(dir);
    const auto write = [&](const std::string& text) {
        const fs::path p = dir / "tf.json";
        std::ofstream(p) << text;
        return p;
    };
    const std::string points = R"("points": [{"value": 0, "color": [0, 0, 0], "opacity": 0},
                                             {"value": 10, "color": [1, 1, 1], "opacity": 0.5}])";
    const TransferFunction t = readTransferFunction(
        write("{" + points +
              R"(, "gradient opacity": [{"gradient": 0, "scale": 0}, {"gradient": 5, "scale": 1}],
             "widgets": [{"value": 4, "width": 6, "gradient": [1, 8], "color": [1, 0.5, 0],
                          "opacity": 0.25}]})"));
    ASSERT_EQ(t.gradientOpacity.size(), 2u);
    EXPECT_EQ(t.gradientOpacity[1].gradient, 5.0f);
    ASSERT_EQ(t.widgets.size(), 1u);
    EXPECT_EQ(t.widgets[0].gradientHi, 8.0f);
    EXPECT_EQ(t.widgets[0].color, glm::vec3(1, 0.5f, 0));
    EXPECT_EQ(t.gradientMax(), 8.0f);
    EXPECT_EQ(t.lo(), 0.0f);
    EXPECT_EQ(t.hi(), 10.0f);

    for (
        const auto& [extra, problem] : std::vector<std::pair<std::string, std::string>>{
            {R"("gradient opacity": [{"gradient": 5, "scale": 1}, {"gradient": 2, "scale": 0}])",
             "gradient point 1: gradients must ascend"},
            {R"("gradient opacity": [{"gradient": 1, "scale": 2}])",
             "gradient point 0: scale must lie in [0, 1]"},
            {R"("gradient opacity": 3)", "must be an array"},
            {R"("gradient opacity": [{"gradient": 0, "scale": 0.5}])",
             "needs a point at a gradient above 0"},
            {R"("widgets": [{"value": 1, "width": 0, "gradient": [0, 1], "color": [1, 1, 1], "opacity": 0.1}])",
             "widget 0: needs a finite value and a positive width"},
            {R"("widgets": [{"value": 1, "width": 2, "gradient": [3, 1], "color": [1, 1, 1], "opacity": 0.1}])",
             "widget 0: its gradient range must satisfy 0 ≤ lo < hi"},
            {R"("widgets": [{"value": 1, "width": 2, "gradient": 3, "color": [1, 1, 1], "opacity": 0.1}])",
             "a widget's \"gradient\" must be [lo, hi]"},
            {R"("widgets": [{"value": 1, "width": 2, "gradient": [0, 3], "color": [1, 1, 1], "opacity": 1}])",
             "widget 0: opacity must lie in [0, 1)"},
        }) {
        const fs::path p = write("{" + points + ", " + extra + "}");
        try {
            readTransferFunction(p);
            ADD_FAILURE() << extra << " was read";
        } catch (const IoError& e) {
            EXPECT_EQ(e.path(), p.string());
            EXPECT_NE(e.problem().find(problem), std::string::npos) << e.problem();
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
        }
    }
    fs::remove_all(dir);
}
