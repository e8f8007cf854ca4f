// Luminance measurement, pass 2 of 2 (one work-group): sums the per-group partials in a
// fixed order, and walks the histogram for the percentiles and the trimmed average the
// auto exposure adapts to (percentile rejection: one bright pixel cannot swing it).
#include "common/luminance_layout.glsl"
#include "common/luminance_params.glsl"

layout(std140, binding = 0) uniform LuminanceBlock { LuminanceParams uLuminance; };

layout(local_size_x = 64) in;

shared float sSum[64];

float binLog2(float b) { // log2 L at fractional bin position b
    return kLog2Min + b * (kLog2Max - kLog2Min) / float(kLuminanceBins);
}

void main() {
    uint lid = gl_LocalInvocationIndex;
    sSum[lid] = lid < groupCount ? partialLogSums[lid] : 0.0f;
    barrier();
    for (uint s = 32u; s > 0u; s >>= 1u) {
        if (lid < s) sSum[lid] += sSum[lid + s];
        barrier();
    }
    if (lid != 0u) return;
    pixelCount = uLuminance.pixelCount;
    logAverage = exp(sSum[0] / uLuminance.pixelCount);
    float count = float(positiveCount);
    positivePixels = count;
    minLuminance = count > 0.0f ? uintBitsToFloat(minBits) : 0.0f;
    maxLuminance = count > 0.0f ? uintBitsToFloat(maxBits) : 0.0f;
    float lowRank = uLuminance.lowPercentile * 0.01f * count;
    float highRank = uLuminance.highPercentile * 0.01f * count;
    float below = 0.0f;
    float low = kLog2Min;
    float high = kLog2Min;
    float weighted = 0.0f;
    float weight = 0.0f;
    for (int b = 0; b < kLuminanceBins; ++b) {
        float n = float(bins[b]);
        if (n == 0.0f) continue;
        float above = below + n;
        // Percentiles: linear within the bin, in log2 L.
        if (below <= lowRank && lowRank <= above) low = binLog2(float(b) + (lowRank - below) / n);
        if (below <= highRank && highRank <= above) high = binLog2(float(b) + (highRank - below) / n);
        // The part of this bin that lies between the two ranks.
        float inside = max(0.0f, min(above, highRank) - max(below, lowRank));
        weighted += inside * binLog2(float(b) + 0.5f);
        weight += inside;
        below = above;
    }
    lowLuminance = count > 0.0f ? exp2(low) : 0.0f;
    highLuminance = count > 0.0f ? exp2(high) : 0.0f;
    trimmedAverage = weight > 0.0f ? exp2(weighted / weight) : 0.0f;
}
