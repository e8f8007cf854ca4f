// Bloom, step 1: the bright part of the HDR frame at half resolution. With a threshold T
// (cd/m², from the adapted luminance) and a soft knee, B = max(L - T, 0)/L · colour, so
// B is the energy that will be spread; 2×2 box average into mip 0 of the bloom chain.
#include "passes/bloom/bright_pass.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uHdr;
layout(binding = 0, rgba16f) uniform writeonly image2D uOut;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uOut);
    if (p.x >= size.x || p.y >= size.y) return;
    ivec2 src = textureSize(uHdr, 0) - 1;
    float threshold = bloomThreshold();
    vec3 sum = vec3(0.0f);
    for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx)
            sum += brightPart(max(texelFetch(uHdr, min(2 * p + ivec2(dx, dy), src), 0).rgb, vec3(0.0f)), threshold, uBloom.knee);
    imageStore(uOut, p, vec4(sum * 0.25f, 1.0f));
}
