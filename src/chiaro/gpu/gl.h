#pragma once
// RAII, move-only OpenGL objects with direct state access (GL 4.5). Each owns one name
// and deletes it on destruction; a moved-from object owns nothing. They need a current
// context for their whole life.
#include <cstddef>
#include <epoxy/gl.h>
#include <string>
#include <utility>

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

class Framebuffer : public GlName<detail::DeleteFramebuffer> {
  public:
    Framebuffer();
};

class Sampler : public GlName<detail::DeleteSampler> {
  public:
    Sampler(GLenum filter, GLenum wrap);
};

} // namespace chiaro::gpu
