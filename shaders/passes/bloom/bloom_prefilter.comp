// Bloom, step 1: the bright part of the HDR frame at half resolution. With a threshold T
// (cd/m², from the adapted luminance) and a soft knee, B = max(L - T, 0)/L · colour, so
// B is the energy that will be spread. Two filters into mip 0 of the bloom chain:
//  - box: the 2×2 mean (uBloom.downsample 0);
//  - 13-tap (Jimenez 2014, "Next generation post processing in Call of Duty: Advanced
//    Warfare"): five 2×2 box groups, the centre one weighted 1/2 and the four corner ones
//    1/8, each group's texels bright-passed before they are averaged; with the Karis
//    average (uBloom.downsample 2) each group is also weighted by 1/(1 + L/T), L its mean's
//    luminance, so a single firefly pixel cannot flash a whole bloom level. Box and 13-tap
//    keep energy; the Karis average gives up some at bright edges, which is its purpose.
#include "passes/bloom/bright_pass.glsl"
#include "common/hdr_target.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform HdrTargetSampler uHdr;
layout(binding = 0, rgba16f) uniform writeonly image2D uOut;

vec3 bright(ivec2 q, float threshold) {
    ivec2 last = textureSize(uHdr, 0) - 1;
    return brightPart(max(hdrTargetFetch(uHdr, clamp(q, ivec2(0), last)), vec3(0.0f)),
                      threshold, uBloom.knee);
}
// The mean of the 2×2 texels whose shared corner is `corner` (texel-edge coordinates).
vec3 group(ivec2 corner, float t) {
    return 0.25f * (bright(corner + ivec2(-1, -1), t) + bright(corner + ivec2(0, -1), t) +
                    bright(corner + ivec2(-1, 0), t) + bright(corner, t));
}

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uOut);
    if (p.x >= size.x || p.y >= size.y) return;
    float t = bloomThreshold();
    ivec2 c = 2 * p + ivec2(1); // the corner at the centre of this texel's 2×2 source block
    if (uBloom.downsample == 0) {
        imageStore(uOut, p, vec4(group(c, t), 1.0f));
        return;
    }
    // The 13 taps as 5 groups of 4 bilinear taps at corners ±1 and ±2 texels around c.
    vec3 g[5];
    g[0] = 0.25f * (group(c + ivec2(-1, -1), t) + group(c + ivec2(1, -1), t) +
                    group(c + ivec2(-1, 1), t) + group(c + ivec2(1, 1), t));
    g[1] = 0.25f * (group(c + ivec2(-2, -2), t) + group(c + ivec2(0, -2), t) +
                    group(c + ivec2(-2, 0), t) + group(c, t));
    g[2] = 0.25f * (group(c + ivec2(0, -2), t) + group(c + ivec2(2, -2), t) + group(c, t) +
                    group(c + ivec2(2, 0), t));
    g[3] = 0.25f * (group(c + ivec2(-2, 0), t) + group(c, t) + group(c + ivec2(-2, 2), t) +
                    group(c + ivec2(0, 2), t));
    g[4] = 0.25f * (group(c, t) + group(c + ivec2(2, 0), t) + group(c + ivec2(0, 2), t) +
                    group(c + ivec2(2, 2), t));
    float k[5] = float[5](0.5f, 0.125f, 0.125f, 0.125f, 0.125f);
    vec3 sum = vec3(0.0f);
    float weight = 0.0f;
    for (int i = 0; i < 5; ++i) {
        float w = k[i];
        if (uBloom.downsample == 2)
            w /= 1.0f + dot(g[i], vec3(0.2126f, 0.7152f, 0.0722f)) / max(t, 1e-6f);
        sum += w * g[i];
        weight += w;
    }
    imageStore(uOut, p, vec4(sum / weight, 1.0f));
}
