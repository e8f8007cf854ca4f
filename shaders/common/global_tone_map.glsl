// One pixel through a global tone-mapping operator, as the GPU tone-mapping pass applies
// it. The CPU operators (src/chiaro/tonemap/operators.cpp) run the same curves in
// vectorised row loops; GlobalToneCurve (operators.h) resolves the parameters for both,
// and a test holds the GPU output against the CPU output.
#ifndef CHIARO_GLOBAL_TONE_MAP_GLSL
#define CHIARO_GLOBAL_TONE_MAP_GLSL

// Operator ids: the order of chiaro::GlobalCurveKind.
CHIARO_CONST int kToneLinear = 0;      // RGB * scale, each channel clipped
CHIARO_CONST int kToneReinhard = 1;    // Reinhard 2002 eq. 4
CHIARO_CONST int kToneWardContrast = 2; // Ward 1994 scale factor, luminance clipped
CHIARO_CONST int kToneDrago = 3;       // Drago 2003
CHIARO_CONST int kToneAces = 4;        // per channel from here on
CHIARO_CONST int kToneAcesHill = 5;
CHIARO_CONST int kToneHable = 6;
CHIARO_CONST int kTonePbrNeutral = 7;
CHIARO_CONST int kToneAgx = 8;

// Display luminance of scaled world luminance L for the luminance-based operators.
CHIARO_FN float globalLuminanceCurve(int op, float L, float whiteSq, float lwMax, float bias,
                                     float ldScale) {
    if (op == kToneReinhard) return reinhardExtended(L, whiteSq);
    if (op == kToneDrago) return min(1.0f, drago2003(L, lwMax, bias, ldScale));
    if (op == kToneWardContrast) return min(L, 1.0f);
    return L; // linear: each channel clips on its own below
}

// Linear display RGB in [0,1] of scene RGB c. `scale` multiplies the world luminance (or
// each channel); `saturation` is s in C_d = (C_w / L_w)^s L_d.
CHIARO_FN vec3 globalToneMap(int op, vec3 c, float scale, float saturation, float whiteSq,
                             float lwMax, float bias, float ldScale) {
    if (op >= kToneAces) {
        vec3 e = c * scale;
        vec3 d = op == kToneAces       ? acesNarkowicz(e)
                 : op == kToneAcesHill ? acesHill(e)
                 : op == kToneHable    ? hable(e)
                 : op == kTonePbrNeutral ? pbrNeutral(e)
                                         : agx(e);
        return clamp(d, 0.0f, 1.0f);
    }
    float L = luminance(c);
    if (!(L > 0.0f)) return vec3(0.0f, 0.0f, 0.0f);
    float Ld = globalLuminanceCurve(op, L * scale, whiteSq, lwMax, bias, ldScale);
    vec3 ratio = c / L;
    if (saturation != 1.0f) ratio = pow(ratio, vec3(saturation, saturation, saturation));
    return clamp(ratio * Ld, 0.0f, 1.0f);
}

#endif
