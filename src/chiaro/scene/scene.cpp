#include "chiaro/scene/scene.h"

#include "chiaro/core/error.h"

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace chiaro {

Bounds RenderScene::bounds() const {
    Bounds b;
    for (const auto& o : objects) {
        const Bounds m = o.mesh.bounds();
        if (m.empty()) continue;
        for (int k = 0; k < 8; ++k) {
            const glm::vec3 p(k & 1 ? m.hi.x : m.lo.x, k & 2 ? m.hi.y : m.lo.y,
                              k & 4 ? m.hi.z : m.lo.z);
            const glm::vec3 w = glm::vec3(o.model * glm::vec4(p, 1.0f));
            b.lo = glm::min(b.lo, w);
            b.hi = glm::max(b.hi, w);
        }
    }
    return b;
}

Mesh RenderScene::worldMesh() const {
    return chiaro::worldMesh(objects, name);
}

Mesh worldMesh(std::span<const SceneObject> objects, const std::string& name) {
    Mesh out;
    for (std::size_t i = 0; i < objects.size(); ++i) {
        const SceneObject& obj = objects[i];
        if (obj.mesh.vertexCount() == 0) continue; // would drop the merged normals
        if (!obj.mesh.hasNormals() && obj.mesh.vertexCount() > 0)
            throw Error(
                fmt::format("{}: object {} has no normals (every importer gives them)", name, i));
        Mesh m = obj.mesh;
        const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(obj.model)));
        for (auto& p : m.positions) p = glm::vec3(obj.model * glm::vec4(p, 1.0f));
        for (auto& n : m.normals) n = glm::normalize(normalMatrix * n);
        out.append(m);
    }
    return out;
}

} // namespace chiaro
