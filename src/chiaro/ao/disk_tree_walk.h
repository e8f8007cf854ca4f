#pragma once
// The walk of a disk tree (disks.h's DiskTree) from one receiver, shared by the tree's AO
// (vertex disks and triangle leaves) and its indirect light (disk_light.h), in the order the
// GPU's walk (shaders/common/disk_tree_walk.glsl) keeps too. Internal to chiaro/ao.
#include "chiaro/ao/disks.h"
#include "chiaro/core/glsl.h"

#include <cmath>
#include <glm/geometric.hpp>

namespace chiaro::glsl {
#include "common/disk_ao.glsl"
} // namespace chiaro::glsl

namespace chiaro {

/// How much of a parent at distance d stands for its subtree (common/disk_ao.glsl's
/// diskParentShare, which the GPU's walk calls too).
inline float parentShare(float d, const DiskTree::Node& node, const DiskHierarchyParams& h) {
    return glsl::diskParentShare(d, node.boundRadius, node.area * 0.31830988618f, h.epsilon,
                                 h.blendZone);
}

/// Calls `use(node, share)` for every node that stands for part of the scene seen from p:
/// each leaf reached, and each parent used whole or within its blend zone, `share` the
/// product of the blend weights on the way down (1 for a node used whole). Nodes of no
/// area are skipped, and so is what lies farther from p than `maxDistance` (the AO's max
/// distance): a node whose reach (`reach`, per node: how far its elements extend from its
/// centre; null: the bound of the centres for a parent, 0 for a leaf, as for disks, which are
/// cut at their centre) lies wholly beyond it; a parent is used whole only when it lies
/// wholly within it, and opened otherwise.
template <class Use>
void walkDiskTree(const DiskTree& tree, glm::vec3 p, const DiskHierarchyParams& h,
                  float maxDistance, const float* reach, Use&& use) {
    const std::vector<DiskTree::Node>& nodes = tree.nodes;
    if (nodes.empty()) return;
    struct Item {
        int node;
        float weight;
    };
    Item stack[glsl::kDiskTreeStack]; // as the GPU's walk
    int top = 0;
    stack[top++] = {0, 1.0f};
    while (top > 0) {
        const Item it = stack[--top];
        const DiskTree::Node& node = nodes[std::size_t(it.node)];
        if (node.area <= 0.0f) continue;
        const float d = glm::length(node.position - p);
        const bool leaf = node.element >= 0;
        const float r = reach ? reach[it.node] : leaf ? 0.0f : node.boundRadius;
        if (d - r > maxDistance) continue;
        if (leaf) {
            use(it.node, it.weight);
            continue;
        }
        const float parent = d + r <= maxDistance ? parentShare(d, node, h) : 0.0f;
        if (parent > 0.0f) use(it.node, parent * it.weight);
        if (parent < 1.0f && top + 2 <= glsl::kDiskTreeStack) {
            const float child = it.weight * (1.0f - parent);
            const int left = it.node + 1;
            stack[top++] = {left, child};
            stack[top++] = {nodes[std::size_t(left)].skip, child}; // the right child
        }
    }
}

} // namespace chiaro
