// Photographic exposure shared by the adaptation pass (GLSL) and the renderer's manual
// --ev100 (C++): EV100 of a scene luminance as a reflected-light meter reads it,
// EV100 = log2(L · 100 / K) with K = 12.5 cd·s/m² (ISO 2720).
#ifndef CHIARO_EXPOSURE_GLSL
#define CHIARO_EXPOSURE_GLSL

CHIARO_CONST float kReflectedLightMeterK = 12.5f;

CHIARO_FN float ev100FromLuminance(float L) {
    return log2(L * 100.0f / kReflectedLightMeterK);
}
CHIARO_FN float luminanceFromEv100(float ev100) {
    return exp2(ev100) * kReflectedLightMeterK / 100.0f;
}

#endif
