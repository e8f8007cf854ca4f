// The GPU Durand 2002 passes' parameter block (shaders/passes/tonemap/durand_*.comp), shared
// with their C++ side (chiaro/render/passes/tonemap/durand_gpu.h): one std140 uniform
// buffer, DurandBlock { DurandGridParams grid; }, uploaded when the frame size changes.
// Scalars only, so std140 lays it out as C++ does (a test asks the driver). The blur's axis
// is set per dispatch (uAxis), not a parameter.
#ifndef CHIARO_DURAND_PARAMS_GLSL
#define CHIARO_DURAND_PARAMS_GLSL

// Bins of the base layer's histogram, whose percentiles are B_1 and B_99.
CHIARO_CONST int kDurandBins = 16384;

struct DurandGridParams {
    int width;          // the image, pixels
    int height;
    int gridWidth;      // spatial cells
    int gridHeight;
    int maxDepth;       // range cells allocated (the frame's own depth is at most this)
    int sampleStride;   // the percentiles' samples: pixels y W + x that are multiples of it
    int spatialRadius;  // the blur's taps: 2 r + 1 spatial ones, then 2 r + 1 range ones
    int rangeRadius;
    float cell;         // pixels per spatial cell
    float invCell;
    float cellRange;    // ln units per range cell
    float invCellRange;
    float maxRange;     // ln units the grid spans at most, down from the brightest pixel
    float fixedScale;   // the splat's integer sums: units per unit of weight
    float baseContrast; // C, ln units
    float saturation;   // the user's, before the compression's share
    int pad0;
    int pad1;
    int pad2;
    int pad3;
};

#endif
