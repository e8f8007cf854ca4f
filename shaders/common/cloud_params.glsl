// The cloud passes' parameter block (shaders/passes/clouds/), shared with
// chiaro/render/passes/clouds/cloud_pass.h: CloudBlock { CloudParams uClouds; } (std140;
// vec4, ivec4 and mat4 only, so the C++ mirror aligned to 16 bytes has the same offsets).
#ifndef CHIARO_CLOUD_PARAMS_GLSL
#define CHIARO_CLOUD_PARAMS_GLSL

struct CloudParams {
    mat4 invViewProjection;  // clip -> world directions of the padded camera (w: 1)
    mat4 previousViewProjection; // the previous frame's world -> clip (rotation only: at infinity)
    vec4 eye;                // xyz camera, world (m); w the ground's height (y of altitude 0,
                             // the planet's centre R below the world's origin)
    vec4 layer;              // x bottom, y top (m above the ground), z max distance, w fade distance (m)
    vec4 medium;             // x extinction at full density (1/m), y albedo, z powder, w coverage
    vec4 scales;             // x base noise tile (m), y detail tile (m), z weather tile (m), w detail strength
    vec4 wind;               // xy weather offset (m, world x and z), zw noise offset
    vec4 sunDirection;       // xyz the sunlight's direction of travel (world); w 1: a sun
    vec4 sunIlluminance;     // rgb lux on a plane facing the sun
    vec4 ambientTop;         // rgb the ambient radiance scattered at the layer's top (cd/m²)
    vec4 ambientBottom;      // rgb ... at its bottom (between them: linear in height)
    vec4 shadowMap;          // xy world x, z of the cloud-shadow map's corner, z its side (m), w the ground's height
    ivec4 steps;             // x view steps, y light steps, z octaves, w marches averaged
    ivec4 frame;             // x frame index, y history valid, zw the traced size
    vec4 jitter;             // x this frame's start offset (R1 sequence, 0..1)
};

#ifndef __cplusplus
// The world direction through texel g of a size-texel grid over the padded frame (GLSL only).
vec3 cloudTexelDirection(ivec2 g, ivec2 size, mat4 invViewProjection) {
    vec2 ndc = (vec2(g) + 0.5f) / vec2(size) * 2.0f - 1.0f;
    vec4 far = invViewProjection * vec4(ndc, 1.0f, 1.0f);
    return normalize(far.xyz / far.w);
}
#endif

#endif
