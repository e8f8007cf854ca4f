// The luminance measurement's parameter block (shaders/passes/luminance/*.comp), shared with
// its C++ side (chiaro/render/passes/luminance/luminance_pass.h) and uploaded once per frame
// as one std140 uniform buffer: LuminanceBlock { LuminanceParams uLuminance; }. Scalars only,
// so std140 packs them as C++ does (a test asks the driver).
#ifndef CHIARO_LUMINANCE_PARAMS_GLSL
#define CHIARO_LUMINANCE_PARAMS_GLSL

struct LuminanceParams {
    float delta;          // inside the log-average exp(mean ln(delta + L)), as the CPU statistics
    float lowPercentile;  // of positive luminance, in [0, 100]
    float highPercentile;
    float pixelCount;     // of the frame measured
};

#endif
