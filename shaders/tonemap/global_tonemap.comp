// Tone mapping as a post-process: HDR scene colour (any float format) to display-encoded
// 8-bit, through one of the global operators of shaders/common/global_tone_map.glsl.
// Rows are in image order (row 0 = top), as uploaded; nothing here depends on it.
#include "common/color.glsl"
#include "common/tone_curves.glsl"
#include "common/global_tone_map.glsl"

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

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = textureSize(uHdr, 0);
    if (p.x >= size.x || p.y >= size.y) return;
    vec3 c = max(texelFetch(uHdr, p, 0).rgb, vec3(0.0f));
    vec3 d = globalToneMap(uOp, c, uScale, uSaturation, uWhiteSq, uLwMax, uBias, uLdScale);
    if (uSrgb != 0) d = srgbOetf(d);
    imageStore(uOut, p, vec4(d, 1.0f));
}
