#include "chiaro/gpu/gl.h"

#include "chiaro/core/memory.h"

#include <algorithm>
#include <atomic>

namespace chiaro::gpu {

namespace {
// Relaxed: a statistic read by tests on the thread that renders.
std::atomic<std::uint64_t> g_created{0};

GLuint newBuffer() {
    GLuint id = 0;
    glCreateBuffers(1, &id);
    g_created.fetch_add(1, std::memory_order_relaxed);
    return id;
}
GLuint newTexture(GLenum target = GL_TEXTURE_2D) {
    GLuint id = 0;
    glCreateTextures(target, 1, &id);
    g_created.fetch_add(1, std::memory_order_relaxed);
    return id;
}
GLuint newFramebuffer() {
    GLuint id = 0;
    glCreateFramebuffers(1, &id);
    g_created.fetch_add(1, std::memory_order_relaxed);
    return id;
}
GLuint newVertexArray() {
    GLuint id = 0;
    glCreateVertexArrays(1, &id);
    g_created.fetch_add(1, std::memory_order_relaxed);
    return id;
}
GLuint newSampler() {
    GLuint id = 0;
    glCreateSamplers(1, &id);
    g_created.fetch_add(1, std::memory_order_relaxed);
    return id;
}
} // namespace

Buffer::Buffer(std::size_t bytes, const void* data, GLbitfield flags)
    : GlName(newBuffer()), m_size(bytes) {
    glNamedBufferStorage(id(), GLsizeiptr(bytes), data, flags);
}

void Buffer::upload(const void* data, std::size_t bytes, std::size_t offset) {
    glNamedBufferSubData(id(), GLintptr(offset), GLsizeiptr(bytes), data);
}

void Buffer::download(void* data, std::size_t bytes, std::size_t offset) const {
    glGetNamedBufferSubData(id(), GLintptr(offset), GLsizeiptr(bytes), data);
}

int fullMipLevels(int width, int height) {
    int levels = 1;
    for (int side = std::max({width, height, 1}); side > 1; side >>= 1) ++levels;
    return levels;
}

int texelBytes(GLenum f) {
    switch (f) {
    case GL_R8:
        return 1;
    case GL_R16F:
    case GL_RG8:
        return 2;
    case GL_RGBA8:
    case GL_SRGB8_ALPHA8:
    case GL_R32F:
    case GL_RG16F:
    case GL_RG16_SNORM:
    case GL_R11F_G11F_B10F:
    case GL_R32UI:
    case GL_DEPTH_COMPONENT32F:
    case GL_DEPTH24_STENCIL8:
        return 4;
    case GL_RGBA16F:
    case GL_RG32F:
        return 8;
    case GL_RGBA32F:
        return 16;
    default:
        return 0;
    }
}

std::uint64_t textureMemoryBudget() {
    if (epoxy_has_gl_extension("GL_NVX_gpu_memory_info")) {
        GLint kb = 0; // GPU_MEMORY_INFO_DEDICATED_VIDMEM_NVX
        glGetIntegerv(0x9047, &kb);
        if (kb > 0) return std::uint64_t(kb) * 1024;
    }
    return availableMemoryBytes() / 2;
}

Texture2D::Texture2D(GLenum internalFormat, int width, int height, int levels)
    : GlName(newTexture()), m_width(width), m_height(height), m_format(internalFormat) {
    glTextureStorage2D(id(), levels, internalFormat, width, height);
    // GL's default minification filter wants mip-maps: without them the texture would be
    // incomplete and read as zero. So would an integer texture with any linear filter, even
    // for texelFetch.
    const bool integer = internalFormat == GL_R32UI || internalFormat == GL_RG32UI ||
                         internalFormat == GL_RGBA32UI || internalFormat == GL_R32I;
    glTextureParameteri(id(), GL_TEXTURE_MIN_FILTER,
                        integer      ? GL_NEAREST
                        : levels > 1 ? GL_LINEAR_MIPMAP_LINEAR
                                     : GL_LINEAR);
    glTextureParameteri(id(), GL_TEXTURE_MAG_FILTER, integer ? GL_NEAREST : GL_LINEAR);
    glTextureParameteri(id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

Texture2DArray::Texture2DArray(GLenum internalFormat, int width, int height, int layers, int levels)
    : GlName(newTexture(GL_TEXTURE_2D_ARRAY)), m_width(width), m_height(height), m_layers(layers) {
    glTextureStorage3D(id(), levels, internalFormat, width, height, layers);
    glTextureParameteri(id(), GL_TEXTURE_MIN_FILTER,
                        levels > 1 ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTextureParameteri(id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

Texture3D::Texture3D(GLenum internalFormat, int width, int height, int depth)
    : GlName(newTexture(GL_TEXTURE_3D)), m_width(width), m_height(height), m_depth(depth),
      m_format(internalFormat) {
    glTextureStorage3D(id(), 1, internalFormat, width, height, depth);
    glTextureParameteri(id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTextureParameteri(id(), GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
}

TextureCube::TextureCube(GLenum internalFormat, int size, int levels)
    : GlName(newTexture(GL_TEXTURE_CUBE_MAP)), m_size(size), m_levels(levels),
      m_format(internalFormat) {
    glTextureStorage2D(id(), levels, internalFormat, size, size);
    glTextureParameteri(id(), GL_TEXTURE_MIN_FILTER,
                        levels > 1 ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTextureParameteri(id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTextureParameteri(id(), GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
}

Framebuffer::Framebuffer() : GlName(newFramebuffer()) {}

VertexArray::VertexArray() : GlName(newVertexArray()) {}

std::uint64_t glObjectsCreated() {
    return g_created.load(std::memory_order_relaxed);
}

namespace detail {
void countGlObjectCreated() {
    g_created.fetch_add(1, std::memory_order_relaxed);
}
} // namespace detail

GpuTimers::GpuTimers(GpuTimers&& other) noexcept
    : m_passes(std::move(other.m_passes)), m_open(std::move(other.m_open)) {
    other.m_passes.clear();
    other.m_open.clear();
}

GpuTimers& GpuTimers::operator=(GpuTimers&& other) noexcept {
    if (this != &other) {
        release();
        m_passes = std::move(other.m_passes);
        m_open = std::move(other.m_open);
        other.m_passes.clear();
        other.m_open.clear();
    }
    return *this;
}

void GpuTimers::begin(const std::string& pass) {
    int index = -1;
    for (std::size_t i = 0; i < m_passes.size(); ++i)
        if (m_passes[i].name == pass) index = int(i);
    if (index < 0) {
        Pass p;
        p.name = pass;
        p.depth = int(m_open.size());
        glCreateQueries(GL_TIMESTAMP, 2 * kLatency, p.queries);
        g_created.fetch_add(2 * kLatency, std::memory_order_relaxed);
        m_passes.push_back(std::move(p));
        index = int(m_passes.size()) - 1;
    }
    Pass& p = m_passes[std::size_t(index)];
    if (p.pending[p.next]) collect(p, true); // the ring is full: oldest must be done
    glQueryCounter(p.queries[2 * p.next], GL_TIMESTAMP);
    m_open.push_back(index);
}

void GpuTimers::end() {
    if (m_open.empty()) return;
    Pass& p = m_passes[std::size_t(m_open.back())];
    m_open.pop_back();
    glQueryCounter(p.queries[2 * p.next + 1], GL_TIMESTAMP);
    p.pending[p.next] = true;
    p.next = (p.next + 1) % kLatency;
}

void GpuTimers::collect(Pass& p, bool wait) {
    for (int k = 1; k <= kLatency; ++k) { // oldest first
        const int i = (p.next + k) % kLatency;
        if (!p.pending[i]) continue;
        GLint available = 0;
        if (!wait) glGetQueryObjectiv(p.queries[2 * i + 1], GL_QUERY_RESULT_AVAILABLE, &available);
        if (!wait && !available) continue;
        GLuint64 t0 = 0, t1 = 0;
        glGetQueryObjectui64v(p.queries[2 * i], GL_QUERY_RESULT, &t0);
        glGetQueryObjectui64v(p.queries[2 * i + 1], GL_QUERY_RESULT, &t1);
        p.lastMs = t1 > t0 ? double(t1 - t0) * 1e-6 : 0.0;
        p.pending[i] = false;
    }
}

void GpuTimers::endFrame() {
    for (Pass& p : m_passes) collect(p, false);
}

void GpuTimers::finish() {
    for (Pass& p : m_passes) collect(p, true);
}

std::vector<GpuTimers::Entry> GpuTimers::entries() const {
    std::vector<Entry> out;
    for (const Pass& p : m_passes) out.push_back({p.name, p.lastMs, p.depth});
    return out;
}

std::vector<std::pair<std::string, double>> GpuTimers::milliseconds() const {
    std::vector<std::pair<std::string, double>> out;
    for (const Pass& p : m_passes)
        if (p.depth == 0) out.emplace_back(p.name, p.lastMs);
    return out;
}

void GpuTimers::release() {
    for (Pass& p : m_passes) glDeleteQueries(2 * kLatency, p.queries);
    m_passes.clear();
    m_open.clear();
}

GpuTimers::~GpuTimers() {
    release();
}

Sampler::Sampler(GLenum filter, GLenum wrap) : GlName(newSampler()) {
    glSamplerParameteri(id(), GL_TEXTURE_MIN_FILTER, GLint(filter));
    glSamplerParameteri(id(), GL_TEXTURE_MAG_FILTER, GLint(filter));
    glSamplerParameteri(id(), GL_TEXTURE_WRAP_S, GLint(wrap));
    glSamplerParameteri(id(), GL_TEXTURE_WRAP_T, GLint(wrap));
}

} // namespace chiaro::gpu
