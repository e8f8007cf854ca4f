#include "chiaro/render/hemicube_ao.h"

#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/transfer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace chiaro::glsl {
#include "common/hemicube.glsl"
#include "common/sampling.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

namespace {
// The rotation jitter's angle of point i: the golden-ratio (R1) sequence, so that
// neighbouring points (texels, vertices in order) get angles far apart.
float jitterAngle(std::size_t i) {
    const double f = 0.5 + 0.6180339887498949 * double(i);
    return float(6.283185307179586 * (f - std::floor(f)));
}
} // namespace

namespace {

constexpr int kAtlas = 4096; // the atlas side, texels

/// hemicube.vert's per-instance block (std430).
struct View {
    glm::mat4 viewProjection;
    glm::vec4 tile;
    glm::vec4 eye;
};
static_assert(sizeof(View) == 96);

} // namespace

HemicubeAo::HemicubeAo(const Mesh& mesh, const HemicubeParams& params)
    : m_params(params), m_radius(std::max(mesh.bounds().radius(), 1e-6f)),
      m_indexCount(mesh.triangleCount() * 3) {
    m_params.validate();
    if (mesh.triangleCount() == 0) throw Error("hemicube AO: the mesh has no triangles");
    const int res = m_params.resolution;
    m_blocksPerRow = kAtlas / (3 * res);
    m_rows = kAtlas / res;
    m_vertices = gpu::Buffer(mesh.vertexCount() * sizeof(glm::vec3), mesh.positions.data(), 0);
    m_indices = gpu::Buffer(mesh.triangleCount() * sizeof(glm::uvec3), mesh.triangles.data(), 0);
    const GLuint vao = m_vao.id();
    glVertexArrayVertexBuffer(vao, 0, m_vertices.id(), 0, sizeof(glm::vec3));
    glVertexArrayElementBuffer(vao, m_indices.id());
    glEnableVertexArrayAttrib(vao, 0);
    glVertexArrayAttribFormat(vao, 0, 3, GL_FLOAT, GL_FALSE, 0);
    glVertexArrayAttribBinding(vao, 0, 0);
    m_draw = gpu::Program::graphics(gpu::loadShader("passes/hemicube/hemicube.vert"),
                                    gpu::loadShader("passes/hemicube/hemicube.frag"));
    m_reduce = gpu::Program::compute(gpu::loadShader("passes/hemicube/hemicube_reduce.comp"));
}

glm::vec3 hemicubeBentNormal(glm::vec3 n, const HemicubeSample& s) {
    return glm::normalize(glsl::frameAround(n) * s.bentLocal);
}

std::vector<HemicubeSample> HemicubeAo::run(std::span<const SurfacePoint> points,
                                            std::vector<float>* atlasOut,
                                            ProgressBar* progress) const {
    const int res = m_params.resolution, half = res / 2;
    const float nearPlane = m_params.offset * m_radius;
    const float farPlane = std::isfinite(m_params.maxDistance)
                               ? std::min(m_params.maxDistance * 1.01f, 4.0f * m_radius)
                               : 4.0f * m_radius; // past everything the mesh has
    const int width = m_blocksPerRow * 3 * res, height = m_rows * res;
    const gpu::Texture2D atlas(GL_R32F, width, height), depth(GL_DEPTH_COMPONENT32F, width, height);
    const gpu::Framebuffer fbo;
    glNamedFramebufferTexture(fbo.id(), GL_COLOR_ATTACHMENT0, atlas.id(), 0);
    glNamedFramebufferTexture(fbo.id(), GL_DEPTH_ATTACHMENT, depth.id(), 0);
    const gpu::Buffer out(std::max<std::size_t>(1, points.size()) * 2 * sizeof(glm::vec4));
    // At most 2048 points (10k instances of the mesh) per draw, whatever the atlas holds at
    // a low resolution, so that one draw stays short of a GPU's watchdog.
    const std::size_t perBatch = std::min<std::size_t>(std::size_t(blocksPerBatch()), 2048);
    gpu::Buffer views(perBatch * 5 * sizeof(View));
    std::vector<View> v(perBatch * 5);
    if (progress) progress->setTotal(points.size());

    // Tile of face f of block b, in atlas NDC: scale and centre.
    auto tileOf = [&](int block, int face) {
        const int bx = (block % m_blocksPerRow) * 3 * res, by = (block / m_blocksPerRow) * res;
        int x0 = bx, y0 = by, w = res, h = res;
        if (face > 0) {
            const int s = face - 1;
            x0 = bx + res * (1 + s / 2);
            y0 = by + (s % 2) * half;
            h = half;
        }
        return glm::vec4(float(w) / float(width), float(h) / float(height),
                         2.0f * (float(x0) + 0.5f * float(w)) / float(width) - 1.0f,
                         2.0f * (float(y0) + 0.5f * float(h)) / float(height) - 1.0f);
    };
    const glm::mat4 top = glm::frustum(-nearPlane, nearPlane, -nearPlane, nearPlane, nearPlane,
                                       farPlane),
                    side =
                        glm::frustum(-nearPlane, nearPlane, 0.0f, nearPlane, nearPlane, farPlane);
    for (std::size_t first = 0; first < points.size(); first += perBatch) {
        const std::size_t count = std::min(perBatch, points.size() - first);
        for (std::size_t q = 0; q < count; ++q) {
            const SurfacePoint& p = points[first + q];
            const glm::vec3 n = glm::normalize(p.normal);
            glm::mat3 frame = glsl::frameAround(n); // columns: tangent, bitangent, normal
            if (m_params.jitter) {                  // turned about n by the point's own angle
                const float a = jitterAngle(first + q);
                const glm::vec3 t = frame[0], b = frame[1];
                frame[0] = std::cos(a) * t + std::sin(a) * b;
                frame[1] = -std::sin(a) * t + std::cos(a) * b;
            }
            const glm::vec3 eye = p.position + n * nearPlane;
            const glm::vec3 dirs[5] = {n, frame[0], -frame[0], frame[1], -frame[1]};
            for (int f = 0; f < 5; ++f) {
                const glm::vec3 up = f == 0 ? frame[0] : n;
                View& view = v[q * 5 + std::size_t(f)];
                view.viewProjection = (f == 0 ? top : side) * glm::lookAt(eye, eye + dirs[f], up);
                view.tile = tileOf(int(q), f);
                view.eye = glm::vec4(eye, 1.0f);
            }
        }
        views.upload(v.data(), count * 5 * sizeof(View));

        glBindFramebuffer(GL_FRAMEBUFFER, fbo.id());
        glViewport(0, 0, width, height);
        const float sky[4] = {glsl::kHemicubeSky, 0, 0, 0}, one = 1.0f;
        glClearNamedFramebufferfv(fbo.id(), GL_COLOR, 0, sky);
        glClearNamedFramebufferfv(fbo.id(), GL_DEPTH, 0, &one);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDisable(GL_CULL_FACE);
        for (int c = 0; c < 4; ++c) glEnable(GLenum(GL_CLIP_DISTANCE0 + c));
        glUseProgram(m_draw.id());
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, views.id());
        glBindVertexArray(m_vao.id());
        glDrawElementsInstanced(GL_TRIANGLES, GLsizei(m_indexCount), GL_UNSIGNED_INT, nullptr,
                                GLsizei(count * 5));
        for (int c = 0; c < 4; ++c) glDisable(GLenum(GL_CLIP_DISTANCE0 + c));
        glBindFramebuffer(GL_FRAMEBUFFER, 0);

        glUseProgram(m_reduce.id());
        glBindTextureUnit(0, atlas.id());
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, out.id());
        m_reduce.set("uResolution", res);
        m_reduce.set("uBlocksPerRow", m_blocksPerRow);
        m_reduce.set("uFirst", int(first));
        m_reduce.set("uMaxDistance", std::min(m_params.maxDistance, 1e29f));
        glDispatchCompute(GLuint(count), 1, 1);
        if (atlasOut && first == 0) *atlasOut = gpu::readFloats(atlas, GL_RED, 1);
        if (progress) progress->add(count);
    }
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    std::vector<glm::vec4> raw(2 * points.size());
    if (!raw.empty()) out.download(raw.data(), raw.size() * sizeof(glm::vec4));
    std::vector<HemicubeSample> result(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
        glm::vec3 b(raw[2 * i + 1]);
        if (m_params.jitter) { // from the turned frame back to frameAround(n)'s
            const float a = jitterAngle(i);
            b = glm::vec3(std::cos(a) * b.x - std::sin(a) * b.y,
                          std::sin(a) * b.x + std::cos(a) * b.y, b.z);
        }
        const float l = glm::length(b);
        result[i] = {raw[2 * i].x, raw[2 * i].y, l > 0 ? b / l : glm::vec3(0, 0, 1)};
    }
    return result;
}

VertexAo bakeHemicubeAo(const Mesh& mesh, const HemicubeParams& params, ProgressBar* progress) {
    if (!mesh.hasNormals()) throw Error("hemicube AO needs vertex normals");
    const std::vector<std::uint32_t> ids = bakedVertices(mesh);
    std::vector<SurfacePoint> points;
    for (std::uint32_t v : ids)
        points.push_back({mesh.positions[v], mesh.normals[v], mesh.normals[v]});
    const auto start = std::chrono::steady_clock::now();
    const HemicubeAo pass(mesh, params);
    const std::vector<HemicubeSample> s = pass.run(points, nullptr, progress);
    VertexAo out;
    out.ao.assign(mesh.vertexCount(), 1.0f);
    out.bent = mesh.normals;
    for (std::size_t i = 0; i < ids.size(); ++i) {
        out.ao[ids[i]] = s[i].accessibility;
        out.bent[ids[i]] = hemicubeBentNormal(glm::normalize(mesh.normals[ids[i]]), s[i]);
    }
    out.stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

AoMaps bakeHemicubeMaps(const Mesh& mesh, const HemicubeParams& params,
                        const TexelBakeParams& texel, float minFrontFacing, ProgressBar* progress) {
    texel.validate();
    if (!(minFrontFacing >= 0.0f && minFrontFacing <= 1.0f))
        throw ParameterError("front-facing share", "must be within 0..1");
    const TexelPoints tp = rasteriseUvAtlas(mesh, texel.resolution);
    if (tp.points.empty())
        throw Error("the mesh's UVs cover no texel of the map (all UV triangles are degenerate "
                    "or outside [0,1])");
    const auto start = std::chrono::steady_clock::now();
    const HemicubeAo pass(mesh, params);
    const std::vector<HemicubeSample> s = pass.run(tp.points, nullptr, progress);
    std::vector<float> ao(s.size());
    std::vector<glm::vec3> bent(texel.bentNormals ? s.size() : 0);
    std::vector<std::uint8_t> valid(s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
        ao[i] = s[i].accessibility;
        // A point that sees back faces over more than (1 − minFrontFacing) of its hemicube
        // is inside geometry (under a box resting on the floor, behind a wall): its texel is
        // filled from its valid neighbours instead (the lightmappers' validity mask).
        valid[i] = s[i].backFacing <= 1.0f - minFrontFacing;
        if (texel.bentNormals)
            bent[i] = hemicubeBentNormal(glm::normalize(tp.points[i].normal), s[i]);
    }
    AoMaps maps = aoMapsFromPoints(tp, ao, bent, valid, texel);
    maps.stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return maps;
}

} // namespace chiaro::render
