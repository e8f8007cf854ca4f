#include "chiaro/scene/surfel.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"
#include "chiaro/scene/ply_reader.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <limits>
#include <nanoflann.hpp>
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

namespace {

/// nanoflann's view of the surfels' positions.
struct SurfelPositions {
    const std::vector<Surfel>& surfels;
    std::size_t kdtree_get_point_count() const { return surfels.size(); }
    float kdtree_get_pt(std::size_t i, std::size_t d) const { return surfels[i].position[int(d)]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
        return false;
    }
};

} // namespace

void estimateSurfelRadii(std::vector<Surfel>& surfels, float overlap, int neighbours) {
    if (!(overlap > 0)) throw ParameterError("overlap", "must be positive");
    if (neighbours < 1 || neighbours > 64) throw ParameterError("neighbours", "must lie in 1..64");
    if (surfels.size() < 2) return;
    using Tree =
        nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, SurfelPositions>,
                                            SurfelPositions, 3, std::uint32_t>;
    const SurfelPositions cloud{surfels};
    const Tree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(16));
    // The point itself is its own nearest neighbour: ask for one more.
    const std::size_t k = std::min<std::size_t>(std::size_t(neighbours) + 1, surfels.size());
    const float scale = overlap / std::sqrt(float(k - 1));
    parallelFor(surfels.size(), [&](std::size_t i) {
        std::uint32_t index[65];
        float d2[65];
        const std::size_t found =
            tree.knnSearch(&surfels[i].position.x, k, index, d2); // ascending distances
        surfels[i].radius = found == k ? std::sqrt(d2[k - 1]) * scale : 0.0f;
    });
}

std::vector<Surfel> readSurfelCloud(const std::filesystem::path& path, glm::vec3 albedo,
                                    float overlap, SurfelCloudReport* report) {
    PlyVertexProperties extra;
    extra.names = {"radius", "red", "green", "blue"};
    const Mesh points = readPly(path, std::numeric_limits<std::size_t>::max(), nullptr, &extra);
    if (!points.hasNormals())
        throw IoError(path.string(), "a point cloud needs normals (vertex properties nx ny nz) to "
                                     "be drawn as surfels");
    SurfelCloudReport r;
    r.points = points.vertexCount();
    r.radii = extra.present[0];
    r.colours = extra.present[1] && extra.present[2] && extra.present[3];
    // 8-bit colours (integer properties: 0–255) or fractions (float ones: 0–1).
    const float colourScale = r.colours && extra.integer[1] ? 1.0f / 255.0f : 1.0f;
    std::vector<Surfel> out;
    out.reserve(r.points);
    for (std::size_t v = 0; v < r.points; ++v) {
        Surfel s;
        s.position = points.positions[v];
        s.normal = points.normals[v]; // unit, or 0 where the file's was not a direction
        if (glm::dot(s.normal, s.normal) == 0.0f ||
            !std::isfinite(s.position.x + s.position.y + s.position.z))
            continue;
        s.radius = r.radii ? extra.values[v * 4] : 0.0f;
        if (r.radii && !(s.radius > 0 && std::isfinite(s.radius))) continue;
        s.albedo = albedo;
        if (r.colours)
            for (int c = 0; c < 3; ++c)
                s.albedo[c] = glsl::srgbEotf(
                    std::clamp(extra.values[v * 4 + std::size_t(c) + 1] * colourScale, 0.0f, 1.0f));
        out.push_back(s);
    }
    if (!r.radii) {
        estimateSurfelRadii(out, overlap);
        std::erase_if(out, [](const Surfel& s) { return !(s.radius > 0); });
    }
    r.dropped = r.points - out.size();
    if (out.empty())
        throw IoError(path.string(), fmt::format("none of its {} points has a normal and a "
                                                 "radius to draw",
                                                 r.points));
    if (report) *report = r;
    return out;
}

} // namespace chiaro
