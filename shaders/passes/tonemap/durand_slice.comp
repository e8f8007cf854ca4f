// Durand on the GPU, step 4: the base layer B of each pixel, read from the blurred grid by
// trilinear interpolation, value over weight (the CPU's slice), into uBase; and the
// histogram of B over the pixels the CPU samples for its percentiles (y W + x a multiple
// of grid.sampleStride), kDurandBins baseBins over [lmin, lmax].
#include "common/durand_params.glsl"

layout(local_size_x = 16, local_size_y = 16) in;
layout(binding = 0) uniform sampler2D uL;
layout(binding = 1, r32f) uniform writeonly image2D uBase;
layout(std140, binding = 1) uniform DurandBlock { DurandGridParams grid; };
#include "passes/tonemap/durand_frame.glsl"
layout(std430, binding = 5) readonly buffer GridIn { vec2 cells[]; };

vec2 lerpZ(int at, float fz) {
    return mix(cells[at], cells[at + 1], fz);
}

void main() {
    DurandRange r = durandRange();
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (p.x >= grid.width || p.y >= grid.height || r.empty) return;
    float l = max(texelFetch(uL, p, 0).r, r.lmin);
    DurandBetween bx = durandBetween(p.x, grid.invCell, grid.gridWidth);
    DurandBetween by = durandBetween(p.y, grid.invCell, grid.gridHeight);
    float z = (l - r.lmin) * grid.invCellRange;
    int z0 = min(int(z), r.depth - 2);
    float fz = min(z - float(z0), 1.0f);
    vec2 a = lerpZ(durandCellIndex(by.c0, bx.c0, z0), fz);
    vec2 b = lerpZ(durandCellIndex(by.c0, bx.c1, z0), fz);
    vec2 e = lerpZ(durandCellIndex(by.c1, bx.c0, z0), fz);
    vec2 f = lerpZ(durandCellIndex(by.c1, bx.c1, z0), fz);
    vec2 s = mix(mix(a, b, bx.f), mix(e, f, bx.f), by.f);
    // The pixel's own splat is in these cells: the weight is positive unless it underflowed.
    float base = s.y > 1e-20f ? s.x / s.y : l;
    imageStore(uBase, p, vec4(base));
    if ((uint(p.y) * uint(grid.width) + uint(p.x)) % uint(grid.sampleStride) == 0u) {
        float t = r.lmax > r.lmin ? (base - r.lmin) / (r.lmax - r.lmin) : 0.0f;
        atomicAdd(baseBins[clamp(int(t * float(kDurandBins)), 0, kDurandBins - 1)], 1u);
    }
}
