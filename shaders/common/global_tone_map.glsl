// A global tone-mapping operator: its exposure for a frame (exposureScale, below) and one
// pixel through its curve (globalToneMap), as the GPU tone-mapping pass applies them. The
// CPU operators (src/chiaro/tonemap/operators.cpp) resolve the same exposure with the same
// function and run the same curves in vectorised row loops; tests hold the GPU output
// against the CPU output.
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

// --- Exposure: the frame-dependent part of a global curve, resolved in one place --------
// The CPU operators (from the image's statistics), the GPU tone-mapping pass (from the GPU
// luminance measurement and the eye's adapted luminance) and the tests all call
// exposureScale(); nothing else derives a curve's scale.

// Reinhard's white point: how Lwhite is chosen.
CHIARO_CONST int kWhiteAuto = 0;  // JGT 2002: 1.5 · 2^(log2 Lmax − log2 Lmin − 5), robust range
CHIARO_CONST int kWhiteMax = 1;   // the frame's largest luminance, scaled
CHIARO_CONST int kWhiteValue = 2; // GlobalCurve::white, in scaled units

// A global curve as the user chose it (std140-compatible: scalars only).
struct GlobalCurve {
    int op;            // kTone*
    float key;         // a, the middle grey the adaptation luminance maps to; 0: Reinhard's
                       // automatic key (JGT 2002)
    int whiteMode;     // Reinhard: kWhite*
    float white;       // kWhiteValue: Lwhite, scaled units
    float exposure;    // 2^EV on top of the curve's own scale (1: none)
    float nitsPerUnit; // cd/m² per unit of the frame (Ward 1994 wants cd/m²)
    float ldmax;       // display maximum, cd/m² (Ward 1994, Drago)
    float saturation;  // s in C_d = (C_w / L_w)^s L_d
    float bias;        // Drago's bias, [0.5, 1]
};

// The frame's luminance as measured, in the frame's units.
struct FrameLuminance {
    float adapted;      // the luminance the key maps to: the log-average (Reinhard eq. 1) of
                        // a still image, or the eye's adapted luminance in a sequence
    float low, high;    // robust min and max: percentiles of positive luminance
    float maxLuminance; // the largest luminance
};

// The per-frame parameters globalToneMap() takes.
struct GlobalExposure {
    float scale;   // multiplies world luminance (or each channel)
    float whiteSq; // Reinhard's Lwhite²
    float lwMax;   // Drago's maximum, relative to the adaptation luminance, scaled
    float ldScale; // Drago's Ldmax / 100
};

// Reinhard, "Parameter estimation for photographic tone reproduction" (JGT 2002):
// a = 0.18 · 4^((2 log2 Lav − log2 Lmin − log2 Lmax) / (log2 Lmax − log2 Lmin)).
CHIARO_FN float reinhardAutoKey(float logAverage, float lmin, float lmax) {
    float l2min = log2(lmin);
    float l2max = log2(lmax);
    return 0.18f * exp2(2.0f * (2.0f * log2(logAverage) - l2min - l2max) / (l2max - l2min));
}
// Lwhite = 1.5 · 2^(log2 Lmax − log2 Lmin − 5), in scaled units.
CHIARO_FN float reinhardAutoWhite(float lmin, float lmax) {
    return 1.5f * exp2(log2(lmax) - log2(lmin) - 5.0f);
}

CHIARO_FN GlobalExposure exposureScale(GlobalCurve c, FrameLuminance f) {
    float adapted = f.adapted > 0.0f ? f.adapted : 1.0f;
    // A frame with no positive range (black, or one luminance everywhere) has no estimate:
    // the defaults a = 0.18 and Lwhite = the largest scaled luminance.
    bool haveRange = f.low > 0.0f && f.high > f.low;
    GlobalExposure e;
    e.whiteSq = 3.0e38f;
    e.lwMax = 1.0f;
    e.ldScale = c.ldmax / 100.0f;
    if (c.op == kToneWardContrast) {
        float m = wardContrastScale(adapted * c.nitsPerUnit, c.ldmax);
        e.scale = m * c.nitsPerUnit / c.ldmax * c.exposure;
    } else if (c.op == kToneDrago) {
        // Luminance relative to the world adaptation (as pfstmo_drago03).
        e.scale = c.exposure / adapted;
        e.lwMax = max(f.maxLuminance * e.scale, 1e-6f);
    } else {
        float key = 0.18f;
        if (c.key > 0.0f) {
            key = c.key;
        } else if (c.op == kToneReinhard && haveRange) {
            key = reinhardAutoKey(adapted, f.low, f.high);
        }
        e.scale = key / adapted * c.exposure;
        if (c.op == kToneReinhard) {
            // Lwhite is in scaled units before the extra exposure (eq. 2's L).
            float maxScaled = f.maxLuminance * key / adapted;
            float white = maxScaled > 0.0f ? maxScaled : 1.0f;
            if (c.whiteMode == kWhiteValue) {
                white = c.white;
            } else if (c.whiteMode == kWhiteAuto && haveRange) {
                white = reinhardAutoWhite(f.low, f.high);
            }
            e.whiteSq = white * white;
        }
    }
    return e;
}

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
