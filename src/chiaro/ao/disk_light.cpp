#include "chiaro/ao/disk_light.h"

#include "chiaro/ao/disk_tree_walk.h"
#include "chiaro/ao/light_ray.h"
#include "chiaro/ao/ray_offset.h"
#include "chiaro/ao/raytraced.h"
#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/core/parallel.h"

#include <cmath>
#include <fmt/format.h>
#include <glm/trigonometric.hpp>
#include <limits>

namespace chiaro::glsl {
#include "common/disk_ao.glsl"
#include "common/lighting.glsl"
} // namespace chiaro::glsl

namespace chiaro {

void DiskLightParams::validate() const {
    if (bounces < 1 || bounces > 8)
        throw UsageError(fmt::format("disk light: bounces must be 1..8 (got {})", bounces));
}

std::vector<glm::vec3> diskIndirectLight(const DiskElements& e, std::span<const glm::vec3> albedo,
                                         std::span<const glm::vec3> direct,
                                         const DiskLightParams& params, ProgressBar* progress) {
    params.validate();
    const std::size_t n = e.size();
    if (albedo.size() != n || direct.size() != n)
        throw Error("disk light: one albedo and one direct irradiance per element");
    constexpr float kInvPi = 0.31830988618f;
    if (progress) progress->setTotal(std::uint64_t(n) * std::uint64_t(params.bounces));
    std::vector<glm::vec3> total(n, glm::vec3(0.0f)), previous(direct.begin(), direct.end()),
        current(n);
    for (int b = 0; b < params.bounces; ++b) {
        parallelFor(n, [&](std::size_t r) {
            const glm::vec3 p = e.positions[r], nr = e.normals[r];
            glm::vec3 sum(0.0f);
            for (std::size_t s = 0; s < n; ++s) {
                if (s == r || e.areas[s] <= 0.0f) continue;
                const float f =
                    glsl::diskLightTransfer(e.positions[s] - p, nr, e.normals[s],
                                            e.areas[s] * kInvPi, params.negativeBackFaces);
                sum += f * albedo[s] * previous[s];
            }
            current[r] = glm::max(sum, glm::vec3(0.0f));
            if (progress) progress->add(1);
        });
        for (std::size_t i = 0; i < n; ++i) total[i] += current[i];
        previous.swap(current);
    }
    return total;
}

std::vector<glm::vec3> diskIndirectLightTree(const DiskElements& e, const DiskTree& tree,
                                             std::span<const glm::vec3> albedo,
                                             std::span<const glm::vec3> direct,
                                             const DiskLightParams& params,
                                             const DiskHierarchyParams& h) {
    params.validate();
    h.validate();
    const std::size_t n = e.size();
    if (albedo.size() != n || direct.size() != n)
        throw Error("disk light: one albedo and one direct irradiance per element");
    const std::vector<DiskTree::Node>& nodes = tree.nodes;
    if (nodes.size() != (n == 0 ? 0 : 2 * n - 1))
        throw std::logic_error("diskIndirectLightTree: the tree is not these elements'");
    constexpr float kInvPi = 0.31830988618f;
    std::vector<glm::vec3> total(n, glm::vec3(0.0f)), previous(direct.begin(), direct.end()),
        current(n), reflected(n), node(nodes.size());
    for (int b = 0; b < params.bounces; ++b) {
        for (std::size_t i = 0; i < n; ++i) reflected[i] = albedo[i] * previous[i];
        // Bottom up: a leaf's element's ρ E, a parent's the area-weighted mean of its children.
        for (std::size_t i = nodes.size(); i-- > 0;) {
            const DiskTree::Node& d = nodes[i];
            if (d.element >= 0) {
                node[i] = reflected[std::size_t(d.element)];
            } else {
                const std::size_t left = i + 1, right = std::size_t(nodes[left].skip);
                node[i] =
                    d.area > 0.0f
                        ? (nodes[left].area * node[left] + nodes[right].area * node[right]) / d.area
                        : 0.5f * (node[left] + node[right]);
            }
        }
        parallelFor(n, [&](std::size_t r) {
            const glm::vec3 p = e.positions[r], nr = e.normals[r];
            glm::vec3 sum(0.0f);
            walkDiskTree(tree, p, h, std::numeric_limits<float>::infinity(), nullptr,
                         [&](int i, float share) {
                             const DiskTree::Node& d = nodes[std::size_t(i)];
                             if (d.element >= 0 && std::size_t(d.element) == r) return;
                             sum += share *
                                    glsl::diskLightTransfer(d.position - p, nr, d.normal,
                                                            d.area * kInvPi,
                                                            params.negativeBackFaces) *
                                    node[std::size_t(i)];
                         });
            current[r] = glm::max(sum, glm::vec3(0.0f));
        });
        for (std::size_t i = 0; i < n; ++i) total[i] += current[i];
        previous.swap(current);
    }
    return total;
}

std::vector<glm::vec3> rayIndirectLight(const EmbreeScene& scene, const Mesh& mesh,
                                        std::span<const glm::vec3> albedo,
                                        std::span<const glm::vec3> direct,
                                        const DiskLightParams& params, int samples) {
    params.validate();
    if (samples < 1 || samples > 65536)
        throw UsageError(fmt::format("indirect light: rays must be 1..65536 (got {})", samples));
    const std::size_t n = mesh.vertexCount();
    if (albedo.size() != n || direct.size() != n)
        throw Error("indirect light: one albedo and one direct irradiance per vertex");
    const std::vector<std::uint32_t> ids = bakedVertices(mesh);
    AoParams ap;
    ap.samples = samples;
    const AoRayGenerator generator(ap);
    std::vector<glm::vec3> total(n, glm::vec3(0.0f)), reflected(n), current(n, glm::vec3(0.0f));
    for (std::size_t i = 0; i < n; ++i) reflected[i] = albedo[i] * direct[i];
    for (int b = 0; b < params.bounces; ++b) {
        parallelFor(ids.size(), [&](std::size_t k) {
            const std::uint32_t v = ids[k];
            std::vector<RTCRay> rays(static_cast<std::size_t>(samples));
            std::vector<glm::vec3> dirs(static_cast<std::size_t>(samples));
            generator.make({mesh.positions[v], mesh.normals[v], mesh.normals[v]},
                           generator.seedOf(v), rays.data(), dirs.data());
            glm::vec3 sum(0.0f);
            for (int s = 0; s < samples; ++s) {
                RTCRayHit rh{};
                rh.ray = rays[std::size_t(s)];
                rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
                RTCIntersectContext ctx;
                rtcInitIntersectContext(&ctx);
                rtcIntersect1(scene.get(), &ctx, &rh);
                if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
                if (glm::dot(faceNormal(mesh, rh.hit.primID), dirs[std::size_t(s)]) > 0.0f)
                    continue; // the back of a surface reflects nothing
                const glm::uvec3 t = mesh.triangles[rh.hit.primID];
                const float w0 = 1.0f - rh.hit.u - rh.hit.v;
                sum += w0 * reflected[t.x] + rh.hit.u * reflected[t.y] + rh.hit.v * reflected[t.z];
            }
            current[v] = sum / float(samples);
        });
        for (std::size_t i = 0; i < n; ++i) {
            total[i] += current[i];
            reflected[i] = albedo[i] * current[i]; // what the next bounce gathers
        }
    }
    return total;
}

std::vector<glm::vec3> directIrradiance(const EmbreeScene& scene, std::span<const glm::vec3> p,
                                        std::span<const glm::vec3> n,
                                        std::span<const Light> lights) {
    if (p.size() != n.size()) throw Error("direct irradiance: one normal per point");
    std::vector<glm::vec3> out(p.size(), glm::vec3(0.0f));
    parallelFor(p.size(), [&](std::size_t i) {
        const glm::vec3 nrm = n[i];
        if (glm::dot(nrm, nrm) <= 0.0f) return; // a vertex of no face
        const glm::vec3 origin = offsetRayOrigin(p[i], nrm);
        for (const Light& l : lights) {
            const LightRay ray = lightRayAt(l, p[i]);
            const float E = ray.illuminance * std::max(glm::dot(nrm, ray.toLight), 0.0f);
            if (!(E > 0.0f) || occluded(scene, origin, ray)) continue;
            out[i] += E * l.unitColour();
        }
    });
    return out;
}

} // namespace chiaro
