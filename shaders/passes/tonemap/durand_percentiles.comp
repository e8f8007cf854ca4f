// Durand on the GPU, step 5: B_1 and B_99 from the base layer's histogram (the k-th of the
// n samples, k = floor(p (n - 1)) as the CPU's nth_element, placed within its bin as if the
// bin's samples were spread evenly), then the compression cf and the colour saturation s
// (durandCompression). One work-group: each invocation sums a run of baseBins, one scans.
#include "common/durand_params.glsl"

layout(local_size_x = 256) in;
layout(std140, binding = 1) uniform DurandBlock { DurandGridParams grid; };
#include "passes/tonemap/durand_frame.glsl"

const int kRun = kDurandBins / 256;
shared uint sRun[256];

float percentileOf(float q, uint n, DurandRange r) {
    uint k = uint(q * float(n - 1u));
    uint before = 0u;
    int run = 0;
    while (run < 255 && before + sRun[run] <= k) before += sRun[run++];
    int bin = run * kRun;
    while (bin < kDurandBins - 1 && before + baseBins[bin] <= k) before += baseBins[bin++];
    float within = (float(k - before) + 0.5f) / float(max(baseBins[bin], 1u));
    return r.lmin + (float(bin) + within) * (r.lmax - r.lmin) / float(kDurandBins);
}

void main() {
    int t = int(gl_LocalInvocationIndex);
    uint sum = 0u;
    for (int i = 0; i < kRun; ++i) sum += baseBins[t * kRun + i];
    sRun[t] = sum;
    barrier();
    if (t != 0) return;
    DurandRange r = durandRange();
    uint n = 0u;
    for (int i = 0; i < 256; ++i) n += sRun[i];
    baseLow = n > 0u ? percentileOf(0.01f, n, r) : 0.0f;
    baseHigh = n > 0u ? percentileOf(0.99f, n, r) : 0.0f;
    DurandCompression c = durandCompression(baseLow, baseHigh, grid.baseContrast, grid.saturation);
    compression = c.cf;
    colourSaturation = c.s;
}
