// Luminance measurement, pass 1 of 2: a few large work-groups stride over the whole
// image (on llvmpipe this ran ~45× faster than one small group per tile), each keeping
// its own sum of ln(delta + L), min/max and a shared-memory histogram of log2 L that is
// merged into the global one once per group.
#include "common/color.glsl"
#include "common/hdr_target.glsl"
#include "common/luminance_layout.glsl"
#include "common/luminance_params.glsl"

layout(std140, binding = 0) uniform LuminanceBlock { LuminanceParams uLuminance; };

layout(local_size_x = 256) in;
layout(binding = 0) uniform HdrTargetSampler uHdr;

shared float sSum[256];
shared uint sBins[kLuminanceBins];

void main() {
    uint lid = gl_LocalInvocationIndex;
    for (uint b = lid; b < uint(kLuminanceBins); b += 256u) sBins[b] = 0u;
    barrier();

    ivec2 size = textureSize(uHdr, 0);
    uint n = uint(size.x * size.y);
    uint stride = gl_NumWorkGroups.x * 256u;
    float sum = 0.0f;
    uint lo = 0x7f800000u; // +inf: positive floats order like their bits
    uint hi = 0u;
    uint positive = 0u;
    for (uint i = gl_GlobalInvocationID.x; i < n; i += stride) {
        ivec2 p = ivec2(int(i % uint(size.x)), int(i / uint(size.x)));
        float L = luminance(max(hdrTargetFetch(uHdr, p), vec3(0.0f)));
        sum += log(uLuminance.delta + L);
        if (L > 0.0f) {
            uint bits = floatBitsToUint(L);
            lo = min(lo, bits);
            hi = max(hi, bits);
            positive += 1u;
            atomicAdd(sBins[luminanceBin(L)], 1u);
        }
    }
    sSum[lid] = sum;
    atomicMin(minBits, lo);
    atomicMax(maxBits, hi);
    atomicAdd(positiveCount, positive);
    barrier();
    for (uint s = 128u; s > 0u; s >>= 1u) { // fixed-order tree: deterministic
        if (lid < s) sSum[lid] += sSum[lid + s];
        barrier();
    }
    if (lid == 0u) partialLogSums[gl_WorkGroupID.x] = sSum[0];
    for (uint b = lid; b < uint(kLuminanceBins); b += 256u)
        if (sBins[b] != 0u) atomicAdd(bins[b], sBins[b]);
}
