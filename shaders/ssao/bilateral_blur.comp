// Depth-aware bilateral blur of the AO (the lecture's "blur the AO map before use"),
// separable: once along x, once along y. Gaussian spatial weights (sigma = radius / 2)
// times a depth weight that falls to 0 where a neighbour's linear depth differs from the
// centre's by more than uDepthSigma of it: the blur smooths noise within a surface and
// never carries AO across a depth discontinuity.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uSrc;   // AO
layout(binding = 1) uniform sampler2D uDepth; // linear depth
layout(binding = 0, r16f) uniform writeonly image2D uDst;
uniform ivec2 uDirection;
uniform int uRadius;
uniform float uDepthSigma;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uDst);
    if (p.x >= size.x || p.y >= size.y) return;
    float zc = texelFetch(uDepth, p, 0).r;
    float sigma = max(float(uRadius) * 0.5f, 0.5f);
    float sum = 0.0f, weight = 0.0f;
    for (int i = -uRadius; i <= uRadius; ++i) {
        ivec2 q = p + i * uDirection;
        if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) continue;
        float dz = abs(texelFetch(uDepth, q, 0).r - zc) / (uDepthSigma * zc);
        float w = exp(-0.5f * float(i * i) / (sigma * sigma)) * max(1.0f - dz, 0.0f);
        sum += w * texelFetch(uSrc, q, 0).r;
        weight += w;
    }
    imageStore(uDst, p, vec4(sum / weight, 0.0f, 0.0f, 0.0f));
}
