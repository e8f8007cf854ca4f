#pragma once
// RAII, move-only OpenGL objects with direct state access (GL 4.5). Each owns one name
// and deletes it on destruction; a moved-from object owns nothing. They need a current
// context for their whole life.
#include <cstddef>
#include <cstdint>
#include <epoxy/gl.h>
#include <string>
#include <utility>
#include <vector>

namespace chiaro::gpu {

/// Owns a GL name; `Deleter::destroy(GLuint)` frees it.
template <class Deleter>
class GlName {
  public:
    GlName() = default;
    explicit GlName(GLuint id) : m_id(id) {}
    ~GlName() {
        if (m_id) Deleter::destroy(m_id);
    }
    GlName(GlName&& o) noexcept : m_id(std::exchange(o.m_id, 0)) {}
    GlName& operator=(GlName&& o) noexcept {
        if (this != &o) {
            if (m_id) Deleter::destroy(m_id);
            m_id = std::exchange(o.m_id, 0);
        }
        return *this;
    }
    GlName(const GlName&) = delete;
    GlName& operator=(const GlName&) = delete;
    GLuint id() const { return m_id; }
    explicit operator bool() const { return m_id != 0; }

  private:
    GLuint m_id = 0;
};

namespace detail {
struct DeleteBuffer {
    static void destroy(GLuint id) { glDeleteBuffers(1, &id); }
};
struct DeleteTexture {
    static void destroy(GLuint id) { glDeleteTextures(1, &id); }
};
struct DeleteFramebuffer {
    static void destroy(GLuint id) { glDeleteFramebuffers(1, &id); }
};
struct DeleteProgram {
    static void destroy(GLuint id) { glDeleteProgram(id); }
};
struct DeleteQuery {
    static void destroy(GLuint id) { glDeleteQueries(1, &id); }
};
struct DeleteVertexArray {
    static void destroy(GLuint id) { glDeleteVertexArrays(1, &id); }
};
struct DeleteSampler {
    static void destroy(GLuint id) { glDeleteSamplers(1, &id); }
};
} // namespace detail

/// Immutable storage buffer (glNamedBufferStorage).
class Buffer : public GlName<detail::DeleteBuffer> {
  public:
    Buffer() = default;
    /// `bytes` of storage, initialised from `data` if given.
    Buffer(std::size_t bytes, const void* data = nullptr,
           GLbitfield flags = GL_DYNAMIC_STORAGE_BIT);
    std::size_t size() const { return m_size; }
    void upload(const void* data, std::size_t bytes, std::size_t offset = 0);
    void download(void* data, std::size_t bytes, std::size_t offset = 0) const;

  private:
    std::size_t m_size = 0;
};

/// Levels of a full MIP chain for a width × height texture: 1 + floor(log2(max side)).
int fullMipLevels(int width, int height);

/// Bytes per texel of an internal format chiaro allocates (0 for one it does not know).
int texelBytes(GLenum internalFormat);

/// Memory the current context's textures may use, in bytes: the GPU's dedicated memory
/// where the driver says (GL_NVX_gpu_memory_info), else half the memory available (Mesa's
/// llvmpipe keeps textures in system memory, beside its own copies, the passes' scratch
/// textures and the read-backs).
std::uint64_t textureMemoryBudget();

/// 2D texture with immutable storage (glTextureStorage2D).
class Texture2D : public GlName<detail::DeleteTexture> {
  public:
    Texture2D() = default;
    Texture2D(GLenum internalFormat, int width, int height, int levels = 1);
    int width() const { return m_width; }
    int height() const { return m_height; }
    GLenum format() const { return m_format; }

  private:
    int m_width = 0, m_height = 0;
    GLenum m_format = 0;
};

/// 2D array texture with immutable storage: `layers` images of width × height, sampled as
/// sampler2DArray (linear, clamped, MIP-mapped when levels > 1).
class Texture2DArray : public GlName<detail::DeleteTexture> {
  public:
    Texture2DArray() = default;
    Texture2DArray(GLenum internalFormat, int width, int height, int layers, int levels = 1);
    int width() const { return m_width; }
    int height() const { return m_height; }
    int layers() const { return m_layers; }

  private:
    int m_width = 0, m_height = 0, m_layers = 0;
};

/// 3D texture with immutable storage (glTextureStorage3D): width × height × depth texels,
/// sampled as sampler3D (linear, clamped), written by compute shaders as image3D.
class Texture3D : public GlName<detail::DeleteTexture> {
  public:
    Texture3D() = default;
    Texture3D(GLenum internalFormat, int width, int height, int depth);
    int width() const { return m_width; }
    int height() const { return m_height; }
    int depth() const { return m_depth; }
    GLenum format() const { return m_format; }

  private:
    int m_width = 0, m_height = 0, m_depth = 0;
    GLenum m_format = 0;
};

/// Cube map with immutable storage: six square faces in GL's order, `levels` MIP levels.
/// Sample it with GL_TEXTURE_CUBE_MAP_SEAMLESS on (the context enables it), so that
/// filtering blends across face edges; compute shaders write it as a layered imageCube.
class TextureCube : public GlName<detail::DeleteTexture> {
  public:
    TextureCube() = default;
    TextureCube(GLenum internalFormat, int size, int levels = 1);
    int size() const { return m_size; }
    int levels() const { return m_levels; }
    GLenum format() const { return m_format; }

  private:
    int m_size = 0, m_levels = 0;
    GLenum m_format = 0;
};

class Framebuffer : public GlName<detail::DeleteFramebuffer> {
  public:
    Framebuffer();
};

class VertexArray : public GlName<detail::DeleteVertexArray> {
  public:
    VertexArray();
};

/// GPU timers for named passes: a pair of GL_TIMESTAMP queries around each pass (Mesa's
/// llvmpipe returns nonsense for GL_TIME_ELAPSED around its first pass of a frame; the
/// timestamp pair measures the same interval everywhere), in a ring per pass so results
/// are read a few frames later without waiting on the GPU. Timers nest: a pass's stages
/// are timed inside the pass ("ao.estimate" inside "ao"). Move-only: it owns its queries.
class GpuTimers {
  public:
    static constexpr int kLatency = 3; ///< frames between a measurement and its read-back
    struct Entry {
        std::string name;
        double ms = 0; ///< last available time
        int depth = 0; ///< 0 for a pass, 1 for a stage inside it …
    };
    GpuTimers() = default;
    GpuTimers(GpuTimers&& other) noexcept;
    GpuTimers& operator=(GpuTimers&& other) noexcept;
    GpuTimers(const GpuTimers&) = delete;
    GpuTimers& operator=(const GpuTimers&) = delete;
    ~GpuTimers();

    void begin(const std::string& pass);
    void end(); ///< ends the innermost open timer
    /// Ends the frame: collects every result that is available.
    void endFrame();
    /// Every timer in the order it first ran, with its nesting depth.
    std::vector<Entry> entries() const;
    /// Last available time of each top-level pass in ms, in the order the passes first ran.
    std::vector<std::pair<std::string, double>> milliseconds() const;
    /// Waits for every query in flight (reports at exit, tests).
    void finish();

  private:
    struct Pass {
        std::string name;
        int depth = 0;
        GLuint queries[2 * kLatency] = {0, 0, 0, 0, 0, 0}; // begin/end per slot
        bool pending[kLatency] = {false, false, false};
        int next = 0;
        double lastMs = 0;
    };
    std::vector<Pass> m_passes;
    std::vector<int> m_open; // the stack of open timers
    void collect(Pass& p, bool wait);
    void release();
};

/// Times the enclosing scope as one named pass of `timers`.
class ScopedGpuTimer {
  public:
    ScopedGpuTimer(GpuTimers& timers, const std::string& name) : m_timers(timers) {
        m_timers.begin(name);
    }
    ~ScopedGpuTimer() { m_timers.end(); }
    ScopedGpuTimer(const ScopedGpuTimer&) = delete;
    ScopedGpuTimer& operator=(const ScopedGpuTimer&) = delete;

  private:
    GpuTimers& m_timers;
};

/// GL objects (buffers, textures, framebuffers, vertex arrays, samplers, queries, programs)
/// created by this process so far: a statistic for tests that check that a frame allocates
/// nothing, not state anything depends on.
std::uint64_t glObjectsCreated();
namespace detail {
void countGlObjectCreated(); ///< for creators outside gl.cpp (programs)
} // namespace detail

class Sampler : public GlName<detail::DeleteSampler> {
  public:
    Sampler(GLenum filter, GLenum wrap);
};

} // namespace chiaro::gpu
