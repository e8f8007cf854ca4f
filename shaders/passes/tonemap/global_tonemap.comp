// Tone mapping as a post-process: HDR scene colour (any float format, or the renderer's `hdr`
// in any HdrTarget: hdr_target.glsl) to display-encoded 8-bit, through one of the global
// operators of shaders/common/global_tone_map.glsl. The curve's exposure is resolved here per frame by exposureScale() — the function the CPU
// operators call — from the block's frame luminance or from the GPU's measurement and
// adaptation buffers. Rows are in image order (row 0 = top), as uploaded.
#include "common/color.glsl"
#include "common/tone_curves.glsl"
#include "common/global_tone_map.glsl"
#include "common/dither.glsl"
#include "common/tonemap_params.glsl"
#include "common/blue_shift.glsl"
#include "common/luminance_layout.glsl"
#include "common/hdr_target.glsl"
#include "common/hdr_display.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform HdrTargetSampler uHdr;
#ifdef CHIARO_DISPLAY_16 // an HDR display's PQ or HLG signal
layout(binding = 1, rgba16) uniform writeonly image2D uOut;
#else
layout(binding = 1, rgba8) uniform writeonly image2D uOut;
#endif
layout(binding = 2) uniform sampler2D uBlueNoise; // R32F 64×64, chiaro::blueNoise64()

layout(std140, binding = 0) uniform ToneMapBlock {
    GlobalCurve curve;
    FrameLuminance frame;
    ToneMapOutput tmOutput;
};
#include "passes/tonemap/display_output.glsl"

// The exposure is one value per frame: one invocation per work-group resolves it.
#include "passes/tonemap/frame_exposure.glsl"

void main() {
    GlobalExposure e = frameExposure();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = textureSize(uHdr, 0);
    if (p.x >= size.x || p.y >= size.y) return;
    vec3 c = max(hdrTargetFetch(uHdr, p), vec3(0.0f));
    if (tmOutput.blueShift != 0) c = blueShift(c, sAdaptedNits);
    vec3 d = globalToneMap(curve.op, c, e.scale, curve.saturation, e.whiteSq, e.lwMax, curve.bias,
                           e.ldScale);
    d = encodeDisplay(d, p);
    imageStore(uOut, p, vec4(d, 1.0f));
}
