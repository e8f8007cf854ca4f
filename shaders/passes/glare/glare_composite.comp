// Glare, composite in cd/m²: out = in + fs · (star − bright) + fg · (ghosts − bright), the
// star and ghosts upsampled from quarter resolution, `bright` the bright-pass part of the
// full-resolution HDR frame: energy is moved from the bright pixels into the streaks and
// ghosts (what streams past the frame's edges leaves it).
#include "passes/glare/glare_common.glsl"
#include "common/hdr_target.glsl"

layout(local_size_x = 8, local_size_y = 8) in;
// The frame so far: `bloomed`, or (CHIARO_GLARE_INPUT_HDR) `hdr` itself, read through uHdr.
layout(binding = 0) uniform sampler2D uIn;
layout(binding = 1) uniform HdrTargetSampler uHdr; // the frame before bloom: its bright part
layout(binding = 2) uniform sampler2D uStar;
layout(binding = 3) uniform sampler2D uGhost;
layout(binding = 0, rgba16f) uniform writeonly image2D uOut;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = textureSize(uHdr, 0);
    if (p.x >= size.x || p.y >= size.y) return;
    vec2 uv = (vec2(p) + 0.5f) / vec2(size);
    vec3 h = max(hdrTargetFetch(uHdr, p), vec3(0.0f));
#ifdef CHIARO_GLARE_INPUT_HDR
    vec3 c = hdrTargetFetch(uHdr, p);
#else
    vec3 c = texelFetch(uIn, p, 0).rgb;
#endif
    vec3 bright = h * glareBrightWeight(h, glareAdapted(), uGlare);
    vec3 star = textureLod(uStar, uv, 0.0f).rgb, ghost = textureLod(uGhost, uv, 0.0f).rgb;
    c += uGlare.starFraction * (star - bright) + uGlare.ghostFraction * (ghost - bright);
    imageStore(uOut, p, vec4(max(c, vec3(0.0f)), 1.0f));
}
