// Screen-space AO, step 2: the depth MIP prefilter (as XeGTAO's): each texel of level L is
// a weighted mean of its 2x2 block in level L-1, weighting samples by how close they are
// to the block's nearest depth (weight 0 at the AO radius behind it), so a level never
// invents a surface halfway between a foreground object and the background behind it,
// while the texels of one surface average plainly.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uSrc; // the chain, read at uSrcLevel
layout(binding = 0, r32f) uniform writeonly image2D uDst;
uniform int uSrcLevel;
uniform float uRadius; // the AO radius, view units

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uDst);
    if (p.x >= size.x || p.y >= size.y) return;
    ivec2 srcSize = textureSize(uSrc, uSrcLevel);
    float z[4];
    for (int i = 0; i < 4; ++i) {
        ivec2 q = min(2 * p + ivec2(i & 1, i >> 1), srcSize - 1);
        z[i] = texelFetch(uSrc, q, uSrcLevel).r;
    }
    float zMin = min(min(z[0], z[1]), min(z[2], z[3]));
    float sum = 0.0f, weight = 0.0f;
    for (int i = 0; i < 4; ++i) {
        float w = clamp(1.0f - (z[i] - zMin) / uRadius, 0.0f, 1.0f);
        sum += w * z[i];
        weight += w;
    }
    imageStore(uDst, p, vec4(sum / weight, 0.0f, 0.0f, 0.0f));
}
