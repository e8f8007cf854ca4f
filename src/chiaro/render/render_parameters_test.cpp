// The tunables' table against the structs it describes, and Renderer::setTunables: a frame
// after a change in place equals the frame of a renderer built with the changed options.
#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/render/render_parameters.h"
#include "chiaro/scene/builtin_scene.h"
#include "chiaro/scene/camera_path.h"

#include <cmath>
#include <gtest/gtest.h>
#include <set>

using namespace chiaro;
using namespace chiaro::render;

namespace {
/// The largest difference of any 8-bit code of two display images of one size.
int worstDifference(const EncodedImage& a, const EncodedImage& b) {
    int worst = 0;
    for (std::size_t i = 0; i < std::size_t(a.width) * std::size_t(a.height) * 3; ++i)
        worst = std::max(worst, std::abs(int(a.bytes8[i]) - int(b.bytes8[i])));
    return worst;
}
} // namespace

TEST(RenderParameters, DefaultsAreTheStructsAndNamesAreUnique) {
    RenderOptions o;
    o.ssao = SsaoParams{};
    std::set<std::string_view> names, options;
    for (const RenderParameter& p : renderParameters()) {
        EXPECT_TRUE(names.insert(p.name).second) << p.name;
        EXPECT_TRUE(options.insert(p.option).second) << p.option;
        EXPECT_EQ(p.option.substr(0, 2), "--") << p.option;
        EXPECT_LT(p.min, p.max) << p.name;
        EXPECT_FALSE(p.help.empty()) << p.name;
        float* f = p.field(o);
        ASSERT_NE(f, nullptr) << p.name;
        if (!std::isnan(p.defaultValue)) {
            EXPECT_NEAR(*f, p.defaultValue, 1e-6)
                << p.name << ": the table's default is not the struct's";
            EXPECT_GE(p.defaultValue, p.min) << p.name;
            EXPECT_LE(p.defaultValue, p.max) << p.name;
        }
        EXPECT_EQ(&renderParameter(p.name), &p);
    }
    RenderOptions noAo;
    EXPECT_EQ(renderParameter("GTAO thickness").field(noAo), nullptr); // its pass is off
    EXPECT_THROW(renderParameter("no such thing"), Error);
}

TEST(RenderParameters, TunedInPlaceEqualsBuiltWithTheValue) {
    gpu::EglContext context;
    const RenderScene scene = builtinScene();
    RenderOptions o;
    o.width = 96;
    o.height = 54;
    o.ssao = SsaoParams{};
    o.ev100 = 8.0f; // a manual exposure may move (switching to automatic may not)
    Renderer live(scene, o);
    const Camera cam = cameraOnPath(scene, 0.0f, o.width, o.height);
    live.render(cam, 0.0f, true);
    RenderOptions tuned = o;
    *renderParameter("bloom strength").field(tuned) = 0.3f;
    *renderParameter("AO radius").field(tuned) = 0.2f;
    *renderParameter("GTAO thickness").field(tuned) = 0.5f;
    tuned.ev100 = 6.0f;
    ASSERT_TRUE(live.setTunables(tuned));
    EXPECT_EQ(live.options(), tuned);
    live.render(cam, 0.0f, true);
    Renderer fresh(scene, tuned);
    fresh.render(cam, 0.0f, true);
    const EncodedImage a = live.readDisplay(), b = fresh.readDisplay();
    const int worst = worstDifference(a, b);
    EXPECT_EQ(worst, 0) << "a tuned renderer differs from one built with the values";
    EXPECT_NEAR(live.adaptation().ev100, 6.0f, 1e-4f);
    // Anything else needs a new renderer: nothing changes.
    RenderOptions other = tuned;
    other.bloom = false;
    EXPECT_FALSE(live.setTunables(other));
    EXPECT_EQ(live.options(), tuned);
    other = tuned;
    other.ssao->method = SsaoMethod::Hbao;
    EXPECT_FALSE(live.setTunables(other));
    // The key and a switch between manual and automatic exposure change the tone curve,
    // which is built with the renderer: a new renderer, not a tune.
    other = tuned;
    other.adaptationParams.key = 0.3f;
    EXPECT_FALSE(live.setTunables(other));
    other = tuned;
    other.ev100.reset();
    EXPECT_FALSE(live.setTunables(other));
    // A tunable out of its range is refused as the constructor refuses it.
    RenderOptions bad = tuned;
    *renderParameter("bloom strength").field(bad) = 2.0f;
    EXPECT_THROW(live.setTunables(bad), ParameterError);
}

TEST(RenderParameters, ATuneKeepsAStillExposedForItself) {
    // Without adaptation and with automatic exposure each frame is exposed for its
    // log-average (as chiaro tonemap exposes a photograph); a tune must keep that.
    gpu::EglContext context;
    const RenderScene scene = builtinScene();
    RenderOptions o;
    o.width = 96;
    o.height = 54;
    o.adaptation = false;
    Renderer live(scene, o);
    const Camera cam = cameraOnPath(scene, 0.0f, o.width, o.height);
    live.render(cam, 0.0f, true);
    RenderOptions tuned = o;
    *renderParameter("bloom strength").field(tuned) = 0.25f;
    ASSERT_TRUE(live.setTunables(tuned));
    live.render(cam, 0.0f, false);
    Renderer fresh(scene, tuned);
    fresh.render(cam, 0.0f, true);
    EXPECT_NEAR(live.adaptation().adaptedLuminance, fresh.adaptation().adaptedLuminance,
                1e-3f * fresh.adaptation().adaptedLuminance);
    const EncodedImage a = live.readDisplay(), b = fresh.readDisplay();
    const int worst = worstDifference(a, b);
    EXPECT_LE(worst, 1);
    RenderOptions bad = tuned;
    bad.adaptationParams.tauLight = 0.0f;
    EXPECT_THROW(live.setTunables(bad), ParameterError);
}
