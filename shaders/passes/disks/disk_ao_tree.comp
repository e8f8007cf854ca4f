// Disk AO on the GPU through the tree, one pass (chiaro/ao/disks.h's diskAoHierarchy): one
// invocation per receiver walks the tree from the root with a stack, in the CPU's order, a
// parent standing for its subtree from ε of its radii on, blended with its children within
// ±blend of that distance, through the same terms (common/disk_ao.glsl). O(n log n) per
// pass instead of the brute force's O(n²). Pass k > 1 weighs each node by its elements'
// pass k−1 accessibility (diskTreeWeights, on the CPU).
#include "common/disk_ao.glsl"

layout(local_size_x = 64) in;
// The receivers: two vec4 per element, (position, A / π), (normal, 0).
layout(std430, binding = 0) readonly buffer Elements { vec4 uElements[]; };
// The nodes, depth first: (position, A / π), (normal, bound radius).
layout(std430, binding = 1) readonly buffer Nodes { vec4 uNodes[]; };
// Per node: (skip, element): the index after its subtree, a leaf's element or -1.
layout(std430, binding = 2) readonly buffer Links { ivec2 uLinks[]; };
layout(std430, binding = 3) readonly buffer Weights { float uWeights[]; };
layout(std430, binding = 4) writeonly buffer Out { float uOut[]; };
uniform int uCount;
uniform int uTerm; // 0: the shadow term, 1: the form factor
uniform float uEpsilon, uBlendZone;

const int kStack = 64; // a median-split tree of n elements is log2(n) + 1 deep

float diskTerm(vec3 v, vec3 n, vec3 emitterNormal, float areaOverPi) {
    return uTerm == 0 ? diskShadow(v, n, emitterNormal, areaOverPi)
                      : diskFormFactor(v, n, emitterNormal, areaOverPi);
}

void main() {
    const int r = int(gl_GlobalInvocationID.x);
    if (r >= uCount) return;
    const vec3 p = uElements[2 * r].xyz, n = uElements[2 * r + 1].xyz;
    float occlusion = 0.0f;
    int stackNode[kStack];
    float stackWeight[kStack];
    int top = 0;
    stackNode[top] = 0;
    stackWeight[top] = 1.0f;
    ++top;
    while (top > 0) {
        --top;
        const int node = stackNode[top];
        const float weight = stackWeight[top];
        const vec4 a = uNodes[2 * node], b = uNodes[2 * node + 1];
        if (a.w <= 0.0f) continue; // no area
        const ivec2 link = uLinks[node];
        const vec3 v = a.xyz - p;
        const float w = weight * uWeights[node];
        if (link.y >= 0) {
            if (link.y != r) occlusion += w * diskTerm(v, n, b.xyz, a.w);
            continue;
        }
        const float d = length(v);
        const float far = uEpsilon * sqrt(a.w);
        float parent = 0.0f; // a node holding the receiver (d <= its bound) is always opened
        if (d > b.w) {
            if (d >= far * (1.0f + uBlendZone))
                parent = 1.0f;
            else if (d > far * (1.0f - uBlendZone))
                parent = (d - far * (1.0f - uBlendZone)) / (2.0f * uBlendZone * far);
        }
        if (parent > 0.0f) occlusion += parent * w * diskTerm(v, n, b.xyz, a.w);
        if (parent < 1.0f && top + 2 <= kStack) {
            const float child = weight * (1.0f - parent);
            stackNode[top] = node + 1;
            stackWeight[top] = child;
            ++top;
            stackNode[top] = uLinks[node + 1].x; // the right child
            stackWeight[top] = child;
            ++top;
        }
    }
    uOut[r] = clamp(1.0f - occlusion, 0.0f, 1.0f);
}
