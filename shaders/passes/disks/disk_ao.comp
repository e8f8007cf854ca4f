// Disk AO on the GPU, one pass of the brute force (chiaro/ao/disks.h's diskAoBruteForce):
// one invocation per receiver, every emitter streamed through shared memory in tiles of the
// work-group size (the n-body pattern), in the CPU's order, through the same terms
// (common/disk_ao.glsl). Pass k > 1 weighs each emitter by its own pass k−1 accessibility.
#include "common/disk_ao.glsl"

layout(local_size_x = 128) in;
// Two vec4 per element: (position, A / π), (normal, 0).
layout(std430, binding = 0) readonly buffer Elements { vec4 uElements[]; };
layout(std430, binding = 1) readonly buffer Weights { float uWeights[]; };
layout(std430, binding = 2) writeonly buffer Out { float uOut[]; };
uniform int uCount;
uniform int uTerm;     // 0: the shadow term, 1: the form factor
uniform int uWeighted; // 0 in pass 1
uniform float uMaxDistance2; // the max distance squared: farther elements cast nothing

shared vec4 sPosition[128]; // xyz, A / π
shared vec4 sNormal[128];   // xyz, weight

void main() {
    const int r = int(gl_GlobalInvocationID.x), lane = int(gl_LocalInvocationID.x);
    const bool receiving = r < uCount;
    vec3 p = vec3(0.0f), n = vec3(0.0f);
    if (receiving) {
        p = uElements[2 * r].xyz;
        n = uElements[2 * r + 1].xyz;
    }
    float occlusion = 0.0f;
    for (int base = 0; base < uCount; base += 128) {
        const int s = base + lane;
        if (s < uCount) {
            sPosition[lane] = uElements[2 * s];
            sNormal[lane] = vec4(uElements[2 * s + 1].xyz, uWeighted != 0 ? uWeights[s] : 1.0f);
        } else {
            sPosition[lane] = vec4(0.0f);
            sNormal[lane] = vec4(0.0f);
        }
        barrier();
        const int m = min(128, uCount - base);
        for (int k = 0; k < m; ++k) {
            if (base + k == r || sPosition[k].w <= 0.0f) continue;
            const vec3 v = sPosition[k].xyz - p;
            if (dot(v, v) > uMaxDistance2) continue;
            const float t = uTerm == 0 ? diskShadow(v, n, sNormal[k].xyz, sPosition[k].w)
                                       : diskFormFactor(v, n, sNormal[k].xyz, sPosition[k].w);
            occlusion += t * sNormal[k].w;
        }
        barrier();
    }
    if (receiving) uOut[r] = clamp(1.0f - occlusion, 0.0f, 1.0f);
}
