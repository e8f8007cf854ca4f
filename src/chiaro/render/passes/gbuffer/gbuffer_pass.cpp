#include "chiaro/render/passes/gbuffer/gbuffer_pass.h"

#include "chiaro/core/error.h"

#include <algorithm>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

namespace chiaro::render {

namespace {
constexpr GLenum kFormats[6] = {
    GL_DEPTH_COMPONENT32F, GL_RG16_SNORM, GL_RGBA16F, GL_RGBA8, GL_RGBA16F, GL_R32F};
/// Attaches the six targets (depth first, then the five colour targets) to `fbo`.
void attach(GLuint fbo, const std::array<GLuint, 6>& textures) {
    glNamedFramebufferTexture(fbo, GL_DEPTH_ATTACHMENT, textures[0], 0);
    for (int i = 1; i < 6; ++i)
        glNamedFramebufferTexture(fbo, GLenum(GL_COLOR_ATTACHMENT0 + i - 1),
                                  textures[std::size_t(i)], 0);
    const GLenum buffers[5] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                               GL_COLOR_ATTACHMENT3, GL_COLOR_ATTACHMENT4};
    glNamedFramebufferDrawBuffers(fbo, 5, buffers);
    if (glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw Error("G-buffer: framebuffer incomplete");
}
} // namespace

GBuffer::GBuffer(int width, int height)
    : depth(kFormats[0], width, height), normal(kFormats[1], width, height),
      baseColor(kFormats[2], width, height), material(kFormats[3], width, height),
      emissive(kFormats[4], width, height), viewDepth(kFormats[5], width, height), m_width(width),
      m_height(height) {
    attach(m_fbo.id(),
           {depth.id(), normal.id(), baseColor.id(), material.id(), emissive.id(), viewDepth.id()});
}

namespace {
/// The G-buffer's program; with the per-vertex buffer only when asked, after checking that
/// the driver has vertex-shader storage buffers (GL 4.3+ may have none).
gpu::Program gbufferProgram(bool vertexAo) {
    if (vertexAo) {
        GLint blocks = 0;
        glGetIntegerv(GL_MAX_VERTEX_SHADER_STORAGE_BLOCKS, &blocks);
        if (blocks < 1)
            throw Error("G-buffer: per-vertex AO needs storage buffers in the vertex shader, "
                        "which this GL driver does not have");
    }
    const std::vector<std::string> defines =
        vertexAo ? std::vector<std::string>{"CHIARO_VERTEX_AO 1"} : std::vector<std::string>{};
    return gpu::Program::graphics(gpu::loadShader("passes/gbuffer/gbuffer.vert", defines),
                                  gpu::loadShader("passes/gbuffer/gbuffer.frag"));
}
} // namespace

GBufferPass::GBufferPass(std::span<const DrawItem> items, bool vertexAo)
    : m_program(gbufferProgram(vertexAo)), m_items(items), m_readsVertexAo(vertexAo) {
    GLint alignment = 256;
    glGetIntegerv(GL_UNIFORM_BUFFER_OFFSET_ALIGNMENT, &alignment);
    const std::size_t a = std::size_t(std::max(alignment, 1));
    m_stride = (sizeof(GBufferDrawBlock) + a - 1) / a * a;
}

GBufferPass::GBufferPass(std::span<const DrawItem> items, bool vertexAo,
                         std::span<const Surfel> surfels)
    : GBufferPass(items, vertexAo) {
    if (!surfels.empty()) m_surfels = std::make_unique<SurfelSplatting>(surfels);
}

GBufferPass::~GBufferPass() = default;

GBufferDrawBlock drawBlock(const DrawItem& item, const glm::mat4& view,
                           const glm::mat4& projection) {
    GBufferDrawBlock b{};
    glsl::GBufferDraw& d = b.draw;
    d.modelView = view * item.model;
    d.projection = projection;
    d.normalToView = glm::mat4(glm::transpose(glm::inverse(glm::mat3(d.modelView))));
    const Material& m = item.material;
    // The alpha of these two carries the transmission and the IOR (negative: a thick body),
    // see gbuffer_params.glsl.
    d.baseColor = glm::vec4(m.baseColor, std::clamp(m.transmission, 0.0f, 1.0f));
    d.emissive = glm::vec4(m.emissive, m.thick ? -m.ior : m.ior);
    d.metallic = m.metallic;
    d.roughness = m.roughness;
    d.specular = m.specular;
    d.normalScale = m.normalScale;
    d.occlusionStrength = m.occlusionStrength;
    d.shadingModel = int(m.shadingModel);
    for (int t = 0; t < kTextureSlots; ++t)
        if (item.textures[t]) d.textureMask |= 1 << t;
    d.vertexAoOffset = -1;
    return b;
}

void GBufferPass::declare(PassBuilder& b) {
    for (std::size_t i = 0; i < 6; ++i)
        m_targets[i] = b.createTexture(kGBufferNames[i], {kFormats[i], Extent::Padded});
    m_vertexAo = m_readsVertexAo ? b.read(kVertexAoResource) : ResourceId{};
    m_attached = {};
}

void GBufferPass::execute(const PassContext& ctx) {
    std::array<GLuint, 6> ids;
    for (std::size_t i = 0; i < 6; ++i) ids[i] = ctx.texture(m_targets[i]).id();
    if (ids != m_attached) { // after each compile: attaching creates nothing
        attach(m_fbo.id(), ids);
        m_attached = ids;
    }
    const gpu::Texture2D& t = ctx.texture(m_targets[5]);
    const gpu::Buffer* vertexAo = m_vertexAo.valid() ? &ctx.buffer(m_vertexAo) : nullptr;
    draw(m_fbo, t.width(), t.height(), m_items, ctx.frame().view, ctx.frame().projection, vertexAo);
    if (m_surfels) {
        const GLuint colours[5] = {ids[1], ids[2], ids[3], ids[4], ids[5]};
        m_surfels->draw(m_fbo.id(), ids[0], colours, t.width(), t.height(), ctx.frame().view,
                        ctx.frame().projection);
    }
}

GBufferView GBufferPass::view(const FrameGraph& g) {
    std::array<const gpu::Texture2D*, kGBufferTargets> t;
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = &g.texture(kGBufferNames[i]);
    return {t[0], t[1], t[2], t[3], t[4], t[5]};
}

GBufferView GBufferPass::view(const PassContext& ctx,
                              const std::array<ResourceId, kGBufferTargets>& reads) {
    std::array<const gpu::Texture2D*, kGBufferTargets> t{};
    for (std::size_t i = 0; i < t.size(); ++i)
        if (reads[i].valid()) t[i] = &ctx.texture(reads[i]);
    return {t[0], t[1], t[2], t[3], t[4], t[5]};
}

void GBufferPass::run(const GBuffer& target, std::span<const DrawItem> items, const glm::mat4& view,
                      const glm::mat4& projection) const {
    draw(target.framebuffer(), target.width(), target.height(), items, view, projection);
}

void GBufferPass::draw(const gpu::Framebuffer& framebuffer, int width, int height,
                       std::span<const DrawItem> items, const glm::mat4& view,
                       const glm::mat4& projection, const gpu::Buffer* vertexAo) const {
    const GLuint fbo = framebuffer.id();
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, width, height);
    const float zero[4] = {0, 0, 0, 0};
    for (int i = 0; i < 5; ++i) glClearNamedFramebufferfv(fbo, GL_COLOR, i, zero);
    const float one = 1.0f;
    glClearNamedFramebufferfv(fbo, GL_DEPTH, 0, &one);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE); // surfaces are two-sided
    // One upload for the frame's blocks, at m_stride apart (the driver's offset alignment).
    const std::size_t slots = m_stride / sizeof(GBufferDrawBlock);
    m_blocks.assign(items.size() * slots, GBufferDrawBlock{});
    for (std::size_t i = 0; i < items.size(); ++i)
        if (items[i].mesh) {
            m_blocks[i * slots] = drawBlock(items[i], view, projection);
            if (vertexAo) m_blocks[i * slots].draw.vertexAoOffset = items[i].firstVertex;
        }
    const std::size_t bytes = m_blocks.size() * sizeof(GBufferDrawBlock);
    if (bytes > m_drawBuffer.size()) m_drawBuffer = gpu::Buffer(bytes);
    if (bytes) m_drawBuffer.upload(m_blocks.data(), bytes);
    glUseProgram(m_program.id());
    if (vertexAo) glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, vertexAo->id());
    for (std::size_t i = 0; i < items.size(); ++i) {
        const DrawItem& item = items[i];
        if (!item.mesh) continue;
        glBindBufferRange(GL_UNIFORM_BUFFER, 0, m_drawBuffer.id(), GLintptr(i * m_stride),
                          GLsizeiptr(sizeof(GBufferDrawBlock)));
        for (int t = 0; t < kTextureSlots; ++t)
            glBindTextureUnit(GLuint(t), item.textures[t] ? item.textures[t]->id() : 0);
        item.mesh->draw();
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

} // namespace chiaro::render
