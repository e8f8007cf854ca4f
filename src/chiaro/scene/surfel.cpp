#include "chiaro/scene/surfel.h"

#include "chiaro/core/error.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <numbers>

namespace chiaro {

std::vector<Surfel> surfelsFromMesh(const Mesh& mesh, glm::vec3 albedo, float overlap) {
    if (!mesh.hasNormals()) throw Error("surfelsFromMesh: the mesh has no normals");
    if (!(overlap > 0)) throw ParameterError("overlap", "must be positive");
    std::vector<double> area(mesh.vertexCount(), 0.0);
    for (const auto& t : mesh.triangles) {
        const glm::dvec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
        const double third = glm::length(glm::cross(b - a, c - a)) / 6.0;
        area[t.x] += third;
        area[t.y] += third;
        area[t.z] += third;
    }
    std::vector<Surfel> out;
    out.reserve(mesh.vertexCount());
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
        if (area[v] <= 0) continue;
        Surfel s;
        s.position = mesh.positions[v];
        s.normal = mesh.normals[v];
        s.radius = float(overlap * std::sqrt(area[v] / std::numbers::pi));
        s.albedo = albedo;
        out.push_back(s);
    }
    return out;
}

} // namespace chiaro
