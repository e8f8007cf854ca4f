// Durand on the GPU, step 1: each pixel's ln intensity l = ln I (I = durandIntensity; a
// black pixel stores -3e38, which the later steps raise to the frame's floor) into uL, and
// the frame's smallest positive and largest intensity, reduced per work-group in shared
// memory and then with one atomic per group into DurandFrame.
#include "common/durand_params.glsl"
#include "common/hdr_target.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform HdrTargetSampler uHdr;
layout(binding = 1, r32f) uniform writeonly image2D uL;
layout(std140, binding = 1) uniform DurandBlock { DurandGridParams grid; };
#include "passes/tonemap/durand_frame.glsl"

shared uint sNegMin, sMax;

void main() {
    if (gl_LocalInvocationIndex == 0u) sNegMin = 0u, sMax = 0u;
    barrier();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x < grid.width && p.y < grid.height) {
        vec3 c = max(hdrTargetFetch(uHdr, p), vec3(0.0f));
        float I = durandIntensity(c.r, c.g, c.b);
        imageStore(uL, p, vec4(I > 0.0f ? log(I) : -3.0e38f));
        if (I > 0.0f) {
            uint bits = floatBitsToUint(min(I, 3.0e38f)); // no infinity
            atomicMax(sNegMin, 0x7f800000u - bits);
            atomicMax(sMax, bits);
        }
    }
    barrier();
    if (gl_LocalInvocationIndex == 0u && sMax != 0u) {
        atomicMax(negMinIntensityBits, sNegMin);
        atomicMax(maxIntensityBits, sMax);
    }
}
