// Bloom as the glare of the eye (--glare spencer): Spencer et al. 1995's photopic PSF
// approximated by the chain. The chain holds the whole frame (no threshold), each level a
// box blur twice as wide as the one before; the PSF's energy within the first level's
// reach stays in the pixel (uCentre), the energy in each next annulus goes to that level
// (uWeights, from spencerEnergyWithin on the CPU, summing with uCentre to 1):
//     out = uCentre · hdr + Σ_l uWeights[l] · level_l
// so the frame's energy is kept.
#include "common/hdr_target.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform HdrTargetSampler uHdr;
layout(binding = 1) uniform sampler2D uChain; // the down chain, levels 0 .. uLevels-1
layout(binding = 0, rgba16f) uniform writeonly image2D uOut;
uniform float uCentre;
uniform float uWeights[12];
uniform int uLevels;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = textureSize(uHdr, 0);
    if (p.x >= size.x || p.y >= size.y) return;
    vec2 uv = (vec2(p) + 0.5f) / vec2(size);
    vec3 c = uCentre * max(hdrTargetFetch(uHdr, p), vec3(0.0f));
    for (int l = 0; l < uLevels; ++l) c += uWeights[l] * textureLod(uChain, uv, float(l)).rgb;
    imageStore(uOut, p, vec4(c, 1.0f));
}
