// The renderer's HDR frame (`hdr`) as the lighting pass writes it and every later pass reads
// it: the passes see cd/m² whatever the texture holds. chiaro::render::HdrTarget (C++) says
// how it is stored and gives these defines to the writer and to every reader:
//   CHIARO_HDR_FORMAT       the image format of a float target (rgba16f, rgba32f, r11f_g11f_b10f)
//   CHIARO_HDR_ENCODING     instead: an encoding of hdr_encodings.glsl (kHdrRgbe8 …), its
//                           texels packed in an R32UI texture (every encoding used is 32-bit)
//   CHIARO_HDR_PARAM        the encoding's parameter (RGBM's range)
//   CHIARO_HDR_PRE_EXPOSED  texels hold cd/m² × hdrPreExposure (HdrTargetBlock)
//   CHIARO_HDR_LARGEST      the largest value a float target holds: the writer clamps to it
// With neither an encoding nor a pre-exposure the reads are plain texelFetch, as before.
//
// Packed texels are decoded one at a time: there is no filtering of an encoded texture (its
// codes do not interpolate), which is why every reader of `hdr` fetches texels.
#ifndef CHIARO_HDR_TARGET_GLSL
#define CHIARO_HDR_TARGET_GLSL

#if defined(CHIARO_HDR_ENCODING) || defined(CHIARO_HDR_PRE_EXPOSED)
// Written by the renderer: the pre-exposure of this frame (the previous frame's exposure, or
// the one a camera cut settled on), then LogLuv24's (u', v') cell rows.
layout(std430, binding = 7) readonly buffer HdrTargetBlock {
    float hdrPreExposure;
    float hdrTargetPad;
    uvec2 hdrLogLuvRows[];
};
#endif

#ifdef CHIARO_HDR_ENCODING
uvec2 hdrLogLuvRow(int row) { return hdrLogLuvRows[row]; }
#include "common/hdr_encodings.glsl"
#define HdrTargetSampler usampler2D
#else
#define HdrTargetSampler sampler2D
#endif

// The multiplier from cd/m² to the stored values.
float hdrTargetScale() {
#ifdef CHIARO_HDR_PRE_EXPOSED
    return hdrPreExposure;
#else
    return 1.0f;
#endif
}

// The texel at `p` in cd/m².
vec3 hdrTargetFetch(HdrTargetSampler t, ivec2 p) {
#ifdef CHIARO_HDR_ENCODING
    vec3 c = hdrDecode(CHIARO_HDR_ENCODING, uvec2(texelFetch(t, p, 0).r, 0u), CHIARO_HDR_PARAM);
#else
    vec3 c = texelFetch(t, p, 0).rgb;
#endif
#ifdef CHIARO_HDR_PRE_EXPOSED
    c /= hdrPreExposure;
#endif
    return c;
}

#ifdef CHIARO_HDR_TARGET_WRITER
// The lighting pass's output, bound to image unit 0.
#ifdef CHIARO_HDR_ENCODING
layout(binding = 0, r32ui) uniform writeonly uimage2D uHdrOut;
#else
layout(binding = 0, CHIARO_HDR_FORMAT) uniform writeonly image2D uHdrOut;
#endif

// Stores `c` (cd/m², not negative) at `p`: pre-exposed, then encoded or clamped to what the
// float format holds (a half float's 65504: the sun's ~1.6e9 cd/m² would be infinite and
// poison the luminance statistics and the bloom).
void hdrTargetStore(ivec2 p, vec3 c) {
    c *= hdrTargetScale();
#ifdef CHIARO_HDR_ENCODING
    imageStore(uHdrOut, p, uvec4(hdrEncode(CHIARO_HDR_ENCODING, c, CHIARO_HDR_PARAM).x, 0u, 0u, 0u));
#else
    imageStore(uHdrOut, p, vec4(min(c, vec3(CHIARO_HDR_LARGEST)), 1.0f));
#endif
}
#endif

#endif
