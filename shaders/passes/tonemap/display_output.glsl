// The tone-mapping passes' last step: a display value in [0, 1] to what the output texture
// holds — the sRGB OETF, or an HDR display's PQ or HLG signal (BT.2020, 1 = peak), or linear
// — with the optional dither of ±½ code. The including shader declares the ToneMapBlock
// (its `tmOutput`) and `uBlueNoise`.
#include "common/color.glsl"
#include "common/dither.glsl"
#include "common/hdr_display.glsl"

vec3 encodeDisplay(vec3 d, ivec2 p) {
    if (tmOutput.signal == kSignalSrgb) d = srgbOetf(d);
    if (tmOutput.signal >= kSignalPq) {
        vec3 nits = bt709ToBt2020(clamp(d, 0.0f, 1.0f)) * tmOutput.peakNits;
        d = tmOutput.signal == kSignalPq
                ? vec3(pqEncode(nits.x), pqEncode(nits.y), pqEncode(nits.z))
                : hlgEncodeDisplay(nits, tmOutput.peakNits);
    }
    // The store rounds to the nearest code; a threshold offset of ±½ code dithers it.
    if (tmOutput.dither != kDitherNone) {
        float t = tmOutput.dither == kDitherOrdered ? bayer8(p.x, p.y)
                                                    : texelFetch(uBlueNoise, p & 63, 0).r;
        d = clamp(d + (t - 0.5f) * tmOutput.codeStep, 0.0f, 1.0f);
    }
    return d;
}
