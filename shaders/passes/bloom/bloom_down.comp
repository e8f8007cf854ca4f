// Bloom, down the mip chain: each level is the previous one filtered by a 4×4 box
// (2×2 bilinear taps), which keeps energy: a level's mean equals the previous level's.
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uSrc; // the chain, sampled at uSrcLevel
layout(binding = 0, rgba16f) uniform writeonly image2D uDst;
uniform int uSrcLevel;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uDst);
    if (p.x >= size.x || p.y >= size.y) return;
    vec2 texel = 1.0f / vec2(textureSize(uSrc, uSrcLevel));
    vec2 uv = (vec2(2 * p) + 1.0f) * texel; // centre of the 2×2 source block
    vec3 s = textureLod(uSrc, uv + vec2(-1.0f, -1.0f) * texel, float(uSrcLevel)).rgb +
             textureLod(uSrc, uv + vec2(1.0f, -1.0f) * texel, float(uSrcLevel)).rgb +
             textureLod(uSrc, uv + vec2(-1.0f, 1.0f) * texel, float(uSrcLevel)).rgb +
             textureLod(uSrc, uv + vec2(1.0f, 1.0f) * texel, float(uSrcLevel)).rgb;
    imageStore(uDst, p, vec4(0.25f * s, 1.0f));
}
