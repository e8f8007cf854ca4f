// Volumetric clouds, step 3 of 3: temporal reconstruction. This frame's jittered march is
// blended into the history, reprojected: the clouds are kilometres away, so a texel's
// direction is looked up in the previous frame's camera rotation (its translation does not
// move them). The history is clamped to this frame's 3×3 neighbourhood first, so that what
// moved (a turned camera, a new sun) does not leave ghosts. Without a history (the first
// frame, a cut) the march alone, which then averaged several jittered marches. Texels
// hidden by geometry take no part.
#include "common/cloud_params.glsl"

layout(local_size_x = 8, local_size_y = 8) in;

layout(binding = 0) uniform sampler2D uCurrent;
layout(binding = 1) uniform sampler2D uHistory;
layout(rgba32f, binding = 0) uniform writeonly image2D uOut;
layout(std140, binding = 0) uniform CloudBlock { CloudParams uClouds; };
layout(location = 0) uniform float uBlend; // this frame's weight

void main() {
    ivec2 g = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = uClouds.frame.zw;
    if (any(greaterThanEqual(g, size))) return;
    vec4 c = texelFetch(uCurrent, g, 0);
    // A texel hidden by geometry (T = 2, cloud_march.comp) is kept as it is.
    if (uClouds.frame.y == 0 || c.a > 1.5f) {
        imageStore(uOut, g, c);
        return;
    }
    vec3 dir = cloudTexelDirection(g, size, uClouds.invViewProjection);
    vec4 clip = uClouds.previousViewProjection * vec4(dir, 0.0f); // a point at infinity
    vec2 uv = clip.xy / clip.w * 0.5f + 0.5f;
    if (clip.w <= 0.0f || any(lessThan(uv, vec2(0.0f))) || any(greaterThan(uv, vec2(1.0f)))) {
        imageStore(uOut, g, c);
        return;
    }
    vec4 lo = c, hi = c;
    for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
            vec4 s = texelFetch(uCurrent, clamp(g + ivec2(x, y), ivec2(0), size - 1), 0);
            if (s.a > 1.5f) continue; // hidden: not part of the sky's neighbourhood
            lo = min(lo, s);
            hi = max(hi, s);
        }
    // History that was hidden anywhere in its bilinear footprint has nothing to give.
    vec4 hidden = textureGather(uHistory, uv, 3);
    if (max(max(hidden.x, hidden.y), max(hidden.z, hidden.w)) > 1.5f) {
        imageStore(uOut, g, c);
        return;
    }
    vec4 h = clamp(textureLod(uHistory, uv, 0.0f), lo, hi);
    imageStore(uOut, g, mix(h, c, uBlend));
}
