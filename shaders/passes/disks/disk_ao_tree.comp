// Disk AO on the GPU through the tree, one pass (chiaro/ao/disks.h's diskAoHierarchy): one
// invocation per receiver walks the tree (common/disk_tree_walk.glsl, in the CPU's order and
// level of detail) through the same terms (common/disk_ao.glsl). O(n log n) per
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
uniform float uMaxDistance; // occluders farther away cast nothing (FLT_MAX: none)

float diskTerm(vec3 v, vec3 n, vec3 emitterNormal, float areaOverPi) {
    return uTerm == 0 ? diskShadow(v, n, emitterNormal, areaOverPi)
                      : diskFormFactor(v, n, emitterNormal, areaOverPi);
}

// The receiver and what it gathers, for diskTreeUse.
vec3 gPosition = vec3(0.0f), gNormal = vec3(0.0f);
int gReceiver = -1;
float gOcclusion = 0.0f;

void diskTreeUse(int node, int element, float share) {
    if (element == gReceiver) return;
    const vec4 a = uNodes[2 * node];
    gOcclusion += share * uWeights[node] * diskTerm(a.xyz - gPosition, gNormal, uNodes[2 * node + 1].xyz, a.w);
}

// Disks are cut at their centre: a leaf reaches 0, a parent the bound of its centres.
float diskTreeReach(int node, bool leaf) {
    return leaf ? 0.0f : uNodes[2 * node + 1].w;
}

#include "common/disk_tree_walk.glsl"

void main() {
    const int r = int(gl_GlobalInvocationID.x);
    if (r >= uCount) return;
    gPosition = uElements[2 * r].xyz;
    gNormal = uElements[2 * r + 1].xyz;
    gReceiver = r;
    gOcclusion = 0.0f;
    walkDiskTree(gPosition, uEpsilon, uBlendZone, uMaxDistance);
    uOut[r] = clamp(1.0f - gOcclusion, 0.0f, 1.0f);
}
