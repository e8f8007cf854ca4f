// Reinhard local, step 1: the scaled luminance L = a / Lav · 2^EV · Lw of every pixel (eq. 2),
// with the frame's exposure resolved as the global Reinhard curve's (frame_exposure.glsl),
// and its half-resolution copy (2×2 box averages, edge pixels repeated) for the wide scales.
#include "common/color.glsl"
#include "common/tone_curves.glsl"
#include "common/global_tone_map.glsl"
#include "common/tonemap_params.glsl"
#include "common/luminance_layout.glsl"
#include "common/hdr_target.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform HdrTargetSampler uHdr;
layout(binding = 1, r32f) uniform writeonly image2D uL;

layout(std140, binding = 0) uniform ToneMapBlock {
    GlobalCurve curve;
    FrameLuminance frame;
    ToneMapOutput tmOutput;
};
#include "passes/tonemap/frame_exposure.glsl"

void main() {
    GlobalExposure e = frameExposure();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = textureSize(uHdr, 0);
    if (p.x >= size.x || p.y >= size.y) return;
    imageStore(uL, p, vec4(e.scale * luminance(max(hdrTargetFetch(uHdr, p), vec3(0.0f)))));
}
