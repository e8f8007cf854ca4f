#pragma once
// A chiaro::Mesh uploaded for rasterisation: interleaved position, normal, UV and 32-bit
// indices, bound through a vertex array object. The indices are immutable; the vertices may
// be rewritten in place (a deforming mesh) with update().
#include "chiaro/gpu/gl.h"
#include "chiaro/scene/mesh.h"

namespace chiaro::render {

class GpuMesh {
  public:
    explicit GpuMesh(const Mesh& mesh);
    void draw() const; ///< binds its vertex array and draws every triangle
    /// New positions and normals (and UVs) for the same vertices: throws chiaro::Error when
    /// `mesh` has another vertex or triangle count.
    void update(const Mesh& mesh);
    std::size_t triangleCount() const { return m_indexCount / 3; }
    std::size_t vertexCount() const { return m_vertexCount; }

  private:
    gpu::Buffer m_vertices, m_indices;
    gpu::VertexArray m_vao;
    std::size_t m_indexCount = 0, m_vertexCount = 0;
};

} // namespace chiaro::render
