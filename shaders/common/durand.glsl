// Durand & Dorsey 2002 on a bilateral grid: the formulas shared by the CPU operator
// (chiaro/tonemap/durand.cpp) and the GPU passes (shaders/passes/tonemap/durand_*.comp), so
// that both put a pixel in the same grid cell, read the grid at the same place and map the
// base layer with the same compression.
//
//   I = (20 R + 40 G + B) / 61                      Durand's intensity (as pfstmo)
//   cell of pixel i = min(cells - 1, int(i / ss))   cells of ss = sigma_s / 2 pixels
//   cf = min(1, C / (B_99 - B_1)),  s = saturation · (1 + k1) cf^k2 / (1 + k1 cf^k2)
//   ln Id = cf (B - B_99) + (l - B) + ln 2^EV,  C_d = (C / I)^s Id
// (k1 = 1.48, k2 = 0.82: Mantiuk et al. 2009's saturation fit, as pfstmo_durand02.) The
// divisions by the cell sizes are multiplications by their inverses, which CPUs and GPUs
// round alike, so that a pixel on a cell boundary falls on the same side in both.
#ifndef CHIARO_DURAND_GLSL
#define CHIARO_DURAND_GLSL

CHIARO_FN float durandIntensity(float r, float g, float b) {
    return (20.0f * r + 40.0f * g + b) * (1.0f / 61.0f);
}

// The grid cell holding pixel i along an axis of `cells` cells of 1 / invCell pixels.
CHIARO_FN int durandCellOf(int i, float invCell, int cells) {
    int c = int(float(i) * invCell);
    return c < cells - 1 ? c : cells - 1;
}

// The first pixel of cell c along an axis of n pixels (n for c past the last cell): the
// smallest i with durandCellOf(i) >= c. `cell` = 1 / invCell.
CHIARO_FN int durandFirstPixel(int c, int n, float cell, float invCell, int cells) {
    int i = int(float(c) * cell) - 2;
    i = i > 0 ? i : 0;
    while (i < n && durandCellOf(i, invCell, cells) < c) i += 1;
    return i < n ? i : n;
}

// Where pixel i's centre lies between the centres of cells c0 and c1 = c0 + 1 (the last
// cell repeated at the edges): f is the weight of c1.
struct DurandBetween {
    int c0;
    int c1;
    float f;
};
CHIARO_FN DurandBetween durandBetween(int i, float invCell, int cells) {
    float u = (float(i) + 0.5f) * invCell - 0.5f;
    float last = float(cells - 1);
    u = u < 0.0f ? 0.0f : (u > last ? last : u);
    DurandBetween b;
    b.c0 = int(u);
    b.c1 = b.c0 + 1 < cells ? b.c0 + 1 : cells - 1;
    b.f = u - float(b.c0);
    return b;
}

// Range cells: ln I from lmin in steps of 1 / invCellRange, and one spare cell at each end
// (a pixel splats linearly between two cells).
CHIARO_FN int durandDepth(float lmin, float lmax, float invCellRange) {
    return int(ceil((lmax - lmin) * invCellRange)) + 2;
}

// The compression of the base layer and the colour saturation that goes with it.
struct DurandCompression {
    float cf; // min(1, C / (B_99 - B_1))
    float s;  // the saturation exponent
};
CHIARO_FN DurandCompression durandCompression(float baseLow, float baseHigh, float baseContrast,
                                              float saturation) {
    float range = baseHigh - baseLow;
    DurandCompression c;
    c.cf = range > baseContrast ? baseContrast / range : 1.0f;
    float p = pow(c.cf, 0.82f);
    c.s = saturation * (1.0f + 1.48f) * p / (1.0f + 1.48f * p);
    return c;
}

// log2 of Id / I^s for a pixel of ln intensity l and base B: each channel C is then
// exp2(s log2 C + this). `offset` = ln 2^EV - cf B_99.
CHIARO_FN float durandLog2Scale(float l, float base, float cf, float s, float offset) {
    return 1.44269504089f * ((cf - 1.0f) * base + offset + (1.0f - s) * l);
}

#endif
