// Durand on the GPU, step 3: one axis of the grid's separable Gaussian blur (uAxis 0: range,
// 1: x, 2: y, in that order as the CPU's), one invocation per cell of the frame's depth,
// zero outside the grid (empty cells weigh nothing). The taps are the CPU's
// gaussianKernel: 2 r + 1 spatial ones, then 2 r + 1 range ones.
#include "common/durand_params.glsl"

layout(local_size_x = 64) in;
layout(std140, binding = 1) uniform DurandBlock { DurandGridParams grid; };
#include "passes/tonemap/durand_frame.glsl"
layout(std430, binding = 5) readonly buffer GridIn { vec2 cellsIn[]; };
layout(std430, binding = 6) writeonly buffer GridOut { vec2 cellsOut[]; };
layout(std430, binding = 7) readonly buffer Taps { float taps[]; };
uniform int uAxis;

void main() {
    DurandRange r = durandRange();
    ivec3 c = ivec3(gl_GlobalInvocationID); // (z, x, y)
    if (c.x >= r.depth) return;
    int radius = uAxis == 0 ? grid.rangeRadius : grid.spatialRadius;
    int first = uAxis == 0 ? 2 * grid.spatialRadius + 1 : 0;
    int len = uAxis == 0 ? r.depth : (uAxis == 1 ? grid.gridWidth : grid.gridHeight);
    int pos = uAxis == 0 ? c.x : (uAxis == 1 ? c.y : c.z);
    int step = uAxis == 0 ? 1 : (uAxis == 1 ? grid.maxDepth : grid.maxDepth * grid.gridWidth);
    int at = durandCellIndex(c.z, c.y, c.x);
    vec2 acc = vec2(0.0f);
    for (int k = max(-radius, -pos); k <= min(radius, len - 1 - pos); ++k)
        acc += taps[first + k + radius] * cellsIn[at + k * step];
    cellsOut[at] = acc;
}
