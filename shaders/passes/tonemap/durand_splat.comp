// Durand on the GPU, step 2: the bilateral grid's splat as a gather, one work-group per
// spatial cell (Chen, Paris & Durand 2007): the group's invocations walk the cell's block
// of pixels and add each pixel to the two range cells around its l (linear weights, as the
// CPU's scatter) in shared memory, then write the cells' (sum of l, weight) out. The sums
// are integers (fixed point, grid.fixedScale per unit of weight; the value as an offset
// from the range cell's own l, at most a quarter of a cell per pixel), so that shared-memory
// atomics add them exactly and in any order.
#include "common/durand_params.glsl"

#ifndef DURAND_MAX_DEPTH
#define DURAND_MAX_DEPTH 256
#endif
layout(local_size_x = 256) in;
layout(binding = 0) uniform sampler2D uL;
layout(std140, binding = 1) uniform DurandBlock { DurandGridParams grid; };
#include "passes/tonemap/durand_frame.glsl"
layout(std430, binding = 5) writeonly buffer GridOut { vec2 cellsOut[]; };

shared uint sWeight[DURAND_MAX_DEPTH];
shared int sValue[DURAND_MAX_DEPTH];

void main() {
    DurandRange r = durandRange();
    int gx = int(gl_WorkGroupID.x), gy = int(gl_WorkGroupID.y);
    int t = int(gl_LocalInvocationIndex);
    for (int z = t; z < r.depth; z += 256) sWeight[z] = 0u, sValue[z] = 0;
    barrier();
    int x0 = durandFirstPixel(gx, grid.width, grid.cell, grid.invCell, grid.gridWidth);
    int x1 = durandFirstPixel(gx + 1, grid.width, grid.cell, grid.invCell, grid.gridWidth);
    int y0 = durandFirstPixel(gy, grid.height, grid.cell, grid.invCell, grid.gridHeight);
    int y1 = durandFirstPixel(gy + 1, grid.height, grid.cell, grid.invCell, grid.gridHeight);
    int bw = x1 - x0, n = bw * (y1 - y0);
    for (int i = t; i < n && !r.empty; i += 256) {
        ivec2 p = ivec2(x0 + i % bw, y0 + i / bw);
        float l = max(texelFetch(uL, p, 0).r, r.lmin);
        float z = (l - r.lmin) * grid.invCellRange;
        int z0 = clamp(int(z), 0, r.depth - 2);
        float fz = clamp(z - float(z0), 0.0f, 1.0f);
        float s = grid.fixedScale;
        atomicAdd(sWeight[z0], uint((1.0f - fz) * s + 0.5f));
        atomicAdd(sWeight[z0 + 1], uint(fz * s + 0.5f));
        atomicAdd(sValue[z0], int(round((1.0f - fz) * (z - float(z0)) * s)));
        atomicAdd(sValue[z0 + 1], int(round(fz * (z - float(z0 + 1)) * s)));
    }
    barrier();
    for (int z = t; z < r.depth; z += 256) {
        float w = float(sWeight[z]) / grid.fixedScale;
        float v = w * (r.lmin + float(z) * grid.cellRange) +
                  grid.cellRange * float(sValue[z]) / grid.fixedScale;
        cellsOut[durandCellIndex(gy, gx, z)] = vec2(v, w);
    }
}
