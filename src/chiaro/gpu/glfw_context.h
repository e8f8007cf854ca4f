#pragma once
// The windowed implementation of gpu::Context, for the viewer: a GLFW window with an
// OpenGL 4.5 core context (GLX on X11). Needs a display; headless work uses EglContext.
#include "chiaro/gpu/context.h"

struct GLFWwindow;

namespace chiaro::gpu {

class GlfwContext final : public Context {
  public:
    /// Throws chiaro::Error when there is no display or no GL 4.5 core context.
    GlfwContext(int width, int height, const std::string& title, bool visible = true,
                bool debug = true);
    ~GlfwContext() override;
    GlfwContext(const GlfwContext&) = delete;
    GlfwContext& operator=(const GlfwContext&) = delete;

    void makeCurrent() override;
    const ContextInfo& info() const override { return m_info; }
    void check(const char* what) override;
    GLFWwindow* window() const { return m_window; }
    void swapBuffers();
    bool shouldClose() const;

  private:
    GLFWwindow* m_window = nullptr;
    ContextInfo m_info;
    GlDebugLog m_debug;
};

} // namespace chiaro::gpu
