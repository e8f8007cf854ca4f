// The environment's equirect resampled into level 0 of a cube map: each texel the mean of a
// 2×2 grid of bilinear samples (the CPU reference: chiaro::env::equirectToCube).
#include "common/lighting.glsl"
#include "common/ibl.glsl"

layout(local_size_x = 8, local_size_y = 8, local_size_z = 1) in;
layout(binding = 0) uniform sampler2D uEquirect; // RGBA32F, wraps in azimuth
layout(binding = 0, rgba32f) uniform writeonly imageCube uCube;

void main() {
    int n = imageSize(uCube).x;
    ivec3 p = ivec3(gl_GlobalInvocationID);
    if (p.x >= n || p.y >= n) return;
    vec3 sum = vec3(0.0f);
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i) {
            vec2 st = 2.0f * (vec2(p.xy) + vec2(0.25f + 0.5f * float(i), 0.25f + 0.5f * float(j))) /
                          float(n) - 1.0f;
            vec2 uv = equirectUv(normalize(cubeDirection(p.z, st)));
            sum += textureLod(uEquirect, uv, 0.0f).rgb;
        }
    imageStore(uCube, p, vec4(0.25f * sum, 1.0f));
}
