// Depth-aware bilateral blur of the AO (the lecture's "blur the AO map before use"),
// separable: once along x, once along y. Gaussian spatial weights (sigma = radius / 2)
// times a depth weight that falls to 0 where a neighbour's linear depth differs from the
// centre's by more than uDepthSigma of it: the blur smooths noise within a surface and
// never carries AO across a depth discontinuity. With CHIARO_BLUR_RGBA the same filter
// runs on four channels (GTAO's bent normals, renormalised by their user).
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uSrc;   // AO (or RGBA)
layout(binding = 1) uniform sampler2D uDepth; // linear depth, read at uDepthLevel
#ifdef CHIARO_BLUR_RGBA
layout(binding = 0, rgba16f) uniform writeonly image2D uDst;
#define BlurValue vec4
#define blurFetch(q) texelFetch(uSrc, q, 0)
#define blurStore(p, v) imageStore(uDst, p, v)
#else
layout(binding = 0, r16f) uniform writeonly image2D uDst;
#define BlurValue float
#define blurFetch(q) texelFetch(uSrc, q, 0).r
#define blurStore(p, v) imageStore(uDst, p, vec4(v, 0.0f, 0.0f, 0.0f))
#endif
uniform ivec2 uDirection;
uniform int uRadius;
uniform float uDepthSigma;
uniform int uDepthLevel; // 0; 1 for a half-resolution image (the depth MIP chain's level)

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uDst);
    if (p.x >= size.x || p.y >= size.y) return;
    // The depth level can be a texel smaller than the image (odd sizes at half
    // resolution): clamp into it.
    ivec2 depthMax = textureSize(uDepth, uDepthLevel) - 1;
    float zc = texelFetch(uDepth, min(p, depthMax), uDepthLevel).r;
    float sigma = max(float(uRadius) * 0.5f, 0.5f);
    BlurValue sum = BlurValue(0.0f);
    float weight = 0.0f;
    for (int i = -uRadius; i <= uRadius; ++i) {
        ivec2 q = p + i * uDirection;
        if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) continue;
        float dz = abs(texelFetch(uDepth, min(q, depthMax), uDepthLevel).r - zc) /
                   max(uDepthSigma * zc, 1e-20f);
        float w = exp(-0.5f * float(i * i) / (sigma * sigma)) * max(1.0f - dz, 0.0f);
        sum += w * blurFetch(q);
        weight += w;
    }
    // The centre's own weight is 1 unless its depth is 0 or not finite: keep it then.
    blurStore(p, weight > 0.0f ? sum / weight : blurFetch(p));
}
