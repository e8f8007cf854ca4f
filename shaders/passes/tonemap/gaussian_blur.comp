// One pass of a separable Gaussian blur of a one-channel float texture, along x or y, with
// half-sample symmetric borders reflected as often as needed (chiaro::mirrorIndex, as the
// CPU blur of tonemap/gaussian.h): the normalised taps w[-r..r] come in a buffer.
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uSrc;
layout(binding = 1, r32f) uniform writeonly image2D uDst;
layout(std430, binding = 3) readonly buffer Taps { float w[]; };
layout(std140, binding = 1) uniform BlurBlock {
    int radius;
    int horizontal; // 1: along x
    int pad0, pad1;
};

int mirrorIndex(int i, int n) {
    // GLSL leaves % of a negative operand undefined: reflect negatives first (-1 -> 0).
    if (i < 0) i = -1 - i;
    int period = 2 * n;
    i = i % period;
    return i < n ? i : period - 1 - i;
}

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = textureSize(uSrc, 0);
    if (p.x >= size.x || p.y >= size.y) return;
    float acc = 0.0f;
    for (int k = -radius; k <= radius; ++k) {
        ivec2 q = horizontal != 0 ? ivec2(mirrorIndex(p.x + k, size.x), p.y)
                                  : ivec2(p.x, mirrorIndex(p.y + k, size.y));
        acc += w[k + radius] * texelFetch(uSrc, q, 0).r;
    }
    imageStore(uDst, p, vec4(acc));
}
