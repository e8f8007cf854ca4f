#include "chiaro/render/passes/vertex_ao/vertex_ao_pass.h"

#include "chiaro/ao/raytraced.h"
#include "chiaro/core/error.h"
#include "chiaro/render/passes/gbuffer/gbuffer_pass.h"

#include <chrono>
#include <fmt/format.h>
#include <glm/vec4.hpp>
#include <glm/vector_relational.hpp>
#include <limits>

namespace chiaro::render {

void VertexAoParams::validate() const {
    disks.validate();
    hierarchy.validate();
    if (triangleLeaves && method == VertexAoMethod::DiskGpu)
        throw UsageError("disk AO: triangle leaves are computed on the CPU (disks, not disks-gpu)");
}

float autoDiskMaxDistance(const RenderScene& scene, const Bounds& subject, glm::vec3 eye) {
    const Bounds b = scene.bounds();
    const bool inside =
        !b.empty() && glm::all(glm::greaterThan(eye, b.lo)) && glm::all(glm::lessThan(eye, b.hi));
    return inside ? defaultAoRadius(subject, scene.unitsAreMetres)
                  : std::numeric_limits<float>::infinity();
}

void IndirectParams::validate() const {
    light.validate();
    if (samples < 1 || samples > 65536)
        throw UsageError(fmt::format("indirect light: rays must be 1..65536 (got {})", samples));
}

VertexAoPass::VertexAoPass(const RenderScene& scene, const std::optional<VertexAoParams>& ao,
                           const std::optional<IndirectParams>& indirect)
    : m_ao(ao), m_indirect(indirect), m_meshes(scene), m_lights(scene.lights) {
    if (!ao && !indirect) throw std::logic_error("VertexAoPass: neither AO nor indirect light");
    if (ao) ao->validate();
    if (ao && ao->method == VertexAoMethod::DiskPixel)
        throw std::logic_error("VertexAoPass: per-pixel disk AO is DiskPixelAoPass's");
    if (indirect) indirect->validate();
    m_vertexCount = m_meshes.vertexCount();
    for (const SceneObject& obj : m_meshes.objects()) {
        const Material& m = obj.material;
        m_albedo.resize(m_albedo.size() + obj.mesh.vertexCount(),
                        glm::clamp(m.baseColor, 0.0f, 1.0f) *
                            (1.0f - std::clamp(m.metallic, 0.0f, 1.0f)) *
                            (1.0f - std::clamp(m.transmission, 0.0f, 1.0f)));
    }
    m_values = gpu::Buffer(m_vertexCount * sizeof(glm::vec4));
    if (ao && ao->method == VertexAoMethod::DiskGpu) m_gpu.emplace();
    if (indirect) m_device.emplace();
}

void VertexAoPass::updateMesh(std::size_t object, const Mesh& mesh) {
    m_meshes.update(object, mesh, "vertex AO");
    m_dirty = true;
}

void VertexAoPass::updateLight(std::size_t index, const Light& light) {
    if (index >= m_lights.size()) throw Error(fmt::format("vertex AO: no light {}", index));
    m_lights[index] = light;
    if (m_indirect) m_dirty = true; // the AO does not see lights
}

std::vector<float> VertexAoPass::read() const {
    std::vector<glm::vec4> v(m_vertexCount);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    m_values.download(v.data(), v.size() * sizeof(glm::vec4));
    std::vector<float> ao(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) ao[i] = v[i].x;
    return ao;
}

std::vector<glm::vec3> VertexAoPass::readIndirect() const {
    std::vector<glm::vec4> v(m_vertexCount);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    m_values.download(v.data(), v.size() * sizeof(glm::vec4));
    std::vector<glm::vec3> e(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) e[i] = glm::vec3(v[i].y, v[i].z, v[i].w);
    return e;
}

void VertexAoPass::declare(PassBuilder& b) {
    b.publishBuffer(kVertexAoResource, m_values);
}

std::vector<float> VertexAoPass::computeAo(const Mesh& world) {
    if (!m_ao) return std::vector<float>(m_vertexCount, 1.0f);
    if (m_ao->triangleLeaves) return diskAoTriangles(world, m_ao->disks, m_ao->hierarchy);
    const DiskElements e = diskElements(world);
    if (m_tree.nodes.size() == 2 * e.size() - 1) // a new pose: the same elements moved
        refitDiskTree(m_tree, e);
    else
        m_tree = buildDiskTree(e);
    return m_gpu ? m_gpu->runTree(e, m_tree, m_ao->disks, m_ao->hierarchy)
                 : diskAoHierarchy(e, m_tree, m_ao->disks, m_ao->hierarchy);
}

std::vector<glm::vec3> VertexAoPass::computeIndirect(const Mesh& world) const {
    if (!m_indirect) return std::vector<glm::vec3>(m_vertexCount, glm::vec3(0.0f));
    const DiskElements e = diskElements(world);
    const EmbreeScene scene(*m_device, world);
    const std::vector<glm::vec3> direct = directIrradiance(scene, e.positions, e.normals, m_lights);
    if (m_indirect->method == IndirectMethod::Rays)
        return rayIndirectLight(scene, world, m_albedo, direct, m_indirect->light,
                                m_indirect->samples);
    return diskIndirectLightTree(e, buildDiskTree(e), m_albedo, direct, m_indirect->light,
                                 m_ao ? m_ao->hierarchy : DiskHierarchyParams{});
}

void VertexAoPass::execute(const PassContext&) {
    if (!m_dirty) return;
    const auto start = std::chrono::steady_clock::now();
    const Mesh world = m_meshes.world("vertex AO");
    const std::vector<float> ao = computeAo(world);
    const std::vector<glm::vec3> indirect = computeIndirect(world);
    std::vector<glm::vec4> packed(m_vertexCount);
    for (std::size_t i = 0; i < m_vertexCount; ++i) packed[i] = glm::vec4(ao[i], indirect[i]);
    m_values.upload(packed.data(), packed.size() * sizeof(glm::vec4));
    m_lastMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    m_dirty = false;
    ++m_updates;
}

} // namespace chiaro::render
