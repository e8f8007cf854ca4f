// The shadow atlas's views and lights (std430 buffers) and the shadow-mask pass's parameter
// block (std140), shared by shaders/passes/shadow/shadow_mask.comp and its C++ side
// (chiaro/render/passes/shadow/shadow_mask_pass.h). vec4 and ivec4 only: the same offsets
// in std140, std430 and a C++ struct aligned to 16 bytes (a test asks the driver).
#ifndef CHIARO_SHADOW_PARAMS_GLSL
#define CHIARO_SHADOW_PARAMS_GLSL

// One view of the atlas (render/shadows.h: ShadowView).
struct ShadowViewGpu {
    mat4 worldToClip; // world -> the view's clip space
    vec4 rect;        // xy: the tile's corner in the atlas (uv), zw: its size (uv)
    // x: world size of a texel (orthographic) or of a texel at light depth 1 (perspective);
    // y: 1 perspective, 0 orthographic; z, w: the view's near and far depth
    vec4 texel;
};

// One shadowed light.
struct ShadowLightGpu {
    ivec4 views; // x: first view, y: views (cascades, 1 or 6), z: 0 point, 1 spot, 2 directional
    // xyz: world position (point, spot) or the direction from the light into the scene
    // (directional); w: PCSS light size, the radius in m (point, spot) or tan of the
    // angular radius (directional)
    vec4 position;
    vec4 cascadeEnd; // directional: the view depth (m) each cascade reaches; others: x range
    vec4 spot;       // spot: xyz the cone's axis, w cos of its outer half-angle; others w < -1
};

// The mask pass's block: ShadowMaskBlock { ShadowMaskParams uMask; }.
struct ShadowMaskParams {
    mat4 invProjection;  // clip -> view space of the G-buffer's camera
    mat4 viewToWorld;    // view -> world space
    mat4 projection;     // view -> clip (the contact shadows' march in screen space)
    ivec4 counts;        // x: shadowed lights, y: filter (0 hard, 1 pcf, 2 pcss), z: guard band (px),
                         // w: 1 uMask1 too
    vec4 filtering;      // x: PCF radius (texels), y: cascade blend band, z: 1 / atlas size
    vec4 contact;        // x: contact-shadow length (m; 0 none), y: thickness (m), z: steps
};

// The face of a point light's six views (+X, -X, +Y, -Y, +Z, -Z) a direction from the light
// falls in: its major axis (render/shadows.h: pointViews).
CHIARO_FN int pointShadowFace(vec3 d) {
    vec3 a = abs(d);
    if (a.x >= a.y && a.x >= a.z) return d.x >= 0.0f ? 0 : 1;
    if (a.y >= a.z) return d.y >= 0.0f ? 2 : 3;
    return d.z >= 0.0f ? 4 : 5;
}

#endif
