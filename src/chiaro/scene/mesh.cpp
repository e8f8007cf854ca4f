#include "chiaro/scene/mesh.h"

#include "chiaro/core/error.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <unordered_map>

namespace chiaro {

float Bounds::radius() const {
    return empty() ? 0.0f : 0.5f * glm::length(hi - lo);
}

Bounds Mesh::bounds() const {
    Bounds b;
    for (const auto& t : triangles)
        for (int k = 0; k < 3; ++k) {
            b.lo = glm::min(b.lo, positions[t[k]]);
            b.hi = glm::max(b.hi, positions[t[k]]);
        }
    return b;
}

void Mesh::append(const Mesh& other) {
    const bool keepUvs = (positions.empty() || hasUvs()) && other.hasUvs();
    const bool keepNormals = (positions.empty() || hasNormals()) && other.hasNormals();
    const auto base = std::uint32_t(positions.size());
    positions.insert(positions.end(), other.positions.begin(), other.positions.end());
    if (keepNormals)
        normals.insert(normals.end(), other.normals.begin(), other.normals.end());
    else
        normals.clear();
    if (keepUvs)
        uvs.insert(uvs.end(), other.uvs.begin(), other.uvs.end());
    else
        uvs.clear();
    for (const auto& t : other.triangles) triangles.push_back(t + glm::uvec3(base));
}

std::vector<std::string> MeshReport::warnings() const {
    std::vector<std::string> w = notes;
    if (nonFinite)
        w.push_back(fmt::format("dropped {} triangle(s) with NaN/Inf vertices", nonFinite));
    if (degenerate)
        w.push_back(fmt::format("dropped {} degenerate (zero-area) triangle(s)", degenerate));
    if (badIndex)
        w.push_back(fmt::format("dropped {} triangle(s) with out-of-range indices", badIndex));
    return w;
}

namespace {
bool finite(glm::vec3 v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
} // namespace

void cleanMesh(Mesh& mesh, MeshReport& report, const std::string& source) {
    report.inputTriangles = mesh.triangles.size();
    if (mesh.triangles.empty()) throw IoError(source, "the mesh has no triangles");
    const std::size_t n = mesh.positions.size();
    std::vector<glm::uvec3> kept;
    kept.reserve(mesh.triangles.size());
    for (const auto& t : mesh.triangles) {
        if (t.x >= n || t.y >= n || t.z >= n) {
            ++report.badIndex;
            continue;
        }
        const glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
        if (!finite(a) || !finite(b) || !finite(c)) {
            ++report.nonFinite;
            continue;
        }
        const glm::vec3 cr = glm::cross(b - a, c - a);
        // Zero in floating point (not "small"): slivers are legal geometry, and Embree's
        // robust mode traces them; only triangles without a normal are dropped.
        if (t.x == t.y || t.y == t.z || t.x == t.z || !(glm::dot(cr, cr) > 0.0f) ||
            !std::isfinite(glm::dot(cr, cr))) {
            ++report.degenerate;
            continue;
        }
        kept.push_back(t);
    }
    if (kept.empty()) {
        if (report.nonFinite == report.inputTriangles)
            throw IoError(source, fmt::format("all {} triangles have NaN/Inf vertices",
                                              report.inputTriangles));
        throw IoError(source, fmt::format("all {} triangles are degenerate or invalid",
                                          report.inputTriangles));
    }
    mesh.triangles = std::move(kept);
    // Normals from the file that are not unit vectors are repaired by recomputing them all.
    if (mesh.hasNormals()) {
        bool ok = mesh.normals.size() == mesh.positions.size();
        for (std::size_t i = 0; ok && i < mesh.normals.size(); ++i) {
            const float l = glm::dot(mesh.normals[i], mesh.normals[i]);
            ok = std::isfinite(l) && l > 0.5f && l < 1.5f;
        }
        if (!ok)
            mesh.normals.clear();
        else
            for (auto& v : mesh.normals) v = glm::normalize(v);
    }
    if (mesh.hasUvs() && mesh.uvs.size() != mesh.positions.size()) mesh.uvs.clear();
}

glm::vec3 faceNormal(const Mesh& mesh, std::size_t triangle) {
    const glm::uvec3 t = mesh.triangles[triangle];
    const glm::vec3 a = mesh.positions[t.x];
    const glm::vec3 c = glm::cross(mesh.positions[t.y] - a, mesh.positions[t.z] - a);
    const float l = glm::length(c);
    return l > 0.0f ? c / l : glm::vec3(0.0f);
}

void computeNormals(Mesh& mesh, float creaseDegrees) {
    // Weld by exact position so that UV seams (duplicated vertices) still share normals.
    struct Key {
        std::uint32_t x, y, z;
        bool operator==(const Key&) const = default;
    };
    struct KeyHash {
        std::size_t operator()(const Key& k) const {
            return (std::size_t(k.x) * 73856093u) ^ (std::size_t(k.y) * 19349663u) ^
                   (std::size_t(k.z) * 83492791u);
        }
    };
    auto keyOf = [](glm::vec3 p) {
        // +0.0f turns -0 into +0 so both weld.
        return Key{std::bit_cast<std::uint32_t>(p.x + 0.0f),
                   std::bit_cast<std::uint32_t>(p.y + 0.0f),
                   std::bit_cast<std::uint32_t>(p.z + 0.0f)};
    };
    const std::size_t nv = mesh.positions.size(), nt = mesh.triangles.size();
    std::unordered_map<Key, std::uint32_t, KeyHash> ids;
    ids.reserve(nv);
    std::vector<std::uint32_t> posId(nv);
    for (std::size_t i = 0; i < nv; ++i)
        posId[i] =
            ids.try_emplace(keyOf(mesh.positions[i]), std::uint32_t(ids.size())).first->second;

    // Faces around each welded position (CSR layout).
    std::vector<std::uint32_t> start(ids.size() + 1, 0), faces(3 * nt);
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k) ++start[posId[t[k]] + 1];
    for (std::size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    std::vector<glm::vec3> weighted(nt), unit(nt);
    for (std::size_t f = 0; f < nt; ++f) {
        const glm::uvec3 t = mesh.triangles[f];
        const glm::vec3 a = mesh.positions[t.x];
        weighted[f] = glm::cross(mesh.positions[t.y] - a, mesh.positions[t.z] - a); // 2 × area
        const float l = glm::length(weighted[f]);
        unit[f] = l > 0.0f ? weighted[f] / l : glm::vec3(0.0f);
        for (int k = 0; k < 3; ++k) faces[fill[posId[t[k]]]++] = std::uint32_t(f);
    }

    const bool smooth = creaseDegrees >= 180.0f;
    const float cosCrease = std::cos(glm::radians(std::clamp(creaseDegrees, 0.0f, 180.0f)));
    Mesh out;
    out.triangles.resize(nt);
    out.positions.reserve(nv);
    out.normals.reserve(nv);
    if (mesh.hasUvs()) out.uvs.reserve(nv);
    // One output vertex per (input vertex, normal): corners of a vertex that land in the
    // same smooth group share it.
    struct CornerKey {
        std::uint32_t vertex, nx, ny, nz;
        bool operator==(const CornerKey&) const = default;
    };
    struct CornerHash {
        std::size_t operator()(const CornerKey& k) const {
            return (std::size_t(k.vertex) * 2654435761u) ^ (std::size_t(k.nx) * 40503u) ^
                   (std::size_t(k.ny) * 2246822519u) ^ (std::size_t(k.nz) * 3266489917u);
        }
    };
    std::unordered_map<CornerKey, std::uint32_t, CornerHash> corners;
    corners.reserve(nv);
    for (std::size_t f = 0; f < nt; ++f) {
        for (int k = 0; k < 3; ++k) {
            const std::uint32_t v = mesh.triangles[f][k], p = posId[v];
            glm::vec3 sum(0.0f);
            for (std::uint32_t i = start[p]; i < start[p + 1]; ++i) {
                const std::uint32_t g = faces[i];
                if (smooth || glm::dot(unit[f], unit[g]) >= cosCrease) sum += weighted[g];
            }
            const float l = glm::length(sum);
            const glm::vec3 n = l > 0.0f ? sum / l : unit[f];
            const CornerKey key{v, std::bit_cast<std::uint32_t>(n.x),
                                std::bit_cast<std::uint32_t>(n.y),
                                std::bit_cast<std::uint32_t>(n.z)};
            auto [it, inserted] = corners.try_emplace(key, std::uint32_t(out.positions.size()));
            if (inserted) {
                out.positions.push_back(mesh.positions[v]);
                out.normals.push_back(n);
                if (mesh.hasUvs()) out.uvs.push_back(mesh.uvs[v]);
            }
            out.triangles[f][k] = it->second;
        }
    }
    mesh = std::move(out);
}

} // namespace chiaro
