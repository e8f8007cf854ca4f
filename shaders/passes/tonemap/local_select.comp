// Reinhard local, the last step (Reinhard et al. 2002, eq. 7 and 9, as the CPU operator of
// tonemap/reinhard_local.h): for scales i = 0.., V = (V1 - V2) / (2^phi a / s^2 + V1) with
// V1, V2 the blurs of scales i and i+1; the first scale with |V| > epsilon (else the last)
// gives Ld = L / (1 + V1), applied through the colour (C / Lw)^s Ld; then the display
// encoding. Blurs of the wide scales are at half resolution and read back bilinearly, the
// full-resolution pixel x at (x + 0.5) / 2 - 0.5 (edges repeated), as the CPU upsamples them.
#include "common/color.glsl"
#include "common/tone_curves.glsl"
#include "common/global_tone_map.glsl"
#include "common/tonemap_params.glsl"
#include "common/blue_shift.glsl"
#include "common/luminance_layout.glsl"
#include "common/hdr_target.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform HdrTargetSampler uHdr;
#ifdef CHIARO_DISPLAY_16
layout(binding = 1, rgba16) uniform writeonly image2D uOut;
#else
layout(binding = 1, rgba8) uniform writeonly image2D uOut;
#endif
layout(binding = 2) uniform sampler2D uBlueNoise;
const int kMaxBlurs = 13;
layout(binding = 3) uniform sampler2D uBlur[kMaxBlurs]; // units 3 .. 15

layout(std140, binding = 0) uniform ToneMapBlock {
    GlobalCurve curve;
    FrameLuminance frame;
    ToneMapOutput tmOutput;
};
layout(std140, binding = 1) uniform LocalBlock {
    int scales;      // blurs = scales + 1
    int halfMask;    // bit i: blur i is at half resolution
    float twoPowPhi; // 2^phi
    float epsilon;
};
#include "passes/tonemap/display_output.glsl"
#include "passes/tonemap/frame_exposure.glsl"

float blurAt(int i, ivec2 p, ivec2 full) {
    if ((halfMask & (1 << i)) == 0) return texelFetch(uBlur[i], p, 0).r;
    ivec2 hs = textureSize(uBlur[i], 0);
    vec2 f = clamp((vec2(p) + 0.5f) * 0.5f - 0.5f, vec2(0.0f), vec2(hs - 1));
    ivec2 a = ivec2(f), b = min(a + 1, hs - 1);
    float ty = f.y - float(a.y);
    float r0a = texelFetch(uBlur[i], ivec2(a.x, a.y), 0).r, r1a = texelFetch(uBlur[i], ivec2(a.x, b.y), 0).r;
    float r0b = texelFetch(uBlur[i], ivec2(b.x, a.y), 0).r, r1b = texelFetch(uBlur[i], ivec2(b.x, b.y), 0).r;
    float la = r0a + ty * (r1a - r0a), lb = r0b + ty * (r1b - r0b);
    float tx = f.x - float(a.x);
    return la + tx * (lb - la);
}

void main() {
    GlobalExposure e = frameExposure();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = textureSize(uHdr, 0);
    if (p.x >= size.x || p.y >= size.y) return;
    vec3 c = max(hdrTargetFetch(uHdr, p), vec3(0.0f));
    if (tmOutput.blueShift != 0) c = blueShift(c, sAdaptedNits);
    // The key a: the curve's scale is a / Lav · 2^EV (exposureScale, the global Reinhard's).
    float numerator = twoPowPhi * e.scale * sAdapted / curve.exposure;
    float v1 = blurAt(0, p, size), chosen = 0.0f, done = 0.0f;
    float s = 1.0f;
    for (int i = 0; i < scales; ++i) {
        float v2 = blurAt(i + 1, p, size);
        float bias = numerator / (s * s);
        float contrast = (abs(v1 - v2) > epsilon * (bias + v1) || i == scales - 1) ? 1.0f : 0.0f;
        float take = (1.0f - done) * contrast;
        chosen += take * (v1 - chosen);
        done += take;
        v1 = v2;
        s *= 1.6f;
    }
    float Lw = luminance(c);
    float Ld = e.scale * Lw / (1.0f + chosen);
    vec3 d = curve.saturation == 1.0f ? c * (e.scale / (1.0f + chosen))
                                      : (Lw > 0.0f ? pow(c / Lw, vec3(curve.saturation)) * Ld
                                                   : vec3(0.0f));
    d = clamp(d, 0.0f, 1.0f);
    d = encodeDisplay(d, p);
    imageStore(uOut, p, vec4(d, 1.0f));
}
