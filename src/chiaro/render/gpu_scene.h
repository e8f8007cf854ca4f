#pragma once
// A RenderScene uploaded once for rasterisation: its meshes, its material textures (each in
// the colour space it is used in, with mip-maps) and the draw list, with the bounds the
// depth range and the shadow map are fitted to. The renderer and the AO evaluation frame
// draw the same GpuScene through the same passes.
#include "chiaro/render/draw_item.h"
#include "chiaro/render/graph.h"
#include "chiaro/scene/scene.h"

#include <map>
#include <memory>
#include <span>
#include <utility>
#include <vector>

namespace chiaro::render {

class GpuScene {
  public:
    /// Uploads `scene` (needs a current GL context). `materials` false: geometry only, every
    /// draw with the default material and no textures (what AO needs). Throws chiaro::Error
    /// when the scene has no triangles, naming it.
    explicit GpuScene(const RenderScene& scene, bool materials = true);
    std::span<const DrawItem> items() const { return m_items; }
    /// The draw of scene object `object` (index into RenderScene::objects), or -1 for an
    /// object without triangles (not drawn).
    int itemOf(std::size_t object) const;
    /// Vertices of all draws together (the per-vertex scene data's length).
    std::size_t vertexCount() const { return m_vertexCount; }
    /// New vertex positions and normals for scene object `object` (a deforming mesh: same
    /// vertex and triangle count; chiaro::Error otherwise). The bounds stay the first ones.
    void updateMesh(std::size_t object, const Mesh& mesh);
    glm::vec3 centre() const { return m_centre; }
    float radius() const { return m_radius; } ///< of the bounding sphere, at least 1e-3
    const std::string& name() const { return m_name; }

  private:
    std::string m_name;
    std::vector<std::unique_ptr<GpuMesh>> m_meshes;
    std::map<std::pair<int, bool>, gpu::Texture2D> m_textures; // (scene texture, sRGB)
    std::vector<DrawItem> m_items;
    std::vector<int> m_itemOfObject;
    std::size_t m_vertexCount = 0;
    glm::vec3 m_centre{0.0f};
    float m_radius = 1.0f;
};

/// Near and far planes for a camera looking at a scene of bounding sphere (centre, radius).
std::pair<float, float> sceneDepthRange(const Camera& camera, glm::vec3 centre, float radius);

/// The frame a graph renders of `scene` for `camera`: the camera widened by `guardBand` pixels
/// on every side (guardBandCamera), its view and projection with the scene's depth range.
FrameContext frameContext(const Camera& camera, int guardBand, const GpuScene& scene, float dt,
                          bool cut);

} // namespace chiaro::render
