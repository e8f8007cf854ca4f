// Bloom, composite in cd/m²: out = hdr + strength · (spread − bright), where `bright` is
// the bright-passed frame and `spread` the same energy after the mip chain's blur. Energy
// is moved, not added: the frame's total luminance does not change.
#include "passes/bloom/bright_pass.glsl"
#include "common/hdr_target.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform HdrTargetSampler uHdr;
layout(binding = 1) uniform sampler2D uChain; // level 0: spread bright part, half resolution
layout(binding = 0, rgba16f) uniform writeonly image2D uOut;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = textureSize(uHdr, 0);
    if (p.x >= size.x || p.y >= size.y) return;
    vec3 c = max(hdrTargetFetch(uHdr, p), vec3(0.0f));
    vec2 uv = (vec2(p) + 0.5f) / vec2(size);
    vec3 spread = textureLod(uChain, uv, 0.0f).rgb;
    imageStore(uOut, p, vec4(c + uBloom.strength * (spread - brightPart(c, bloomThreshold(), uBloom.knee)), 1.0f));
}
