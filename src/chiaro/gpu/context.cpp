#include "chiaro/gpu/context.h"

#include "chiaro/core/error.h"

#include <cstring>
#include <epoxy/egl.h>
#include <epoxy/gl.h>
#include <fmt/format.h>

namespace chiaro::gpu {

namespace {

// Extension entry points are fetched through eglGetProcAddress: calling them through
// epoxy before a display exists aborts (measured on Debian 12's libepoxy).
template <class F>
F eglProc(const char* name) {
    return reinterpret_cast<F>(eglGetProcAddress(name));
}

bool hasExtension(const char* list, const char* name) {
    if (!list) return false;
    const std::size_t n = std::strlen(name);
    for (const char* p = list; (p = std::strstr(p, name)); p += n)
        if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
    return false;
}

struct Display {
    EGLDisplay display = EGL_NO_DISPLAY;
    std::string platform;
};

// Hardware EGL devices (skipping Mesa's software device), each as a display.
std::vector<Display> deviceDisplays() {
    std::vector<Display> out;
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasExtension(clientExtensions, "EGL_EXT_platform_device")) return out;
    auto queryDevices = eglProc<PFNEGLQUERYDEVICESEXTPROC>("eglQueryDevicesEXT");
    auto queryDeviceString = eglProc<PFNEGLQUERYDEVICESTRINGEXTPROC>("eglQueryDeviceStringEXT");
    auto getPlatformDisplay = eglProc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
    if (!queryDevices || !queryDeviceString || !getPlatformDisplay) return out;
    EGLDeviceEXT devices[16];
    EGLint count = 0;
    if (!queryDevices(16, devices, &count)) return out;
    for (EGLint i = 0; i < count; ++i) {
        const char* ext = queryDeviceString(devices[i], EGL_EXTENSIONS);
        if (hasExtension(ext, "EGL_MESA_device_software")) continue;
        EGLDisplay d = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
        if (d != EGL_NO_DISPLAY) out.push_back({d, "device"});
    }
    return out;
}

Display surfacelessDisplay() {
    const char* clientExtensions = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
    if (!hasExtension(clientExtensions, "EGL_MESA_platform_surfaceless")) return {};
    auto getPlatformDisplay = eglProc<PFNEGLGETPLATFORMDISPLAYEXTPROC>("eglGetPlatformDisplayEXT");
    if (!getPlatformDisplay) return {};
    return {getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
            "surfaceless"};
}

// A GL 4.5 core context on `display`, or EGL_NO_CONTEXT.
EGLContext createContext(EGLDisplay display, bool debug) {
    EGLint major = 0, minor = 0;
    if (!eglInitialize(display, &major, &minor)) return EGL_NO_CONTEXT;
    if (!eglBindAPI(EGL_OPENGL_API)) return EGL_NO_CONTEXT;
    const EGLint configAttributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint configs = 0;
    if (!eglChooseConfig(display, configAttributes, &config, 1, &configs) || configs < 1)
        config = nullptr; // EGL_KHR_no_config_context: try without one
    const EGLint contextAttributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                        4,
                                        EGL_CONTEXT_MINOR_VERSION,
                                        5,
                                        EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                        EGL_CONTEXT_OPENGL_DEBUG,
                                        debug ? EGL_TRUE : EGL_FALSE,
                                        EGL_NONE};
    EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, contextAttributes);
    if (context == EGL_NO_CONTEXT) eglTerminate(display);
    return context;
}

const char* glErrorName(GLenum e) {
    switch (e) {
    case GL_INVALID_ENUM:
        return "GL_INVALID_ENUM";
    case GL_INVALID_VALUE:
        return "GL_INVALID_VALUE";
    case GL_INVALID_OPERATION:
        return "GL_INVALID_OPERATION";
    case GL_INVALID_FRAMEBUFFER_OPERATION:
        return "GL_INVALID_FRAMEBUFFER_OPERATION";
    case GL_OUT_OF_MEMORY:
        return "GL_OUT_OF_MEMORY";
    default:
        return "GL error";
    }
}

} // namespace

EglContext::EglContext(const ContextOptions& options) {
    std::vector<Display> candidates;
    if (options.platform != Platform::Surfaceless) candidates = deviceDisplays();
    if (options.platform != Platform::Device) {
        const Display s = surfacelessDisplay();
        if (s.display != EGL_NO_DISPLAY) candidates.push_back(s);
    }
    if (candidates.empty())
        throw Error(options.platform == Platform::Device
                        ? "EGL: no hardware EGL device (EGL_EXT_platform_device) found"
                        : "EGL: no headless display: neither an EGL device nor Mesa's "
                          "surfaceless platform is available (install libegl-mesa0)");
    for (const Display& d : candidates) {
        EGLContext c = createContext(d.display, options.debug);
        if (c == EGL_NO_CONTEXT) continue;
        m_display = d.display;
        m_context = c;
        m_info.platform = d.platform;
        break;
    }
    if (!m_context) throw Error("EGL: no OpenGL 4.5 core context could be created on any display");
    makeCurrent();
    m_info.vendor = reinterpret_cast<const char*>(glGetString(GL_VENDOR));
    m_info.renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    m_info.version = reinterpret_cast<const char*>(glGetString(GL_VERSION));
    m_info.software = m_info.renderer.find("llvmpipe") != std::string::npos ||
                      m_info.renderer.find("softpipe") != std::string::npos;
    if (options.debug) m_debug.install();
}

EglContext::~EglContext() {
    if (m_display) {
        eglMakeCurrent(m_display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
        if (m_context) eglDestroyContext(m_display, m_context);
        eglTerminate(m_display);
    }
}

void EglContext::makeCurrent() {
    if (!eglMakeCurrent(m_display, EGL_NO_SURFACE, EGL_NO_SURFACE, m_context))
        throw Error(fmt::format("EGL: eglMakeCurrent failed (0x{:x})", eglGetError()));
}

void EglContext::check(const char* what) {
    m_debug.check(what);
}

void GlDebugLog::install() {
    glEnable(GL_DEBUG_OUTPUT);
    glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS); // messages arrive in the call that caused them
    glDebugMessageCallback(reinterpret_cast<GLDEBUGPROC>(&GlDebugLog::callback), this);
}

void GlDebugLog::callback(unsigned, unsigned type, unsigned, unsigned severity, int length,
                          const char* message, const void* user) {
    if (severity != GL_DEBUG_SEVERITY_HIGH && type != GL_DEBUG_TYPE_ERROR) return;
    auto* self = static_cast<GlDebugLog*>(const_cast<void*>(user));
    std::lock_guard lock(self->m_mutex);
    self->m_errors.emplace_back(message, length >= 0 ? std::size_t(length) : std::strlen(message));
}

void GlDebugLog::check(const char* what) {
    const GLenum e = glGetError();
    std::vector<std::string> errors;
    {
        std::lock_guard lock(m_mutex);
        errors.swap(m_errors);
    }
    if (e == GL_NO_ERROR && errors.empty()) return;
    std::string text = errors.empty() ? glErrorName(e) : errors.front();
    if (errors.size() > 1) text += fmt::format(" (and {} more)", errors.size() - 1);
    throw Error(fmt::format("OpenGL: {} failed: {}", what, text));
}

} // namespace chiaro::gpu
