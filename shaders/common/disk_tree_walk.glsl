// The walk of a disk tree on the GPU (chiaro/ao/disk_tree_walk.h's walkDiskTree, in the same
// order, through the same level of detail, common/disk_ao.glsl's diskParentShare): from the
// root with a stack, every leaf reached and every parent used whole or within its blend zone
// is handed to the includer's
//     void diskTreeUse(int node, int element, float share);
// (element: a leaf's, -1 for a parent; share: the product of the blend weights on the way
// down). What lies farther from p than maxDistance is skipped: a node whose reach (the
// includer's `float diskTreeReach(int node, bool leaf)`: how far its elements extend from its
// centre) lies wholly beyond it; a parent is used whole only when it lies wholly within it,
// opened otherwise (as on the CPU).
// The includer declares it, and the tree's buffers, before including this file:
//     uNodes  two vec4 per node, depth first: (position, A / π), (normal, bound radius)
//     uLinks  one ivec2 per node: (skip: the index after its subtree, element or -1)
// (render/disk_ao_pass.h's packDiskTree fills both).
#ifndef CHIARO_DISK_TREE_WALK_GLSL
#define CHIARO_DISK_TREE_WALK_GLSL

void walkDiskTree(vec3 p, float epsilon, float blendZone, float maxDistance) {
    int stackNode[kDiskTreeStack];
    float stackWeight[kDiskTreeStack];
    int top = 0;
    stackNode[top] = 0;
    stackWeight[top] = 1.0f;
    ++top;
    while (top > 0) {
        --top;
        const int node = stackNode[top];
        const float weight = stackWeight[top];
        const vec4 a = uNodes[2 * node];
        if (a.w <= 0.0f) continue; // no area
        const ivec2 link = uLinks[node];
        const float d = length(a.xyz - p);
        const float reach = diskTreeReach(node, link.y >= 0);
        if (d - reach > maxDistance) continue;
        if (link.y >= 0) {
            diskTreeUse(node, link.y, weight);
            continue;
        }
        const float parent = d + reach <= maxDistance
                                 ? diskParentShare(d, uNodes[2 * node + 1].w, a.w, epsilon, blendZone)
                                 : 0.0f;
        if (parent > 0.0f) diskTreeUse(node, -1, parent * weight);
        if (parent < 1.0f && top + 2 <= kDiskTreeStack) {
            const float child = weight * (1.0f - parent);
            stackNode[top] = node + 1;
            stackWeight[top] = child;
            ++top;
            stackNode[top] = uLinks[node + 1].x; // the right child
            stackWeight[top] = child;
            ++top;
        }
    }
}

#endif
