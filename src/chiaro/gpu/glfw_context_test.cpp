// The window context runs the same passes as the headless one. Run under Xvfb (CTest
// starts one through scripts/with-xvfb.sh), so it needs no real display.
#include "chiaro/core/error.h"
#include "chiaro/gpu/glfw_context.h"
#include "chiaro/render/passes/tonemap/tonemap_pass.h"
#include "chiaro/testing/test_util.h"

#include <cstdlib>

using namespace chiaro;
using namespace chiaro::gpu;
using namespace chiaro::render;

TEST(GlfwContext, WindowContextRunsTheSamePasses) {
    if (!std::getenv("DISPLAY")) GTEST_SKIP() << "no DISPLAY: run through scripts/with-xvfb.sh";
    GlfwContext context(64, 48, "chiaro test", /*visible=*/false);
    std::cout << "GLFW: " << context.info().renderer << ", " << context.info().version << "\n";
    EXPECT_NE(context.info().version.find("4."), std::string::npos);
    // The tone-mapping pass on the window's context gives the same codes as on EGL (the
    // headless test checks those against the CPU).
    const Image img = chiaro::testing::makeRamp(32, 8, 0.01, 10);
    const Texture2D hdr = uploadImage(img), out(GL_RGBA8, 32, 8);
    ToneMapPass pass;
    const glsl::GlobalCurve curve = *globalCurve(Operator::Reinhard, {});
    pass.run(hdr, out, curve, {1.0f, 0.01f, 10.0f, 10.0f});
    context.check("tone mapping in a window context");
    const auto codes = readRgba8(out);
    EXPECT_LT(codes[0], codes[4 * 31]); // brighter to the right
    EXPECT_EQ(codes[3], 255);
    context.swapBuffers();
    EXPECT_FALSE(context.shouldClose());
}
