// Tone mapping as a post-process: HDR scene colour (any float format) to display-encoded
// 8-bit, through one of the global operators of shaders/common/global_tone_map.glsl.
// Rows are in image order (row 0 = top), as uploaded; nothing here depends on it.
#include "common/color.glsl"
#include "common/tone_curves.glsl"
#include "common/global_tone_map.glsl"
#include "common/luminance_layout.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uHdr;
layout(binding = 1, rgba8) uniform writeonly image2D uOut;

uniform int uOp;
uniform float uScale;
uniform float uSaturation;
uniform float uWhiteSq;
uniform float uLwMax;
uniform float uBias;
uniform float uLdScale;
uniform int uSrgb; // 1: sRGB OETF before quantisation; 0: linear
uniform int uDither; // 0 none, 1 ordered (Bayer 8×8), 2 interleaved gradient noise

// Threshold in [0, 1) for dithering before 8-bit quantisation.
float ditherThreshold(ivec2 p) {
    if (uDither == 1) { // Bayer 8×8 from the bit-interleaved, bit-reversed coordinates
        uint x = uint(p.x) & 7u;
        uint y = uint(p.y) & 7u;
        uint v = x ^ y;
        uint b = ((v & 1u) << 5u) | ((y & 1u) << 4u) | ((v & 2u) << 2u) | ((y & 2u) << 1u) |
                 ((v & 4u) >> 1u) | ((y & 4u) >> 2u);
        return (float(b) + 0.5f) / 64.0f;
    }
    // Jimenez 2014's interleaved gradient noise.
    return fract(52.9829189f * fract(0.06711056f * float(p.x) + 0.00583715f * float(p.y)));
}
// Auto exposure: multiply uScale by the adapted exposure kept on the GPU (no read-back),
// and for Reinhard take Lwhite from the measured high percentile.
uniform int uAutoExposure;
uniform int uAutoWhite;
uniform float uLdmax; // display maximum, cd/m² (Ward 1994, Drago)

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = textureSize(uHdr, 0);
    if (p.x >= size.x || p.y >= size.y) return;
    vec3 c = max(texelFetch(uHdr, p, 0).rgb, vec3(0.0f));
    // The buffers are read only when their flag is set (they may be unbound otherwise).
    float scale = uScale;
    float whiteSq = uWhiteSq;
    float lwMax = uLwMax;
    if (uAutoExposure != 0) {
        // The curves that want the world adaptation luminance itself (the frame is in cd/m²).
        if (uOp == kToneWardContrast) {
            scale = wardContrastScale(adaptedLuminance, uLdmax) / uLdmax;
        } else if (uOp == kToneDrago) {
            scale = 1.0f / adaptedLuminance;
            lwMax = max(maxLuminance / adaptedLuminance, 1e-6f);
        } else {
            scale *= exposure;
        }
    }
    if (uAutoWhite != 0) {
        float white = highLuminance * scale;
        whiteSq = max(white * white, 1.0f);
    }
    vec3 d = globalToneMap(uOp, c, scale, uSaturation, whiteSq, lwMax, uBias, uLdScale);
    if (uSrgb != 0) d = srgbOetf(d);
    // The store rounds to the nearest code; a threshold offset of ±½ code dithers it.
    if (uDither != 0) d = clamp(d + (ditherThreshold(p) - 0.5f) / 255.0f, 0.0f, 1.0f);
    imageStore(uOut, p, vec4(d, 1.0f));
}
