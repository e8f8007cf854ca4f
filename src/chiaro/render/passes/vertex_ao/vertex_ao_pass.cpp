#include "chiaro/render/passes/vertex_ao/vertex_ao_pass.h"

#include "chiaro/core/error.h"
#include "chiaro/render/passes/gbuffer/gbuffer_pass.h"

#include <chrono>
#include <fmt/format.h>

namespace chiaro::render {

void VertexAoParams::validate() const {
    disks.validate();
    hierarchy.validate();
    if (triangleLeaves && method == VertexAoMethod::DiskGpu)
        throw UsageError("disk AO: triangle leaves are computed on the CPU (disks, not disks-gpu)");
}

VertexAoPass::VertexAoPass(const RenderScene& scene, const VertexAoParams& params)
    : m_params(params) {
    params.validate();
    for (const SceneObject& obj : scene.objects) {
        m_drawnIndex.push_back(obj.mesh.triangleCount() == 0 ? -1 : int(m_objects.size()));
        if (obj.mesh.triangleCount() == 0) continue;
        m_objects.push_back({obj.mesh, Material{}, obj.model});
        m_vertexCount += obj.mesh.vertexCount();
    }
    if (m_vertexCount == 0) throw Error(fmt::format("{}: the scene has no meshes", scene.name));
    m_values = gpu::Buffer(m_vertexCount * sizeof(float));
    if (params.method == VertexAoMethod::DiskGpu) m_gpu.emplace();
}

void VertexAoPass::updateMesh(std::size_t object, const Mesh& mesh) {
    const int i = object < m_drawnIndex.size() ? m_drawnIndex[object] : -1;
    if (i < 0) throw Error(fmt::format("vertex AO: object {} is not drawn", object));
    SceneObject& o = m_objects[std::size_t(i)];
    if (mesh.vertexCount() != o.mesh.vertexCount() ||
        mesh.triangleCount() != o.mesh.triangleCount())
        throw Error(fmt::format("vertex AO: object {}'s vertex or triangle count changed", object));
    o.mesh = mesh;
    m_dirty = true;
}

std::vector<float> VertexAoPass::read() const {
    std::vector<float> v(m_vertexCount);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    m_values.download(v.data(), v.size() * sizeof(float));
    return v;
}

void VertexAoPass::declare(PassBuilder& b) {
    b.publishBuffer(kVertexAoResource, m_values);
}

void VertexAoPass::execute(const PassContext&) {
    if (!m_dirty) return;
    const auto start = std::chrono::steady_clock::now();
    const Mesh world = worldMesh(m_objects, "vertex AO");
    std::vector<float> ao;
    if (m_params.triangleLeaves) {
        ao = diskAoTriangles(world, m_params.disks, m_params.hierarchy);
    } else {
        const DiskElements e = diskElements(world);
        const DiskTree tree = buildDiskTree(e);
        ao = m_gpu ? m_gpu->runTree(e, tree, m_params.disks, m_params.hierarchy)
                   : diskAoHierarchy(e, tree, m_params.disks, m_params.hierarchy);
    }
    m_values.upload(ao.data(), ao.size() * sizeof(float));
    m_lastMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    m_dirty = false;
    ++m_updates;
}

} // namespace chiaro::render
