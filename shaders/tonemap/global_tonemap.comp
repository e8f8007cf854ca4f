// Tone mapping as a post-process: HDR scene colour (any float format) to display-encoded
// 8-bit, through one of the global operators of shaders/common/global_tone_map.glsl.
// Rows are in image order (row 0 = top), as uploaded; nothing here depends on it.
#include "common/color.glsl"
#include "common/tone_curves.glsl"
#include "common/global_tone_map.glsl"
#include "exposure/luminance_layout.glsl"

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
// Auto exposure: multiply uScale by the adapted exposure kept on the GPU (no read-back),
// and for Reinhard take Lwhite from the measured high percentile.
uniform int uAutoExposure;
uniform int uAutoWhite;
layout(std430, binding = 2) readonly buffer Adaptation {
    float adaptedLuminance;
    float targetLuminance;
    float ev100;
    float exposure;
};

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = textureSize(uHdr, 0);
    if (p.x >= size.x || p.y >= size.y) return;
    vec3 c = max(texelFetch(uHdr, p, 0).rgb, vec3(0.0f));
    // The buffers are read only when their flag is set (they may be unbound otherwise).
    float scale = uScale;
    float whiteSq = uWhiteSq;
    if (uAutoExposure != 0) scale *= exposure;
    if (uAutoWhite != 0) {
        float white = highLuminance * scale;
        whiteSq = max(white * white, 1.0f);
    }
    vec3 d = globalToneMap(uOp, c, scale, uSaturation, whiteSq, uLwMax, uBias, uLdScale);
    if (uSrgb != 0) d = srgbOetf(d);
    imageStore(uOut, p, vec4(d, 1.0f));
}
