// The lecture's halo fix, first half: a separable Gaussian blur of the linear depth
// (sigma = uRadius / 2), run once along x and once along y.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uSrc;
layout(binding = 0, r32f) uniform writeonly image2D uDst;
uniform ivec2 uDirection;
uniform int uRadius;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uDst);
    if (p.x >= size.x || p.y >= size.y) return;
    float sigma = max(float(uRadius) * 0.5f, 0.5f);
    float sum = 0.0f, weight = 0.0f;
    for (int i = -uRadius; i <= uRadius; ++i) {
        ivec2 q = clamp(p + i * uDirection, ivec2(0), size - 1);
        float w = exp(-0.5f * float(i * i) / (sigma * sigma));
        sum += w * texelFetch(uSrc, q, 0).r;
        weight += w;
    }
    imageStore(uDst, p, vec4(sum / weight, 0.0f, 0.0f, 0.0f));
}
