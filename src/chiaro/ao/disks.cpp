#include "chiaro/ao/disks.h"

#include "chiaro/ao/disk_tree_walk.h"
#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/core/parallel.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <limits>
#include <stdexcept>

namespace chiaro::glsl {
#include "common/disk_ao.glsl"
} // namespace chiaro::glsl

namespace chiaro {

void DiskAoParams::validate() const {
    if (passes < 1 || passes > 8)
        throw UsageError("disk AO: passes must be 1..8 (got " + std::to_string(passes) + ")");
    if (!(maxDistance > 0.0f))
        throw UsageError("disk AO: the max distance must be positive (or infinite)");
}

DiskElements diskElements(const Mesh& mesh) {
    const std::size_t n = mesh.vertexCount();
    DiskElements e;
    e.positions = mesh.positions;
    e.normals.assign(n, glm::vec3(0.0f));
    e.areas.assign(n, 0.0f);
    for (const glm::uvec3& t : mesh.triangles) {
        const glm::vec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
        const glm::vec3 cross = glm::cross(b - a, c - a); // 2 × area × unit normal
        const float third = 0.5f * glm::length(cross) / 3.0f;
        for (unsigned v : {t.x, t.y, t.z}) {
            e.normals[v] += cross;
            e.areas[v] += third;
        }
    }
    for (glm::vec3& nrm : e.normals) {
        const float len = glm::length(nrm);
        nrm = len > 0.0f ? nrm / len : glm::vec3(0.0f);
    }
    return e;
}

void DiskHierarchyParams::validate() const {
    if (!(epsilon > 0.0f)) throw UsageError("disk AO: the hierarchy's epsilon must be positive");
    if (!(blendZone >= 0.0f && blendZone <= 0.5f))
        throw UsageError("disk AO: the hierarchy's blend zone must be in [0, 0.5]");
}

namespace {
constexpr float kInvPi = 0.31830988618f;

float term(DiskTerm t, glm::vec3 v, glm::vec3 receiverNormal, glm::vec3 emitterNormal, float area) {
    return t == DiskTerm::Shadow
               ? glsl::diskShadow(v, receiverNormal, emitterNormal, area * kInvPi)
               : glsl::diskFormFactor(v, receiverNormal, emitterNormal, area * kInvPi);
}

// Runs params.passes passes of `pass(weights, out, bent)` (weights: nullptr in pass 1, then
// the previous pass's accessibility; bent: the bent normals, in the last pass only, when
// asked) and combines the last two.
template <class Pass>
std::vector<float> runPasses(std::size_t n, const DiskAoParams& params, Pass&& pass,
                             std::vector<std::vector<float>>* passes, std::vector<glm::vec3>* bent,
                             ProgressBar* progress) {
    if (progress) progress->setTotal(std::uint64_t(n) * std::uint64_t(params.passes));
    if (bent) bent->assign(n, glm::vec3(0.0f));
    auto bentOf = [&](int k) { return bent && k == params.passes - 1 ? bent->data() : nullptr; };
    std::vector<float> previous, current(n);
    pass(nullptr, current.data(), bentOf(0));
    if (passes) passes->assign(1, current);
    for (int k = 1; k < params.passes; ++k) {
        previous.swap(current);
        current.assign(n, 0.0f);
        pass(previous.data(), current.data(), bentOf(k));
        if (passes) passes->push_back(current);
    }
    if (params.passes == 1) return current;
    return combineDiskPasses(params, previous, current);
}

} // namespace

std::vector<float> combineDiskPasses(const DiskAoParams& params, std::span<const float> previous,
                                     std::span<const float> last) {
    if (previous.size() != last.size()) throw std::logic_error("combineDiskPasses: sizes differ");
    std::vector<float> out(last.size());
    for (std::size_t i = 0; i < out.size(); ++i)
        out[i] = glsl::diskCombine(int(params.combine), previous[i], last[i]);
    return out;
}

namespace {

glm::vec3 bentNormal(glm::vec3 n, glm::vec3 away) {
    const glm::vec3 b = n - away;
    const float len = glm::length(b);
    return len > 1e-6f ? b / len : n;
}

// The tree's topology: each node's median split on the longest axis of its elements'
// centres, depth first; the leaves' elements and every node's skip. The disks and bounds are
// refitDiskTree's (one formula for the build and the refit).
void buildNode(DiskTree& tree, const DiskElements& e, std::vector<int>& idx, int begin, int end) {
    const int me = int(tree.nodes.size());
    tree.nodes.emplace_back();
    if (end - begin == 1) {
        tree.nodes[std::size_t(me)].element = idx[std::size_t(begin)];
    } else {
        glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
        for (int i = begin; i < end; ++i) {
            lo = glm::min(lo, e.positions[std::size_t(idx[std::size_t(i)])]);
            hi = glm::max(hi, e.positions[std::size_t(idx[std::size_t(i)])]);
        }
        const glm::vec3 ext = hi - lo;
        const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : ext.y >= ext.z ? 1 : 2;
        const int mid = (begin + end) / 2;
        std::nth_element(
            idx.begin() + begin, idx.begin() + mid, idx.begin() + end, [&](int a, int b) {
                return e.positions[std::size_t(a)][axis] < e.positions[std::size_t(b)][axis];
            });
        buildNode(tree, e, idx, begin, mid);
        buildNode(tree, e, idx, mid, end);
    }
    tree.nodes[std::size_t(me)].skip = int(tree.nodes.size());
}
} // namespace

DiskTree buildDiskTree(const DiskElements& elements) {
    DiskTree tree;
    if (elements.size() == 0) return tree;
    tree.nodes.reserve(2 * elements.size());
    std::vector<int> idx(elements.size());
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = int(i);
    buildNode(tree, elements, idx, 0, int(idx.size()));
    refitDiskTree(tree, elements);
    return tree;
}

void refitDiskTree(DiskTree& tree, const DiskElements& e) {
    std::vector<DiskTree::Node>& nodes = tree.nodes;
    if (nodes.size() != (e.size() == 0 ? 0 : 2 * e.size() - 1))
        throw std::logic_error("refitDiskTree: the tree is not of these elements' count");
    std::vector<glm::vec3> normalSum(nodes.size());
    for (std::size_t i = nodes.size(); i-- > 0;) { // children after their parent: bottom up
        DiskTree::Node& node = nodes[i];
        if (node.element >= 0) {
            const std::size_t el = std::size_t(node.element);
            node.position = e.positions[el];
            node.normal = e.normals[el];
            node.area = e.areas[el];
            node.boundRadius = 0;
            normalSum[i] = node.area * node.normal;
            continue;
        }
        // A parent: the area-weighted centre, summed area and area-weighted normal.
        const std::size_t l = i + 1, r = std::size_t(nodes[l].skip);
        const DiskTree::Node &a = nodes[l], &b = nodes[r];
        node.area = a.area + b.area;
        node.position = node.area > 0.0f ? (a.area * a.position + b.area * b.position) / node.area
                                         : 0.5f * (a.position + b.position);
        normalSum[i] = normalSum[l] + normalSum[r];
        const float len = glm::length(normalSum[i]);
        node.normal = len > 0.0f ? normalSum[i] / len : glm::vec3(0.0f);
        node.boundRadius = std::max(glm::distance(node.position, a.position) + a.boundRadius,
                                    glm::distance(node.position, b.position) + b.boundRadius);
    }
}

std::vector<float> diskAoBruteForce(const DiskElements& e, const DiskAoParams& params,
                                    std::vector<std::vector<float>>* passes,
                                    std::vector<glm::vec3>* bentNormals, ProgressBar* progress) {
    params.validate();
    const std::size_t n = e.size();
    const float maxDistance2 = params.maxDistance * params.maxDistance; // inf stays inf
    return runPasses(
        n, params,
        [&](const float* weights, float* out, glm::vec3* bent) {
            parallelFor(n, [&](std::size_t r) {
                const glm::vec3 p = e.positions[r], nr = e.normals[r];
                float occlusion = 0.0f;
                glm::vec3 away(0.0f); // Σ t v̂
                for (std::size_t s = 0; s < n; ++s) {
                    if (s == r || e.areas[s] <= 0.0f) continue;
                    const glm::vec3 v = e.positions[s] - p;
                    if (glm::dot(v, v) > maxDistance2) continue;
                    float t = term(params.term, v, nr, e.normals[s], e.areas[s]);
                    if (weights) t *= weights[s];
                    occlusion += t;
                    if (bent && t > 0.0f) away += t * glm::normalize(v);
                }
                out[r] = std::clamp(1.0f - occlusion, 0.0f, 1.0f);
                if (bent) bent[r] = bentNormal(nr, away);
                if (progress) progress->add(1);
            });
        },
        passes, bentNormals, progress);
}

void diskTreeWeights(const DiskTree& tree, std::span<const float> elementWeights,
                     std::vector<float>& nodeWeights) {
    const std::vector<DiskTree::Node>& nodes = tree.nodes;
    nodeWeights.resize(nodes.size());
    for (std::size_t i = nodes.size(); i-- > 0;) { // children after their parent: bottom up
        const DiskTree::Node& node = nodes[i];
        if (node.element >= 0) {
            nodeWeights[i] = elementWeights[std::size_t(node.element)];
        } else {
            const std::size_t left = i + 1, right = std::size_t(nodes[left].skip);
            const float wa = nodeWeights[left], wb = nodeWeights[right];
            nodeWeights[i] = node.area > 0.0f
                                 ? (nodes[left].area * wa + nodes[right].area * wb) / node.area
                                 : 0.5f * (wa + wb);
        }
    }
}

std::vector<float> diskAoHierarchy(const DiskElements& e, const DiskTree& tree,
                                   const DiskAoParams& params, const DiskHierarchyParams& h,
                                   std::vector<std::vector<float>>* passes,
                                   std::vector<glm::vec3>* bentNormals, ProgressBar* progress) {
    params.validate();
    h.validate();
    const std::size_t n = e.size();
    const std::vector<DiskTree::Node>& nodes = tree.nodes;
    if (nodes.size() != (n == 0 ? 0 : 2 * n - 1))
        throw std::logic_error("diskAoHierarchy: the tree is not these elements'");
    std::vector<float> nodeWeight(nodes.size(), 1.0f);
    return runPasses(
        n, params,
        [&](const float* weights, float* out, glm::vec3* bent) {
            if (weights) diskTreeWeights(tree, std::span(weights, n), nodeWeight);
            parallelFor(n, [&](std::size_t r) {
                const glm::vec3 p = e.positions[r], nr = e.normals[r];
                float occlusion = 0.0f;
                glm::vec3 away(0.0f); // Σ t v̂
                auto add = [&](float t, glm::vec3 v) {
                    occlusion += t;
                    if (bent && t > 0.0f) away += t * glm::normalize(v);
                };
                walkDiskTree(tree, p, h, params.maxDistance, nullptr, [&](int i, float share) {
                    const DiskTree::Node& node = nodes[std::size_t(i)];
                    if (node.element >= 0 && std::size_t(node.element) == r) return;
                    const glm::vec3 v = node.position - p;
                    add(share * nodeWeight[std::size_t(i)] *
                            term(params.term, v, nr, node.normal, node.area),
                        v);
                });
                out[r] = std::clamp(1.0f - occlusion, 0.0f, 1.0f);
                if (bent) bent[r] = bentNormal(nr, away);
                if (progress) progress->add(1);
            });
        },
        passes, bentNormals, progress);
}

namespace {

// One element per triangle: centroid, area, unit face normal.
DiskElements triangleElements(const Mesh& mesh) {
    const std::size_t m = mesh.triangleCount();
    DiskElements faces;
    faces.positions.resize(m);
    faces.normals.resize(m);
    faces.areas.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
        const glm::uvec3 f = mesh.triangles[i];
        const glm::vec3 a = mesh.positions[f.x], b = mesh.positions[f.y], c = mesh.positions[f.z];
        const glm::vec3 cross = glm::cross(b - a, c - a);
        const float len = glm::length(cross);
        faces.positions[i] = (a + b + c) / 3.0f;
        faces.normals[i] = len > 0.0f ? cross / len : glm::vec3(0.0f);
        faces.areas[i] = 0.5f * len;
    }
    return faces;
}

// Each node's reach, bottom up (children after their parent): a triangle's farthest corner
// from its centre, a parent's farthest reach of its children.
void computeReach(const Mesh& mesh, DiskTriangleTree& t) {
    const std::vector<DiskTree::Node>& nodes = t.tree.nodes;
    t.reach.assign(nodes.size(), 0.0f);
    for (std::size_t i = nodes.size(); i-- > 0;) {
        const DiskTree::Node& node = nodes[i];
        if (node.element >= 0) {
            const glm::uvec3 f = mesh.triangles[std::size_t(node.element)];
            t.reach[i] = std::max({glm::distance(mesh.positions[f.x], node.position),
                                   glm::distance(mesh.positions[f.y], node.position),
                                   glm::distance(mesh.positions[f.z], node.position)});
            continue;
        }
        const std::size_t l = i + 1, r = std::size_t(nodes[l].skip);
        t.reach[i] = std::max(glm::distance(node.position, nodes[l].position) + t.reach[l],
                              glm::distance(node.position, nodes[r].position) + t.reach[r]);
    }
}

} // namespace

DiskTriangleTree buildDiskTriangleTree(const Mesh& mesh) {
    DiskTriangleTree t;
    t.faces = triangleElements(mesh);
    t.tree = buildDiskTree(t.faces);
    computeReach(mesh, t);
    return t;
}

void refitDiskTriangleTree(DiskTriangleTree& t, const Mesh& mesh) {
    if (mesh.triangleCount() != t.faces.size())
        throw std::logic_error("refitDiskTriangleTree: the triangle count changed");
    t.faces = triangleElements(mesh);
    refitDiskTree(t.tree, t.faces);
    computeReach(mesh, t);
}

void diskTriangleWeights(const Mesh& mesh, const DiskTriangleTree& t,
                         std::span<const float> vertexWeights, std::vector<float>& nodeWeights) {
    std::vector<float> faceWeight(mesh.triangleCount());
    for (std::size_t i = 0; i < faceWeight.size(); ++i) {
        const glm::uvec3 f = mesh.triangles[i];
        faceWeight[i] = (vertexWeights[f.x] + vertexWeights[f.y] + vertexWeights[f.z]) / 3.0f;
    }
    diskTreeWeights(t.tree, faceWeight, nodeWeights);
}

namespace {

// The occlusion at p (normal n) through the triangle tree, each node weighted by `weight`
// (null: 1). `vertex`: p is that vertex, whose own triangles cast nothing; -1: p is a point on
// the surface, and the triangles whose plane it lies in (within `slack` plus a thousandth of
// their size) cast nothing. With a finite max distance a triangle counts by its part within
// it (triangleFormFactorWithin). `away` (when given) gets Σ t v̂ for the bent normal.
float triangleTreeOcclusion(const Mesh& mesh, const DiskTriangleTree& t, const float* weight,
                            DiskTerm kind, float maxDistance, const DiskHierarchyParams& h,
                            glm::vec3 p, glm::vec3 n, long vertex, float slack, glm::vec3* away) {
    float occlusion = 0.0f;
    auto add = [&](float x, glm::vec3 v) {
        occlusion += x;
        if (away && x > 0.0f && glm::dot(v, v) > 0.0f) *away += x * glm::normalize(v);
    };
    walkDiskTree(t.tree, p, h, maxDistance, t.reach.data(), [&](int i, float share) {
        const DiskTree::Node& node = t.tree.nodes[std::size_t(i)];
        const glm::vec3 v = node.position - p;
        const float w = weight ? share * weight[std::size_t(i)] : share;
        if (node.element < 0) {
            add(w * term(kind, v, n, node.normal, node.area), v);
            return;
        }
        // A triangle: exact, when p is in front of it and not one of its corners.
        const glm::uvec3 f = mesh.triangles[std::size_t(node.element)];
        if (vertex >= 0 && (f.x == vertex || f.y == vertex || f.z == vertex)) return;
        const float tolerance = vertex >= 0 ? 0.0f : slack + 1e-3f * std::sqrt(node.area);
        add(w * glsl::triangleOcclusion(p, n, mesh.positions[f.x], mesh.positions[f.y],
                                        mesh.positions[f.z], node.normal, tolerance, maxDistance),
            v);
    });
    return occlusion;
}

} // namespace

std::vector<float> diskAoTriangles(const Mesh& mesh, const DiskAoParams& params,
                                   const DiskHierarchyParams& h,
                                   std::vector<std::vector<float>>* passes,
                                   std::vector<glm::vec3>* bentNormals, ProgressBar* progress) {
    params.validate();
    h.validate();
    const DiskElements receivers = diskElements(mesh);
    const std::size_t n = receivers.size();
    const DiskTriangleTree t = buildDiskTriangleTree(mesh);
    std::vector<float> nodeWeight(t.tree.nodes.size(), 1.0f);
    return runPasses(
        n, params,
        [&](const float* weights, float* out, glm::vec3* bent) {
            if (weights)
                diskTriangleWeights(mesh, t, std::span<const float>(weights, n), nodeWeight);
            parallelFor(n, [&](std::size_t r) {
                const glm::vec3 nr = receivers.normals[r];
                glm::vec3 away(0.0f); // Σ t v̂
                const float occlusion = triangleTreeOcclusion(
                    mesh, t, nodeWeight.data(), params.term, params.maxDistance, h,
                    receivers.positions[r], nr, long(r), 0.0f, bent ? &away : nullptr);
                out[r] = std::clamp(1.0f - occlusion, 0.0f, 1.0f);
                if (bent) bent[r] = bentNormal(nr, away);
                if (progress) progress->add(1);
            });
        },
        passes, bentNormals, progress);
}

void updateDiskPointPasses(DiskPointPasses& out, const Mesh& mesh, const DiskAoParams& params,
                           const DiskHierarchyParams& h) {
    params.validate();
    h.validate();
    if (!out.tree.tree.nodes.empty() && out.tree.faces.size() == mesh.triangleCount())
        refitDiskTriangleTree(out.tree, mesh);
    else
        out.tree = buildDiskTriangleTree(mesh);
    const std::size_t nodes = out.tree.tree.nodes.size();
    out.last.assign(nodes, 1.0f);
    out.previous.assign(nodes, 1.0f);
    if (params.passes > 1) {
        // The vertices' passes 1 .. k − 1 weigh the points' pass k (and k − 1).
        DiskAoParams vertexPasses = params;
        vertexPasses.passes = params.passes - 1;
        std::vector<std::vector<float>> values;
        diskAoTriangles(mesh, vertexPasses, h, &values);
        diskTriangleWeights(mesh, out.tree, values.back(), out.last);
        if (values.size() >= 2)
            diskTriangleWeights(mesh, out.tree, values[values.size() - 2], out.previous);
    }
}

DiskPointPasses diskPointPasses(const Mesh& mesh, const DiskAoParams& params,
                                const DiskHierarchyParams& h) {
    DiskPointPasses out;
    updateDiskPointPasses(out, mesh, params, h);
    return out;
}

std::vector<float> diskAoAtPoints(const Mesh& mesh, const DiskPointPasses& t,
                                  const DiskAoParams& params, const DiskHierarchyParams& h,
                                  std::span<const glm::vec3> points,
                                  std::span<const glm::vec3> normals, float slack,
                                  std::vector<glm::vec3>* bentNormals) {
    if (points.size() != normals.size())
        throw std::logic_error("diskAoAtPoints: points and normals differ in count");
    if (bentNormals) bentNormals->assign(points.size(), glm::vec3(0.0f));
    std::vector<float> out(points.size());
    parallelFor(points.size(), [&](std::size_t i) {
        glm::vec3 away(0.0f);
        const float a =
            std::clamp(1.0f - triangleTreeOcclusion(mesh, t.tree, t.last.data(), params.term,
                                                    params.maxDistance, h, points[i], normals[i],
                                                    -1, slack, bentNormals ? &away : nullptr),
                       0.0f, 1.0f);
        if (bentNormals) (*bentNormals)[i] = bentNormal(normals[i], away);
        if (params.passes == 1) {
            out[i] = a;
            return;
        }
        const float b =
            std::clamp(1.0f - triangleTreeOcclusion(mesh, t.tree, t.previous.data(), params.term,
                                                    params.maxDistance, h, points[i], normals[i],
                                                    -1, slack, nullptr),
                       0.0f, 1.0f);
        out[i] = glsl::diskCombine(int(params.combine), b, a);
    });
    return out;
}

std::vector<float> diskAoTrianglesAt(const Mesh& mesh, const DiskAoParams& params,
                                     const DiskHierarchyParams& h,
                                     std::span<const glm::vec3> points,
                                     std::span<const glm::vec3> normals, float slack) {
    return diskAoAtPoints(mesh, diskPointPasses(mesh, params, h), params, h, points, normals,
                          slack);
}

} // namespace chiaro
