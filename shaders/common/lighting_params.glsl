// The deferred lighting pass's parameter block (shaders/passes/lighting/deferred_lighting.comp),
// shared with its C++ side (chiaro/render/passes/lighting/lighting_pass.h), uploaded once per
// frame as one std140 uniform buffer: LightingBlock { LightingParams uLighting; }. Colours
// and directions are vec4 (std140 pads a vec3 to 16 bytes; a vec4 means the same in C++),
// so the C++ mirror aligned to 16 bytes has the same offsets (a test asks the driver).
#ifndef CHIARO_LIGHTING_PARAMS_GLSL
#define CHIARO_LIGHTING_PARAMS_GLSL

struct LightingParams {
    mat4 invProjection;       // clip -> view space of the G-buffer's camera
    vec4 ambient;             // rgb: sky ambient, cd/m² (times albedo and AO)
    vec4 ambientGround;       // rgb: ambient from below the horizon, cd/m² (= ambient: uniform)
    vec4 upView;              // xyz: the world's up, view space
    vec4 background;          // rgb: where there is no geometry, cd/m²
    mat4 viewToEnv;           // view space -> environment space (the map's rotation applied)
    vec4 sh[9];               // A_l L_lm of the environment (common/sh9.glsl): irradiance, lux
    vec4 sunDisc;             // xyz: towards the sun's disc (environment space); w: cos radius
    mat4 cloudShadowFromView; // view space -> the cloud-shadow map's texture coordinates (xy)
    vec4 sunLuminance;        // rgb: the disc, cd/m²; w: unused (the HDR target clamps: hdr_target.glsl)
    int lightCount;
    int culling;              // 0: every light at every pixel (the reference)
    int bentScale;            // 0: no bent normals; else G-buffer pixels per bent texel
    int ambientSpecular;      // 1: the ambient's GGX specular (metallic-roughness model)
    int shadowMasks;          // shadow-mask textures bound (0..2): Light.spot.z's channels
    int multiBounce;          // 1: GTAO's multi-bounce fit on the AO, per albedo channel
    ivec2 guard;              // G-buffer border (guard band) around the output, pixels
    int environment;          // 1: image-based lighting from the environment's SH9 and cube
    int backgroundMode;       // 0: the background colour; 1: the environment
    float backgroundLevel;    // level of the prefiltered cube drawn behind (0: sharp)
    float envLevels;          // levels of the prefiltered cube
    int fog;                  // 1: apply the integrated froxel fog (uFog, common/fog.glsl)
    int fogSlices;            // its depth slices
    float fogNear, fogFar;    // its slicing: the first boundary and the last (view depth, m)
    ivec2 fogGrid;            // its froxels across and down
    int clouds;               // 1: composite the clouds over the background (uClouds)
    int cloudSun;             // the light the clouds shadow (uCloudShadow), -1: none
    int volume;               // 1: composite the direct volume rendering (uVolume)
};

#endif
