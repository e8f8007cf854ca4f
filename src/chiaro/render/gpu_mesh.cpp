#include "chiaro/render/gpu_mesh.h"

#include "chiaro/core/error.h"

#include <vector>

namespace chiaro::render {

namespace {
struct Vertex {
    float p[3], n[3], uv[2];
};
std::vector<Vertex> interleave(const Mesh& m) {
    if (m.vertexCount() == 0 || m.triangleCount() == 0) throw Error("GpuMesh: empty mesh");
    std::vector<Vertex> v(m.vertexCount());
    for (std::size_t i = 0; i < v.size(); ++i) {
        const glm::vec3 n = m.hasNormals() ? m.normals[i] : glm::vec3(0, 1, 0);
        const glm::vec2 uv = m.hasUvs() ? m.uvs[i] : glm::vec2(0);
        v[i] = {
            {m.positions[i].x, m.positions[i].y, m.positions[i].z}, {n.x, n.y, n.z}, {uv.x, uv.y}};
    }
    return v;
}
} // namespace

GpuMesh::GpuMesh(const Mesh& mesh)
    : m_vertices([&] {
          const auto v = interleave(mesh);
          return gpu::Buffer(v.size() * sizeof(Vertex), v.data(), GL_DYNAMIC_STORAGE_BIT);
      }()),
      m_indices(mesh.triangleCount() * sizeof(glm::uvec3), mesh.triangles.data(), 0),
      m_indexCount(mesh.triangleCount() * 3), m_vertexCount(mesh.vertexCount()) {
    const GLuint vao = m_vao.id();
    glVertexArrayVertexBuffer(vao, 0, m_vertices.id(), 0, sizeof(Vertex));
    glVertexArrayElementBuffer(vao, m_indices.id());
    const GLuint offsets[3] = {offsetof(Vertex, p), offsetof(Vertex, n), offsetof(Vertex, uv)};
    const GLint sizes[3] = {3, 3, 2};
    for (GLuint a = 0; a < 3; ++a) {
        glEnableVertexArrayAttrib(vao, a);
        glVertexArrayAttribFormat(vao, a, sizes[a], GL_FLOAT, GL_FALSE, offsets[a]);
        glVertexArrayAttribBinding(vao, a, 0);
    }
}

void GpuMesh::update(const Mesh& mesh) {
    if (mesh.vertexCount() != m_vertexCount || mesh.triangleCount() * 3 != m_indexCount)
        throw Error("GpuMesh::update: the mesh's vertex or triangle count changed");
    const auto v = interleave(mesh);
    m_vertices.upload(v.data(), v.size() * sizeof(Vertex));
}

void GpuMesh::draw() const {
    glBindVertexArray(m_vao.id());
    glDrawElements(GL_TRIANGLES, GLsizei(m_indexCount), GL_UNSIGNED_INT, nullptr);
}

} // namespace chiaro::render
