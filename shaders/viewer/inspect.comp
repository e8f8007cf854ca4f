// The viewer's resource inspector: any texture of the frame graph drawn as an 8-bit picture
// a person can read. Modes: 0 raw (an 8-bit display target as it is), 1 grey (channel
// `uChannel` from uLo..uHi; depth, AO, view depth), 2 false colour of log10 luminance over
// uLo..uHi decades (the HDR targets in cd/m²), 3 normals (octahedral G-buffer normals as
// 0.5 + 0.5 n), 4 colour (linear RGB × uLo, sRGB-encoded), 5 heat (|value| on 0..uHi,
// black→red→yellow→white: error maps). Row order as in the source (GL's, bottom first).
#include "common/color.glsl"
#include "common/lighting.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
#ifdef CHIARO_INSPECT_HDR_TARGET // the renderer's `hdr`, packed or pre-exposed: in cd/m²
#include "common/hdr_target.glsl"
layout(binding = 0) uniform HdrTargetSampler uSrc;
vec4 fetchSource(ivec2 p) { return vec4(hdrTargetFetch(uSrc, p), 1.0); }
#else
layout(binding = 0) uniform sampler2D uSrc;
vec4 fetchSource(ivec2 p) { return texelFetch(uSrc, p, 0); }
#endif
layout(binding = 0, rgba8) uniform writeonly image2D uOut;
uniform int uMode;
uniform int uChannel;
uniform float uLo;
uniform float uHi;

// Five stops, blue (low) .. red (high): the usual false-colour ramp of luminance meters.
vec3 falseColour(float t) {
    t = clamp(t, 0.0, 1.0) * 4.0;
    const vec3 c[5] = vec3[5](vec3(0.05, 0.05, 0.5), vec3(0.0, 0.6, 1.0), vec3(0.1, 0.8, 0.2),
                              vec3(1.0, 0.9, 0.0), vec3(0.9, 0.1, 0.05));
    int i = min(int(t), 3);
    return mix(c[i], c[i + 1], t - float(i));
}

vec3 heat(float t) {
    t = clamp(t, 0.0, 1.0) * 3.0;
    return vec3(clamp(t, 0.0, 1.0), clamp(t - 1.0, 0.0, 1.0), clamp(t - 2.0, 0.0, 1.0));
}

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uOut);
    if (p.x >= size.x || p.y >= size.y) return;
    vec4 v = fetchSource(p);
    vec3 c;
    if (uMode == 0) {
        c = v.rgb;
    } else if (uMode == 1) {
        c = vec3(clamp((v[uChannel] - uLo) / max(uHi - uLo, 1e-30), 0.0, 1.0));
    } else if (uMode == 2) {
        float y = dot(v.rgb, vec3(0.2126, 0.7152, 0.0722));
        c = y > 0.0 ? falseColour((log(y) / log(10.0) - uLo) / max(uHi - uLo, 1e-6))
                    : vec3(0.0);
    } else if (uMode == 3) {
        c = (v.x == 0.0 && v.y == 0.0) ? vec3(0.0) : 0.5 + 0.5 * octDecode(v.xy);
    } else if (uMode == 4) {
        c = srgbOetf(clamp(v.rgb * uLo, 0.0, 1.0));
    } else {
        c = heat(abs(v[uChannel]) / max(uHi, 1e-30));
    }
    imageStore(uOut, p, vec4(c, 1.0));
}
