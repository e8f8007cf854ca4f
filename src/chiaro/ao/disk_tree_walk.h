#pragma once
// The walk of a disk tree (disks.h's DiskTree) from one receiver, shared by the tree's AO
// (vertex disks and triangle leaves) and its indirect light (disk_light.h), in the order the
// GPU's walk (shaders/passes/disks/disk_ao_tree.comp) keeps too. Internal to chiaro/ao.
#include "chiaro/ao/disks.h"

#include <cmath>
#include <glm/geometric.hpp>

namespace chiaro {

/// How much of a parent at distance d stands for its subtree: 1 from ε of its radii
/// sqrt(A/π) on, 0 nearer (its children are visited instead), a ramp within ±blendZone of
/// that distance. A node holding the receiver (d within the bound of its centres) is always
/// opened.
inline float parentShare(float d, const DiskTree::Node& node, const DiskHierarchyParams& h) {
    if (d <= node.boundRadius) return 0.0f;
    const float far = h.epsilon * std::sqrt(node.area * 0.31830988618f);
    if (d >= far * (1.0f + h.blendZone)) return 1.0f;
    if (d > far * (1.0f - h.blendZone))
        return (d - far * (1.0f - h.blendZone)) / (2.0f * h.blendZone * far);
    return 0.0f;
}

/// Calls `use(node, share)` for every node that stands for part of the scene seen from p:
/// each leaf reached, and each parent used whole or within its blend zone, `share` the
/// product of the blend weights on the way down (1 for a node used whole). Nodes of no
/// area are skipped.
template <class Use>
void walkDiskTree(const DiskTree& tree, glm::vec3 p, const DiskHierarchyParams& h, Use&& use) {
    const std::vector<DiskTree::Node>& nodes = tree.nodes;
    if (nodes.empty()) return;
    struct Item {
        int node;
        float weight;
    };
    Item stack[128]; // a median-split tree of n elements is log2(n) + 1 deep
    int top = 0;
    stack[top++] = {0, 1.0f};
    while (top > 0) {
        const Item it = stack[--top];
        const DiskTree::Node& node = nodes[std::size_t(it.node)];
        if (node.area <= 0.0f) continue;
        if (node.element >= 0) {
            use(it.node, it.weight);
            continue;
        }
        const float parent = parentShare(glm::length(node.position - p), node, h);
        if (parent > 0.0f) use(it.node, parent * it.weight);
        if (parent < 1.0f && top + 2 <= 128) {
            const float child = it.weight * (1.0f - parent);
            const int left = it.node + 1;
            stack[top++] = {left, child};
            stack[top++] = {nodes[std::size_t(left)].skip, child}; // the right child
        }
    }
}

} // namespace chiaro
