// Glare, step 1: the bright part of the HDR frame at quarter resolution (4×4 box mean of
// w · colour, w the HDRLighting bright-pass weight), the source of the star and the ghosts.
#include "passes/glare/glare_common.glsl"
#include "common/hdr_target.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform HdrTargetSampler uHdr;
layout(binding = 0, rgba16f) uniform writeonly image2D uOut;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uOut);
    if (p.x >= size.x || p.y >= size.y) return;
    ivec2 src = textureSize(uHdr, 0);
    float la = glareAdapted();
    vec3 sum = vec3(0.0f);
    int n = 0;
    for (int dy = 0; dy < 4; ++dy)
        for (int dx = 0; dx < 4; ++dx) {
            ivec2 q = 4 * p + ivec2(dx, dy);
            if (q.x >= src.x || q.y >= src.y) continue;
            vec3 c = max(hdrTargetFetch(uHdr, q), vec3(0.0f));
            sum += c * glareBrightWeight(c, la, uGlare);
            ++n;
        }
    imageStore(uOut, p, vec4(sum / float(max(n, 1)), 1.0f));
}
