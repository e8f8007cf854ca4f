#pragma once
// An OpenGL 4.5 core context without a window. EGL headless: the EGL device platform
// (EGL_EXT_platform_device, what NVIDIA drivers offer) when a hardware device exists, else
// Mesa's surfaceless platform (llvmpipe on CPU machines). Functions are loaded by
// libepoxy. High-severity KHR_debug messages are recorded and turned into exceptions by
// check(), never thrown from inside the driver's callback.
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace chiaro::gpu {

enum class Platform {
    Auto,        ///< a hardware EGL device if there is one, else Mesa surfaceless
    Device,      ///< EGL_EXT_platform_device only (fails without a hardware device)
    Surfaceless, ///< EGL_PLATFORM_SURFACELESS_MESA only
};

struct ContextOptions {
    Platform platform = Platform::Auto;
    bool debug = true; ///< a debug context with KHR_debug messages (tests, debug builds)
};

struct ContextInfo {
    std::string platform; ///< "device" or "surfaceless"
    std::string vendor, renderer, version;
    bool software = false; ///< llvmpipe / softpipe
};

/// The interface the renderer uses; a GLFW window context is a second implementation
/// (for the viewer).
class Context {
  public:
    virtual ~Context() = default;
    virtual void makeCurrent() = 0;
    virtual const ContextInfo& info() const = 0;
    /// Throws chiaro::Error with the recorded high-severity debug messages, if any, and
    /// with glGetError's code if it is set; names `what`.
    virtual void check(const char* what) = 0;
};

/// Collects the current context's KHR_debug messages of high severity (and errors) from
/// the driver's callback, and turns them — or a pending glGetError — into chiaro::Error on
/// check(). Shared by every Context implementation.
class GlDebugLog {
  public:
    /// Enables synchronous debug output on the current context and installs the callback.
    void install();
    void check(const char* what);

  private:
    static void callback(unsigned source, unsigned type, unsigned id, unsigned severity, int length,
                         const char* message, const void* user);
    std::mutex m_mutex;
    std::vector<std::string> m_errors;
};

class EglContext final : public Context {
  public:
    /// Throws chiaro::Error naming what is missing (no EGL display, no GL 4.5 core).
    explicit EglContext(const ContextOptions& options = {});
    ~EglContext() override;
    EglContext(const EglContext&) = delete;
    EglContext& operator=(const EglContext&) = delete;

    void makeCurrent() override;
    const ContextInfo& info() const override { return m_info; }
    void check(const char* what) override;

  private:
    void* m_display = nullptr;
    void* m_context = nullptr;
    ContextInfo m_info;
    GlDebugLog m_debug;
};

} // namespace chiaro::gpu
