#include "chiaro/gpu/gl.h"

namespace chiaro::gpu {

namespace {
GLuint newBuffer() {
    GLuint id = 0;
    glCreateBuffers(1, &id);
    return id;
}
GLuint newTexture() {
    GLuint id = 0;
    glCreateTextures(GL_TEXTURE_2D, 1, &id);
    return id;
}
GLuint newFramebuffer() {
    GLuint id = 0;
    glCreateFramebuffers(1, &id);
    return id;
}
GLuint newSampler() {
    GLuint id = 0;
    glCreateSamplers(1, &id);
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

Texture2D::Texture2D(GLenum internalFormat, int width, int height, int levels)
    : GlName(newTexture()), m_width(width), m_height(height), m_format(internalFormat) {
    glTextureStorage2D(id(), levels, internalFormat, width, height);
    // GL's default minification filter wants mip-maps: without them the texture would be
    // incomplete and read as zero.
    glTextureParameteri(id(), GL_TEXTURE_MIN_FILTER,
                        levels > 1 ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
    glTextureParameteri(id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

Framebuffer::Framebuffer() : GlName(newFramebuffer()) {}

Sampler::Sampler(GLenum filter, GLenum wrap) : GlName(newSampler()) {
    glSamplerParameteri(id(), GL_TEXTURE_MIN_FILTER, GLint(filter));
    glSamplerParameteri(id(), GL_TEXTURE_MAG_FILTER, GLint(filter));
    glSamplerParameteri(id(), GL_TEXTURE_WRAP_S, GLint(wrap));
    glSamplerParameteri(id(), GL_TEXTURE_WRAP_T, GLint(wrap));
}

} // namespace chiaro::gpu
