// A G-buffer pixel's view-space position from its linear view depth (−z_view), for a
// symmetric perspective camera: `pixel` a continuous level-0 pixel position in OpenGL rows
// (y up; a texel's centre is its index + 0.5), `size` the image in pixels, `ndcToView` the
// view-space extent of the NDC square at depth 1 (1 / projection[0][0], 1 / projection[1][1]).
// Shared by screen-space AO (common/ssao.glsl), the per-pixel disk AO
// (shaders/passes/disks/disk_ao_pixel.comp) and their CPU executions.
#ifndef CHIARO_VIEW_POSITION_GLSL
#define CHIARO_VIEW_POSITION_GLSL

CHIARO_FN vec3 viewPositionFromDepth(vec2 pixel, vec2 size, vec2 ndcToView, float depth) {
    vec2 ndc = pixel / size * 2.0f - 1.0f;
    return vec3(ndc.x * ndcToView.x * depth, ndc.y * ndcToView.y * depth, -depth);
}

#endif
