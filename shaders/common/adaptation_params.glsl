// The eye-adaptation pass's parameter block (shaders/passes/adaptation/adapt_exposure.comp),
// shared with its C++ side (chiaro/render/passes/adaptation/adaptation_pass.h) and uploaded
// once per frame as one std140 uniform buffer: AdaptationBlock { AdaptationParams uAdapt; }.
// Scalars only, so std140 packs them as C++ does (a test asks the driver).
#ifndef CHIARO_ADAPTATION_PARAMS_GLSL
#define CHIARO_ADAPTATION_PARAMS_GLSL

struct AdaptationParams {
    float dt;           // seconds since the previous frame
    float tauLight;     // s, time constant adapting to brighter
    float tauDark;      // s, time constant adapting to darker
    float minLuminance; // cd/m², clamp of the adapted luminance
    float maxLuminance;
    float key;          // middle grey the adapted luminance maps to (0.18)
    int reset;          // 1: jump to the target (first frame, camera cut)
    int targetLogAverage; // 1: the log-average instead of the trimmed average
};

#endif
