// The GPU Durand passes' per-frame state (a storage buffer, cleared to zero before each
// frame) and its reading: the frame's intensity range, gathered by durand_range.comp; the
// base layer's histogram, by durand_slice.comp; its percentiles and the compression, by
// durand_percentiles.comp. The including shader declares DurandBlock { grid }.
#include "common/durand.glsl"

layout(std430, binding = 4) buffer DurandFrame {
    uint negMinIntensityBits; // 0x7f800000 - the bits of the smallest positive intensity (atomicMax)
    uint maxIntensityBits;    // the bits of the largest intensity (positive floats order as uints)
    uint pad0, pad1;
    float baseLow;   // B_1, B_99, ln units
    float baseHigh;
    float compression; // cf
    float colourSaturation; // s
    uint baseBins[kDurandBins];
};

// The range the grid spans this frame: [lmin, lmax] in ln intensity, lmin no further than
// grid.maxRange below lmax; `floorL` is the darkest positive intensity, which black pixels
// take (as the CPU operator).
struct DurandRange {
    bool empty; // no positive intensity: the output is black
    float floorL;
    float lmin;
    float lmax;
    int depth;
};

DurandRange durandRange() {
    DurandRange r;
    r.empty = maxIntensityBits == 0u;
    float lo = uintBitsToFloat(0x7f800000u - negMinIntensityBits);
    float hi = uintBitsToFloat(maxIntensityBits);
    r.floorL = r.empty ? 1.0f : lo;
    r.lmax = r.empty ? 0.0f : log(max(hi, lo));
    r.lmin = r.empty ? 0.0f : max(log(lo), r.lmax - grid.maxRange);
    r.depth = min(durandDepth(r.lmin, r.lmax, grid.invCellRange), grid.maxDepth);
    return r;
}

// Cell (gy, gx, z) of a grid buffer: [y][x][z], z fastest, as the CPU's.
int durandCellIndex(int gy, int gx, int z) {
    return (gy * grid.gridWidth + gx) * grid.maxDepth + z;
}
