#pragma once
// The meshes a frame draws (the scene objects with triangles, in the order GpuScene draws
// them), copied with their model transforms, for the passes that compute from the geometry
// on the CPU (object-space AO per vertex and per pixel) and follow Renderer::updateMesh.
#include "chiaro/scene/scene.h"

#include <string>
#include <vector>

namespace chiaro::render {

class DrawnMeshes {
  public:
    /// Error (naming the scene) when it draws nothing.
    explicit DrawnMeshes(const RenderScene& scene);
    /// Scene object `object` (index into RenderScene::objects) has new vertices. Error when it
    /// is not drawn or its vertex or triangle count changed; `what` names the caller.
    void update(std::size_t object, const Mesh& mesh, const std::string& what);
    /// All of them in world space, one mesh (worldMesh).
    Mesh world(const std::string& what) const { return worldMesh(m_objects, what); }
    /// The drawn objects in order (materials kept).
    const std::vector<SceneObject>& objects() const { return m_objects; }
    std::size_t vertexCount() const { return m_vertexCount; }

  private:
    std::vector<SceneObject> m_objects;
    std::vector<int> m_drawnIndex; // scene object → index in m_objects, or -1
    std::size_t m_vertexCount = 0;
};

} // namespace chiaro::render
