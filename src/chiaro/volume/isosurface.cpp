#include "chiaro/volume/isosurface.h"

#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"

#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>

#define CHIARO_FLYING_EDGES_NAMESPACE flying_edges_baseline
#include "chiaro/volume/flying_edges_passes.h"

namespace chiaro {

/// The passes compiled for POPCNT (isosurface_popcnt.cpp).
Mesh flyingEdgesPopcnt(const Volume& volume, const IsosurfaceParams& params,
                       IsosurfaceStats& stats);

namespace {

bool cpuHasPopcnt() {
#if defined(__x86_64__) || defined(__i386__)
    return __builtin_cpu_supports("popcnt");
#else
    return false;
#endif
}

} // namespace

void IsosurfaceParams::validate() const {
    if (!std::isfinite(value))
        throw ParameterError("value", fmt::format("must be a finite number (got {})", value));
}

std::string_view isoTopologyName(IsoTopology t) {
    return t == IsoTopology::Classic      ? "classic"
           : t == IsoTopology::Asymptotic ? "asymptotic"
                                          : "mc33";
}

double meshArea(const Mesh& mesh) {
    double area = 0;
    for (const auto& t : mesh.triangles) {
        const glm::dvec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
        area += 0.5 * glm::length(glm::cross(b - a, c - a));
    }
    return area;
}

Mesh extractIsosurface(const Volume& volume, const IsosurfaceParams& params,
                       IsosurfaceStats* stats) {
    params.validate();
    if (volume.values.size() != volume.voxelCount())
        throw UsageError("extractIsosurface: the volume's samples do not match its size");
    const auto t0 = std::chrono::steady_clock::now();
    IsosurfaceStats s;
    Mesh mesh = cpuHasPopcnt() ? flyingEdgesPopcnt(volume, params, s)
                               : flying_edges_baseline::flyingEdges(volume, params, s);
    if (params.insideBelow) {
        // The same surface seen from its other side.
        parallelFor(mesh.triangles.size(),
                    [&](std::size_t t) { std::swap(mesh.triangles[t].y, mesh.triangles[t].z); });
        parallelFor(mesh.normals.size(),
                    [&](std::size_t i) { mesh.normals[i] = -mesh.normals[i]; });
    }
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (stats) {
        s.area = meshArea(mesh);
        *stats = s;
    }
    return mesh;
}

} // namespace chiaro
