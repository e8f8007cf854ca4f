#include "chiaro/render/prt_render.h"

#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/transfer.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>

namespace chiaro::glsl {
#include "common/sh.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

namespace {

constexpr float kInvPi = 0.318309886f;

void checkBake(std::size_t vertices, std::span<const float> transfer, int order) {
    if (order != 3 && order != 4)
        throw Error(fmt::format("PRT: the order must be 3 or 4 (got {})", order));
    if (transfer.size() != vertices * std::size_t(order * order))
        throw Error(fmt::format("PRT: {} transfer values for {} vertices of order {}",
                                transfer.size(), vertices, order));
}

/// A vertex as the pass reads it: position, then T0..T15 (zeros past the bake's order).
struct Vertex {
    float p[3];
    float t[16];
};

} // namespace

std::vector<glm::vec3> prtVertexRadiance(std::span<const float> transfer, int order,
                                         std::span<const glm::vec3> light, glm::vec3 albedo) {
    const std::size_t n = std::size_t(order * order);
    if ((order != 3 && order != 4) || light.size() != n || transfer.size() % n)
        throw Error("prtVertexRadiance: the coefficients do not match the order");
    glm::vec4 l[16] = {};
    for (std::size_t i = 0; i < n; ++i) l[i] = glm::vec4(light[i], 0.0f);
    std::vector<glm::vec3> out(transfer.size() / n);
    for (std::size_t v = 0; v < out.size(); ++v) {
        float t[16] = {};
        std::copy_n(transfer.data() + v * n, n, t);
        const glm::vec3 e = glsl::prtIrradiance(
            l, glm::vec4(t[0], t[1], t[2], t[3]), glm::vec4(t[4], t[5], t[6], t[7]),
            glm::vec4(t[8], t[9], t[10], t[11]), glm::vec4(t[12], t[13], t[14], t[15]));
        out[v] = albedo * kInvPi * glm::max(e, glm::vec3(0.0f));
    }
    return out;
}

PrtRenderer::PrtRenderer(const Mesh& mesh, std::span<const float> transfer, int order)
    : m_order(order), m_indexCount(mesh.triangleCount() * 3), m_bounds(mesh.bounds()) {
    checkBake(mesh.vertexCount(), transfer, order);
    if (mesh.triangleCount() == 0) throw Error("PRT: the mesh has no triangles");
    const std::size_t n = std::size_t(order * order);
    std::vector<Vertex> v(mesh.vertexCount(), Vertex{});
    for (std::size_t i = 0; i < v.size(); ++i) {
        for (int c = 0; c < 3; ++c) v[i].p[c] = mesh.positions[i][c];
        std::copy_n(transfer.data() + i * n, n, v[i].t);
    }
    m_vertices = gpu::Buffer(v.size() * sizeof(Vertex), v.data(), 0);
    m_indices = gpu::Buffer(mesh.triangleCount() * sizeof(glm::uvec3), mesh.triangles.data(), 0);
    const GLuint vao = m_vao.id();
    glVertexArrayVertexBuffer(vao, 0, m_vertices.id(), 0, sizeof(Vertex));
    glVertexArrayElementBuffer(vao, m_indices.id());
    glEnableVertexArrayAttrib(vao, 0);
    glVertexArrayAttribFormat(vao, 0, 3, GL_FLOAT, GL_FALSE, offsetof(Vertex, p));
    glVertexArrayAttribBinding(vao, 0, 0);
    for (GLuint a = 1; a <= 4; ++a) {
        glEnableVertexArrayAttrib(vao, a);
        glVertexArrayAttribFormat(vao, a, 4, GL_FLOAT, GL_FALSE,
                                  GLuint(offsetof(Vertex, t) + (a - 1) * 4 * sizeof(float)));
        glVertexArrayAttribBinding(vao, a, 0);
    }
    m_program = gpu::Program::graphics(gpu::loadShader("passes/prt/prt.vert"),
                                       gpu::loadShader("passes/prt/prt.frag"));
}

PrtRenderer::PrtRenderer(const Mesh& mesh, const PrtMaps& maps)
    : m_order(maps.order), m_indexCount(mesh.triangleCount() * 3), m_bounds(mesh.bounds()) {
    if (m_order != 3 && m_order != 4)
        throw Error(fmt::format("PRT: the order must be 3 or 4 (got {})", m_order));
    const std::size_t n = std::size_t(m_order * m_order);
    if (maps.maps.size() != n) throw Error("PRT: the maps do not match the order");
    if (!mesh.hasUvs()) throw Error("PRT maps need the mesh's UVs");
    if (mesh.triangleCount() == 0) throw Error("PRT: the mesh has no triangles");
    const int W = maps.maps[0].width(), H = maps.maps[0].height();
    for (const Image& m : maps.maps)
        if (m.width() != W || m.height() != H || m.channels() != 1)
            throw Error("PRT: the maps differ in size");
    struct MapVertex {
        float p[3], uv[2];
    };
    std::vector<MapVertex> v(mesh.vertexCount());
    for (std::size_t i = 0; i < v.size(); ++i)
        v[i] = {{mesh.positions[i].x, mesh.positions[i].y, mesh.positions[i].z},
                {mesh.uvs[i].x, mesh.uvs[i].y}};
    m_vertices = gpu::Buffer(v.size() * sizeof(MapVertex), v.data(), 0);
    m_indices = gpu::Buffer(mesh.triangleCount() * sizeof(glm::uvec3), mesh.triangles.data(), 0);
    const GLuint vao = m_vao.id();
    glVertexArrayVertexBuffer(vao, 0, m_vertices.id(), 0, sizeof(MapVertex));
    glVertexArrayElementBuffer(vao, m_indices.id());
    const GLuint offsets[2] = {offsetof(MapVertex, p), offsetof(MapVertex, uv)};
    const GLint sizes[2] = {3, 2};
    for (GLuint a = 0; a < 2; ++a) {
        glEnableVertexArrayAttrib(vao, a);
        glVertexArrayAttribFormat(vao, a, sizes[a], GL_FLOAT, GL_FALSE, offsets[a]);
        glVertexArrayAttribBinding(vao, a, 0);
    }
    // Four RGBA layers hold T0..T15 (zeros past the order), row 0 the maps' top (v = 1).
    m_maps = gpu::Texture2DArray(GL_RGBA32F, W, H, 4, gpu::fullMipLevels(W, H));
    std::vector<float> layer(std::size_t(W) * std::size_t(H) * 4);
    for (int l = 0; l < 4; ++l) {
        for (std::size_t t = 0; t < std::size_t(W) * std::size_t(H); ++t)
            for (int c = 0; c < 4; ++c) {
                const std::size_t k = std::size_t(4 * l + c);
                layer[4 * t + std::size_t(c)] = k < n ? maps.maps[k].data()[t] : 0.0f;
            }
        glTextureSubImage3D(m_maps.id(), 0, 0, 0, l, W, H, 1, GL_RGBA, GL_FLOAT, layer.data());
    }
    glGenerateTextureMipmap(m_maps.id());
    // Past level 2 a texel averages more than the default padding (4 texels) holds, and the
    // zeros beyond the islands would darken their edges when the mesh is seen small.
    glTextureParameteri(m_maps.id(), GL_TEXTURE_MAX_LEVEL, 2);
    m_program = gpu::Program::graphics(gpu::loadShader("passes/prt/prt_map.vert"),
                                       gpu::loadShader("passes/prt/prt_map.frag"));
}

Image PrtRenderer::render(const Camera& camera, std::span<const glm::vec3> light, glm::vec3 albedo,
                          int supersample) const {
    const std::size_t n = std::size_t(m_order * m_order);
    if (light.size() != n)
        throw Error(fmt::format("PRT: {} light coefficients for order {}", light.size(), m_order));
    if (supersample < 1 || supersample > 4) throw Error("PRT: supersample must be 1..4");
    const int W = camera.width * supersample, H = camera.height * supersample;
    const gpu::Texture2D colour(GL_RGBA32F, W, H), depth(GL_DEPTH_COMPONENT32F, W, H);
    const gpu::Framebuffer fbo;
    glNamedFramebufferTexture(fbo.id(), GL_COLOR_ATTACHMENT0, colour.id(), 0);
    glNamedFramebufferTexture(fbo.id(), GL_DEPTH_ATTACHMENT, depth.id(), 0);
    // The depth range around the mesh's bounding sphere, as tight as the eye allows.
    const float distance = glm::length(camera.eye - m_bounds.centre()),
                radius = std::max(m_bounds.radius(), 1e-6f);
    const float zFar = distance + 1.01f * radius,
                zNear = std::max(zFar * 1e-4f, distance - 1.01f * radius);
    const glm::mat4 viewProjection = camera.projection(zNear, zFar) * camera.view();
    glm::vec4 l[16] = {};
    for (std::size_t i = 0; i < n; ++i) l[i] = glm::vec4(light[i], 0.0f);

    glBindFramebuffer(GL_FRAMEBUFFER, fbo.id());
    glViewport(0, 0, W, H);
    const float zero[4] = {0, 0, 0, 0}, one = 1.0f;
    glClearNamedFramebufferfv(fbo.id(), GL_COLOR, 0, zero);
    glClearNamedFramebufferfv(fbo.id(), GL_DEPTH, 0, &one);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE); // the bake's back faces are lit by their own (zero) transfer
    glUseProgram(m_program.id());
    glProgramUniformMatrix4fv(m_program.id(), 0, 1, GL_FALSE, &viewProjection[0][0]);
    const glm::vec3 reflectance = albedo * kInvPi;
    glProgramUniform3fv(m_program.id(), 1, 1, &reflectance[0]);
    glProgramUniform4fv(m_program.id(), 2, 16, &l[0][0]);
    if (m_maps) glBindTextureUnit(0, m_maps.id());
    glBindVertexArray(m_vao.id());
    glDrawElements(GL_TRIANGLES, GLsizei(m_indexCount), GL_UNSIGNED_INT, nullptr);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);

    // Box-filter the sub-pixels down, rows flipped to top first.
    const std::vector<float> texels = gpu::readFloats(colour, GL_RGBA, 4);
    Image out(camera.width, camera.height, 4);
    const float w = 1.0f / float(supersample * supersample);
    for (int y = 0; y < camera.height; ++y)
        for (int x = 0; x < camera.width; ++x) {
            glm::vec4 sum(0.0f);
            for (int sy = 0; sy < supersample; ++sy)
                for (int sx = 0; sx < supersample; ++sx) {
                    const std::size_t row = std::size_t(H - 1 - (y * supersample + sy));
                    const float* t = texels.data() +
                                     4 * (row * std::size_t(W) + std::size_t(x * supersample + sx));
                    sum += glm::vec4(t[0], t[1], t[2], t[3]);
                }
            float* o = out.row(y) + 4 * x;
            for (int c = 0; c < 4; ++c) o[c] = sum[c] * w;
        }
    return out;
}

} // namespace chiaro::render
