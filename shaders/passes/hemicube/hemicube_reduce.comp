// Hemicube AO, the reduction: one work group per point sums its block's delta form factors
// (common/hemicube.glsl), the open ones and those that saw a back face, in shared memory;
// hemicubeReduce (chiaro/ao/hemicube.h) is its CPU reference.
#include "common/hemicube.glsl"

layout(local_size_x = 64) in;
layout(binding = 0) uniform sampler2D uAtlas; // R32F distances
// Per point: (accessibility, back-facing share, 0, 0) and the open texels' form-factor-
// weighted direction (tangent, bitangent, normal coordinates; not normalised).
layout(std430, binding = 1) writeonly buffer Out { vec4 uOut[]; };
uniform int uResolution;
uniform int uBlocksPerRow;
uniform int uFirst;        // the batch's first point, into uOut
uniform float uMaxDistance;

shared vec3 sSum[64];
shared vec3 sBent[64];

void main() {
    const int point = int(gl_WorkGroupID.x), lane = int(gl_LocalInvocationID.x);
    const int res = uResolution;
    const ivec2 origin = ivec2((point % uBlocksPerRow) * 3 * res, (point / uBlocksPerRow) * res);
    vec3 s = vec3(0.0f); // open, back, total
    vec3 bent = vec3(0.0f);
    for (int k = lane; k < 3 * res * res; k += 64) {
        HemicubeTexel t = hemicubeTexel(k, res);
        float w = hemicubeTexelWeight(t.face, t.i, t.j, res);
        float d = texelFetch(uAtlas, origin + t.block, 0).r;
        s.z += w;
        if (hemicubeOpen(d, uMaxDistance)) {
            s.x += w;
            bent += w * hemicubeTexelDirection(t.face, t.i, t.j, res);
        } else if (d < 0.0f) {
            s.y += w;
        }
    }
    sSum[lane] = s;
    sBent[lane] = bent;
    barrier();
    for (int stride = 32; stride > 0; stride >>= 1) {
        if (lane < stride) {
            sSum[lane] += sSum[lane + stride];
            sBent[lane] += sBent[lane + stride];
        }
        barrier();
    }
    if (lane == 0) {
        uOut[2 * (uFirst + point)] = vec4(sSum[0].xy / sSum[0].z, 0.0f, 0.0f);
        uOut[2 * (uFirst + point) + 1] = vec4(sBent[0], 0.0f);
    }
}
