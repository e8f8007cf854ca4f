// Durand on the GPU, the last step: each pixel through the operator (common/durand.glsl),
//     ln Id = cf (B - B_99') + (l - B) + ln 2^EV,   C_d = (C / I)^s Id,
// then the display encoding. B_99' is the frame's B_99 (a still image, as the CPU operator)
// or, with the renderer's eye adaptation, B_99 + ln(adapted / measured): the base layer is
// anchored where the eye is adapted, so a frame brighter than the eye's state comes out
// brighter until the eye catches up, as the global curves' exposure does. The blue shift
// tints the colour; the base layer is the frame's own.
#include "common/color.glsl"
#include "common/tone_curves.glsl"
#include "common/global_tone_map.glsl"
#include "common/tonemap_params.glsl"
#include "common/blue_shift.glsl"
#include "common/luminance_layout.glsl"
#include "common/hdr_target.glsl"
#include "common/durand_params.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform HdrTargetSampler uHdr;
#ifdef CHIARO_DISPLAY_16
layout(binding = 1, rgba16) uniform writeonly image2D uOut;
#else
layout(binding = 1, rgba8) uniform writeonly image2D uOut;
#endif
layout(binding = 2) uniform sampler2D uBlueNoise;
layout(binding = 3) uniform sampler2D uBase;

layout(std140, binding = 0) uniform ToneMapBlock {
    GlobalCurve curve;
    FrameLuminance frame;
    ToneMapOutput tmOutput;
};
layout(std140, binding = 1) uniform DurandBlock { DurandGridParams grid; };
#include "passes/tonemap/display_output.glsl"
#include "passes/tonemap/frame_exposure.glsl"
#include "passes/tonemap/durand_frame.glsl"

shared float sOffset; // ln 2^EV - cf B_99'

void main() {
    frameExposure(); // the adaptation luminance, for the blue shift and the anchor
    if (gl_LocalInvocationIndex == 0u) {
        // The adaptation pass's own ratio: what the eye is adapted to over what it meters.
        float anchor = 0.0f;
        if (tmOutput.frameSource == kFrameFromBuffers && measuredLuminance > 0.0f &&
            adaptedLuminance > 0.0f)
            anchor = log(adaptedLuminance / measuredLuminance);
        sOffset = log(curve.exposure) - compression * (baseHigh + anchor);
    }
    barrier();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= grid.width || p.y >= grid.height) return;
    vec3 c = max(hdrTargetFetch(uHdr, p), vec3(0.0f));
    DurandRange r = durandRange();
    vec3 d = vec3(0.0f);
    if (!r.empty) {
        float l = log(max(durandIntensity(c.r, c.g, c.b), r.floorL));
        if (tmOutput.blueShift != 0) c = blueShift(c, sAdaptedNits);
        float s = colourSaturation;
        float q = durandLog2Scale(l, texelFetch(uBase, p, 0).r, compression, s, sOffset);
        for (int i = 0; i < 3; ++i) d[i] = c[i] > 0.0f ? min(exp2(s * log2(c[i]) + q), 1.0f) : 0.0f;
    }
    d = encodeDisplay(d, p);
    imageStore(uOut, p, vec4(d, 1.0f));
}
