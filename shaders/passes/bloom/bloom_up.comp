// Bloom, up the mip chain: level i becomes the average of itself and the 3×3 tent
// upsampling of level i+1, so each level holds a mix of ever wider blurs of the same
// energy (weights sum to 1 at every step).
layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0) uniform sampler2D uChain;
layout(binding = 0, rgba16f) uniform image2D uDst; // level uDstLevel, read and written
uniform int uDstLevel;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    ivec2 size = imageSize(uDst);
    if (p.x >= size.x || p.y >= size.y) return;
    float lod = float(uDstLevel + 1);
    vec2 texel = 1.0f / vec2(textureSize(uChain, uDstLevel + 1));
    vec2 uv = (vec2(p) + 0.5f) / vec2(size);
    vec3 t = 4.0f * textureLod(uChain, uv, lod).rgb;
    t += 2.0f * (textureLod(uChain, uv + vec2(texel.x, 0.0f), lod).rgb +
                 textureLod(uChain, uv - vec2(texel.x, 0.0f), lod).rgb +
                 textureLod(uChain, uv + vec2(0.0f, texel.y), lod).rgb +
                 textureLod(uChain, uv - vec2(0.0f, texel.y), lod).rgb);
    t += textureLod(uChain, uv + texel, lod).rgb + textureLod(uChain, uv - texel, lod).rgb +
         textureLod(uChain, uv + vec2(texel.x, -texel.y), lod).rgb +
         textureLod(uChain, uv + vec2(-texel.x, texel.y), lod).rgb;
    vec3 current = imageLoad(uDst, p).rgb;
    imageStore(uDst, p, vec4(0.5f * current + 0.5f * (t / 16.0f), 1.0f));
}
