#include "chiaro/render/passes/disk_pixel_ao/disk_pixel_ao_pass.h"

#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/render/disk_ao_pass.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <glm/gtc/matrix_inverse.hpp>
#include <glm/vec4.hpp>
#include <limits>

namespace chiaro::glsl {
#include "common/lighting.glsl"
#include "common/view_position.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

PixelSurface pixelSurface(const GBufferView& g, const glm::mat4& view,
                          const glm::mat4& projection) {
    const int W = g.width(), H = g.height();
    const std::vector<float> depth = gpu::readFloats(*g.viewDepth, GL_RED, 1);
    const std::vector<float> normal = gpu::readFloats(*g.normal, GL_RG, 2);
    const glm::mat4 toWorld = glm::affineInverse(view);
    const glm::mat3 rotate(toWorld);
    const glm::vec2 ndcToView(1.0f / projection[0][0], 1.0f / projection[1][1]);
    PixelSurface s;
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(W) + std::size_t(x);
            const float d = depth[i];
            if (d <= 0.0f) continue;
            // The pixel's centre, as the G-buffer pass rasterised it and the shader reads it.
            const glm::vec3 v = glsl::viewPositionFromDepth({float(x) + 0.5f, float(y) + 0.5f},
                                                            {float(W), float(H)}, ndcToView, d);
            const glm::vec3 n = glsl::octDecode({normal[2 * i], normal[2 * i + 1]});
            s.points.push_back(glm::vec3(toWorld * glm::vec4(v, 1.0f)));
            s.normals.push_back(glm::normalize(rotate * n));
            s.texels.push_back(i);
        }
    return s;
}

DiskPixelAoPass::DiskPixelAoPass(const RenderScene& scene, const DiskAoParams& params,
                                 const DiskHierarchyParams& hierarchy, DiskPixelExecution execution)
    : m_params(params), m_hierarchy(hierarchy), m_meshes(scene),
      m_program(gpu::Program::compute(gpu::loadShader("passes/disks/disk_ao_pixel.comp"))) {
    params.validate();
    hierarchy.validate();
    if (execution == DiskPixelExecution::Auto) {
        const std::string renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
        const bool software = renderer.find("llvmpipe") != std::string::npos ||
                              renderer.find("softpipe") != std::string::npos;
        execution = software ? DiskPixelExecution::Cpu : DiskPixelExecution::Gpu;
    }
    m_cpu = execution == DiskPixelExecution::Cpu;
}

void DiskPixelAoPass::updateMesh(std::size_t object, const Mesh& mesh) {
    m_meshes.update(object, mesh, "per-pixel disk AO");
    m_dirty = true;
}

void DiskPixelAoPass::resize(int width, int height) {
    if (m_ao.width() == width && m_ao.height() == height) return;
    m_ao = gpu::Texture2D(GL_R16F, width, height);
    m_bent = gpu::Texture2D(GL_RGBA16F, width, height);
}

void DiskPixelAoPass::declare(PassBuilder& b) {
    const FrameSize& s = b.frameSize();
    resize(s.paddedWidth(), s.paddedHeight());
    m_gbuffer = {};
    for (GBufferTarget t : {kGBufferNormal, kGBufferViewDepth})
        m_gbuffer[std::size_t(t)] = b.read(kGBufferNames[t]);
    b.publishTexture("ao", m_ao);
    b.publishTexture("ao.bentNormals", m_bent);
}

void DiskPixelAoPass::rebuild() {
    const auto start = std::chrono::steady_clock::now();
    m_world = m_meshes.world("per-pixel disk AO");
    updateDiskPointPasses(m_passes, m_world, m_params, m_hierarchy); // refitted after the first
    const Mesh& world = m_world;
    const std::size_t nodes = m_passes.tree.tree.nodes.size(), faces = world.triangleCount();
    m_leaves = faces;
    if (!m_cpu) {
        std::vector<glm::vec2> weights(nodes);
        for (std::size_t i = 0; i < nodes; ++i)
            weights[i] = glm::vec2(m_passes.previous[i], m_passes.last[i]);
        std::vector<glm::vec4> corners(3 * faces);
        for (std::size_t i = 0; i < faces; ++i)
            for (int k = 0; k < 3; ++k)
                corners[3 * i + std::size_t(k)] =
                    glm::vec4(world.positions[world.triangles[i][k]], 0.0f);
        const PackedDiskTree packed = packDiskTree(m_passes.tree.tree);
        auto put = [](gpu::Buffer& buffer, const auto& data) {
            const std::size_t bytes = data.size() * sizeof(data[0]);
            if (buffer.size() != bytes) buffer = gpu::Buffer(bytes); // a new mesh, not a pose
            buffer.upload(data.data(), bytes);
        };
        put(m_nodes, packed.nodes);
        put(m_links, packed.links);
        put(m_weights, weights);
        put(m_corners, corners);
        put(m_reach, m_passes.tree.reach);
    }
    m_lo = glm::vec3(std::numeric_limits<float>::max());
    m_hi = -m_lo;
    for (const glm::vec3& p : world.positions) {
        m_lo = glm::min(m_lo, p);
        m_hi = glm::max(m_hi, p);
    }
    m_extent = std::max(glm::length(m_lo), glm::length(m_hi));
    m_treeMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ++m_treeUpdates;
    m_dirty = false;
}

void DiskPixelAoPass::execute(const PassContext& ctx) {
    run(GBufferPass::view(ctx, m_gbuffer), ctx.frame().view, ctx.frame().projection);
}

void DiskPixelAoPass::run(const GBufferView& g, const glm::mat4& view,
                          const glm::mat4& projection) {
    if (m_dirty) rebuild();
    resize(g.width(), g.height());
    const glm::mat4 viewToWorld = glm::affineInverse(view);
    const glm::vec3 eye(viewToWorld[3]);
    // The farthest point of the scene's bounds from the camera bounds the depths.
    const glm::vec3 far = glm::max(glm::abs(m_lo - eye), glm::abs(m_hi - eye));
    m_slack = 4e-6f * (m_extent + glm::length(far));
    if (m_cpu) {
        runCpu(g, view, projection);
        return;
    }
    const gpu::Program& p = m_program;
    glUseProgram(p.id());
    p.set("uViewToWorld", viewToWorld);
    p.set("uNdcToView", glm::vec2(1.0f / projection[0][0], 1.0f / projection[1][1]));
    p.set("uTerm", m_params.term == DiskTerm::Shadow ? 0 : 1);
    p.set("uPasses", m_params.passes);
    p.set("uCombine", int(m_params.combine));
    p.set("uEpsilon", m_hierarchy.epsilon);
    p.set("uBlendZone", m_hierarchy.blendZone);
    p.set("uMaxDistance", std::min(m_params.maxDistance, std::numeric_limits<float>::max()));
    p.set("uSlack", m_slack);
    glBindTextureUnit(0, g.viewDepth->id());
    glBindTextureUnit(1, g.normal->id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, m_nodes.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, m_links.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, m_weights.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, m_corners.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 5, m_reach.id());
    glBindImageTexture(0, m_ao.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R16F);
    glBindImageTexture(1, m_bent.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA16F);
    glDispatchCompute(GLuint((m_ao.width() + 7) / 8), GLuint((m_ao.height() + 7) / 8), 1);
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_IMAGE_ACCESS_BARRIER_BIT);
}

void DiskPixelAoPass::runCpu(const GBufferView& g, const glm::mat4& view,
                             const glm::mat4& projection) {
    const PixelSurface s = pixelSurface(g, view, projection);
    std::vector<glm::vec3> bent;
    const std::vector<float> ao = diskAoAtPoints(m_world, m_passes, m_params, m_hierarchy, s.points,
                                                 s.normals, m_slack, &bent);
    const std::size_t texels = std::size_t(g.width()) * std::size_t(g.height());
    std::vector<float> aoTexels(texels, 1.0f);
    std::vector<glm::vec4> bentTexels(texels, glm::vec4(0.0f));
    const glm::mat3 toView(view);
    for (std::size_t i = 0; i < s.texels.size(); ++i) {
        aoTexels[s.texels[i]] = ao[i];
        bentTexels[s.texels[i]] = glm::vec4(toView * bent[i], 0.0f);
    }
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage2D(m_ao.id(), 0, 0, 0, g.width(), g.height(), GL_RED, GL_FLOAT,
                        aoTexels.data());
    glTextureSubImage2D(m_bent.id(), 0, 0, 0, g.width(), g.height(), GL_RGBA, GL_FLOAT,
                        bentTexels.data());
}

} // namespace chiaro::render
