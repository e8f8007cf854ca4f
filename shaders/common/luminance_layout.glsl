// Buffers and constants shared by the luminance measurement, eye adaptation, tone mapping
// and bloom passes (GLSL only), mirrored by chiaro::render::LuminanceResult and
// AdaptationState (src/chiaro/render/passes/luminance/, adaptation/).
#ifndef CHIARO_LUMINANCE_LAYOUT_GLSL
#define CHIARO_LUMINANCE_LAYOUT_GLSL

const int kLuminanceBins = 256;
const float kLog2Min = -20.0f; // the histogram spans 2^-20 .. 2^20 (40 stops)
const float kLog2Max = 20.0f;

layout(std430, binding = 0) buffer Measure {
    uint minBits;
    uint maxBits;
    uint positiveCount;
    uint groupCount;
    float partialLogSums[64];
    uint bins[kLuminanceBins];
};

// Results of the resolve pass (cd/m^2 or the image's units).
layout(std430, binding = 1) buffer Result {
    float logAverage;   // exp(mean ln(delta + L)) over all pixels
    float minLuminance; // of positive luminance
    float maxLuminance;
    float lowLuminance;  // at the low percentile of positive luminance
    float highLuminance; // at the high percentile
    float trimmedAverage; // exp2(mean log2 L) of the pixels between the two percentiles
    float pixelCount;
    float positivePixels;
};

// Eye adaptation state (written by adapt_exposure.comp, read by tone mapping and bloom).
layout(std430, binding = 2) buffer Adaptation {
    float adaptedLuminance;
    float targetLuminance;
    float ev100;     // of the adapted luminance (common/exposure.glsl)
    float exposure;  // scale that maps the adapted luminance to middle grey
    float measuredLuminance; // the frame as the adaptation meters it, before the clamp to
                             // its range (a manual EV100 pins only the adapted luminance)
};

int luminanceBin(float L) {
    float t = (log2(L) - kLog2Min) / (kLog2Max - kLog2Min);
    return clamp(int(t * float(kLuminanceBins)), 0, kLuminanceBins - 1);
}

#endif
