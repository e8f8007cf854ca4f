// Reinhard local: the scaled luminance at half resolution, 2×2 box averages with the last
// row and column repeated at odd sizes (as the CPU operator's halfResolutionLuminance).
layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uL;
layout(binding = 1, r32f) uniform writeonly image2D uHalf;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uHalf), full = textureSize(uL, 0);
    if (p.x >= size.x || p.y >= size.y) return;
    ivec2 a = 2 * p, b = min(a + 1, full - 1);
    float s = texelFetch(uL, a, 0).r + texelFetch(uL, ivec2(b.x, a.y), 0).r +
              texelFetch(uL, ivec2(a.x, b.y), 0).r + texelFetch(uL, b, 0).r;
    imageStore(uHalf, p, vec4(0.25f * s));
}
