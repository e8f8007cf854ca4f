// The fog passes' parameter block (shaders/passes/fog/fog_inject.comp, fog_integrate.comp),
// shared with chiaro/render/passes/fog/fog_pass.h: FogBlock { FogParams uFog; } (std140;
// vec4, ivec4 and mat4 only, so the C++ mirror aligned to 16 bytes has the same offsets).
#ifndef CHIARO_FOG_PARAMS_GLSL
#define CHIARO_FOG_PARAMS_GLSL

// A light as the fog sees it (world space).
struct FogLightGpu {
    vec4 positionRange;  // xyz position (point, spot); w range (0: unbounded)
    vec4 directionType;  // xyz from the light into the scene; w 0 point, 1 spot, 2 directional
    vec4 colorIntensity; // linear colour of luminance 1; w cd (point, spot) or lux
    vec4 spot;           // x cos inner, y cos outer, z shadow (index into shadow.lights, -1 none)
};

struct FogParams {
    mat4 viewToWorld;
    ivec4 grid;        // froxels x, y, z (slices); w lights
    vec4 medium;       // x extinction sigma_t (1/m), y albedo, z anisotropy g, w height y0 (m)
    vec4 slicing;      // x near, y far (view depth, m), z height falloff k (1/m), w shadows (1/0)
    vec4 ndcToView;    // xy: view-space extent of the NDC square at depth 1
    vec4 ambient;      // rgb: the sky's mean radiance (cd/m²) scattered isotropically
    mat4 previousWorldToClip; // the previous frame's camera (temporal reprojection)
    vec4 jitter;       // xyz: this frame's shift of the froxels' sample points (0 without history)
    vec4 temporal;     // x history valid (1/0), y this frame's weight, z previous near, w previous far
};

#endif
