#include "chiaro/render/drawn_meshes.h"

#include "chiaro/core/error.h"

#include <fmt/format.h>

namespace chiaro::render {

DrawnMeshes::DrawnMeshes(const RenderScene& scene) {
    for (const SceneObject& obj : scene.objects) {
        const bool drawn = obj.mesh.triangleCount() > 0;
        m_drawnIndex.push_back(drawn ? int(m_objects.size()) : -1);
        if (!drawn) continue;
        m_objects.push_back(obj);
        m_vertexCount += obj.mesh.vertexCount();
    }
    if (m_vertexCount == 0) throw Error(fmt::format("{}: the scene has no meshes", scene.name));
}

void DrawnMeshes::update(std::size_t object, const Mesh& mesh, const std::string& what) {
    const int i = object < m_drawnIndex.size() ? m_drawnIndex[object] : -1;
    if (i < 0) throw Error(fmt::format("{}: object {} is not drawn", what, object));
    SceneObject& o = m_objects[std::size_t(i)];
    if (mesh.vertexCount() != o.mesh.vertexCount() ||
        mesh.triangleCount() != o.mesh.triangleCount())
        throw Error(fmt::format("{}: object {}'s vertex or triangle count changed", what, object));
    o.mesh = mesh;
}

} // namespace chiaro::render
