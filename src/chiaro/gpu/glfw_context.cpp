// GLFW must not include a GL header of its own: epoxy provides GL.
#define GLFW_INCLUDE_NONE
#include "chiaro/gpu/glfw_context.h"

#include "chiaro/core/error.h"

#include <GLFW/glfw3.h>
#include <cstring>
#include <epoxy/gl.h>
#include <fmt/format.h>

namespace chiaro::gpu {

GlfwContext::GlfwContext(int width, int height, const std::string& title, bool visible,
                         bool debug) {
    if (!glfwInit()) {
        const char* why = nullptr;
        glfwGetError(&why);
        throw Error(fmt::format("GLFW: cannot initialise ({}); a window needs a display (X11)",
                                why ? why : "unknown error"));
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, debug ? GLFW_TRUE : GLFW_FALSE);
    glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
    m_window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
    if (!m_window) {
        const char* why = nullptr;
        glfwGetError(&why);
        glfwTerminate();
        throw Error(
            fmt::format("GLFW: no OpenGL 4.5 core window ({})", why ? why : "unknown error"));
    }
    makeCurrent();
    m_info.platform = "glfw";
    m_info.vendor = reinterpret_cast<const char*>(glGetString(GL_VENDOR));
    m_info.renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    m_info.version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    m_info.software = m_info.renderer.find("llvmpipe") != std::string::npos;
    if (debug) m_debug.install();
}

GlfwContext::~GlfwContext() {
    if (m_window) glfwDestroyWindow(m_window);
    glfwTerminate();
}

void GlfwContext::makeCurrent() {
    glfwMakeContextCurrent(m_window);
}

void GlfwContext::swapBuffers() {
    glfwSwapBuffers(m_window);
}

bool GlfwContext::shouldClose() const {
    return glfwWindowShouldClose(m_window);
}

void GlfwContext::check(const char* what) {
    m_debug.check(what);
}

} // namespace chiaro::gpu
