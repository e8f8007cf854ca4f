#pragma once
// A chiaro::Mesh uploaded for rasterisation: interleaved position, normal, UV and 32-bit
// indices in immutable buffers, bound through a vertex array object.
#include "chiaro/gpu/gl.h"
#include "chiaro/scene/mesh.h"

namespace chiaro::render {

class GpuMesh {
  public:
    explicit GpuMesh(const Mesh& mesh);
    void draw() const; ///< binds its vertex array and draws every triangle
    std::size_t triangleCount() const { return m_indexCount / 3; }

  private:
    gpu::Buffer m_vertices, m_indices;
    gpu::VertexArray m_vao;
    std::size_t m_indexCount = 0;
};

} // namespace chiaro::render
