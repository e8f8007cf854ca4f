// HDR display encodings (ITU-R BT.2100): linear display light in cd/m² -> PQ or HLG
// signal, BT.2020 primaries. Shared by C++ (chiaro/io/encode.h: `tonemap --display pq|hlg`)
// and, written once here, ready for the GPU tone-mapping pass.
//
// PQ, SMPTE ST 2084: absolute. Y = L / 10000 cd/m²,
//   E' = ((c1 + c2 Y^m1) / (1 + c3 Y^m1))^m2,
//   m1 = 2610/16384, m2 = 2523/4096 × 128, c1 = 3424/4096, c2 = 2413/4096 × 32,
//   c3 = 2392/4096 × 32.  (100 cd/m² -> 0.5081, 1000 -> 0.7518, 10000 -> 1)
// HLG, ARIB STD-B67 / BT.2100: relative to the display's peak L_W, and scene-referred, so a
// display-referred picture goes through the inverse of the reference OOTF first:
//   OOTF: F_D = L_W Y_S^(γ-1) E (per channel, Y_S the BT.2020 luminance of E),
//         γ = 1.2 + 0.42 log10(L_W / 1000)   (1.2 at 1000 cd/m²)
//   OETF: E' = sqrt(3 E) for E <= 1/12, else a ln(12 E - b) + c,
//         a = 0.17883277, b = 1 - 4a, c = 0.5 - a ln(4a).
// (At L_W = 1000 cd/m², 203 cd/m² grey -> 0.75, the reference white of BT.2408.)
// Colour: linear BT.709 -> BT.2020 with the matrix of ITU-R BT.2087.
#ifndef CHIARO_HDR_DISPLAY_GLSL
#define CHIARO_HDR_DISPLAY_GLSL

// x clamped to [0, 1] by comparisons: C++'s arithmetic clamp (core/glsl.h) rounds small
// values to the precision of 1 (0.6% at 1e-5), which PQ's low end cannot take.
CHIARO_FN float saturateExact(float x) {
    return x > 0.0f ? (x < 1.0f ? x : 1.0f) : 0.0f;
}

#ifndef CHIARO_HAVE_POW_ACCURATE
// On the GPU, the built-in pow (C++: the C library's in double, see core/glsl.h).
float powAccurate(float x, float y) { return pow(x, y); }
#endif

CHIARO_CONST float kPqM1 = 2610.0f / 16384.0f;
CHIARO_CONST float kPqM2 = 2523.0f / 4096.0f * 128.0f;
CHIARO_CONST float kPqC1 = 3424.0f / 4096.0f;
CHIARO_CONST float kPqC2 = 2413.0f / 4096.0f * 32.0f;
CHIARO_CONST float kPqC3 = 2392.0f / 4096.0f * 32.0f;
CHIARO_CONST float kPqPeak = 10000.0f; // cd/m² at E' = 1
CHIARO_CONST float kHlgA = 0.17883277f;
CHIARO_CONST float kHlgB = 0.28466892f;      // 1 - 4a
CHIARO_CONST float kHlgC = 0.55991072953f;   // 0.5 - a ln(4a)
CHIARO_CONST vec3 kBt2020Luma = vec3(0.2627f, 0.6780f, 0.0593f);

// Linear BT.709 -> linear BT.2020 (BT.2087, rows sum to 1: white stays white).
CHIARO_FN vec3 bt709ToBt2020(vec3 c) {
    return vec3(0.6274039f * c.x + 0.3292830f * c.y + 0.0433131f * c.z,
                0.0690973f * c.x + 0.9195404f * c.y + 0.0113623f * c.z,
                0.0163914f * c.x + 0.0880133f * c.y + 0.8955953f * c.z);
}

// PQ signal of a luminance in cd/m² (clamped to [0, 10000]).
CHIARO_FN float pqEncode(float nits) {
    float y = saturateExact(nits / kPqPeak);
    float p = powAccurate(y, kPqM1);
    return powAccurate((kPqC1 + kPqC2 * p) / (1.0f + kPqC3 * p), kPqM2);
}

// cd/m² of a PQ signal in [0, 1].
CHIARO_FN float pqDecode(float signal) {
    float e = powAccurate(saturateExact(signal), 1.0f / kPqM2);
    float num = max(e - kPqC1, 0.0f);
    return kPqPeak * powAccurate(num / (kPqC2 - kPqC3 * e), 1.0f / kPqM1);
}

// The HLG reference system gamma for a display of peak L_W cd/m².
CHIARO_FN float hlgSystemGamma(float peakNits) {
    return 1.2f + 0.42f * log(peakNits / 1000.0f) / log(10.0f);
}

// HLG OETF: normalised scene light E in [0, 1] -> signal.
CHIARO_FN float hlgOetf(float e) {
    e = saturateExact(e);
    return e <= 1.0f / 12.0f ? sqrt(3.0f * e) : kHlgA * log(12.0f * e - kHlgB) + kHlgC;
}

// Its inverse: signal in [0, 1] -> E.
CHIARO_FN float hlgInverseOetf(float s) {
    s = saturateExact(s);
    return s <= 0.5f ? s * s / 3.0f : (exp((s - kHlgC) / kHlgA) + kHlgB) / 12.0f;
}

// Display light (BT.2020, cd/m²) -> HLG signal for a display of peak L_W: the inverse
// OOTF (E = F_D / L_W · Y_D^((1-γ)/γ), Y_D = luminance(F_D) / L_W), then the OETF.
CHIARO_FN vec3 hlgEncodeDisplay(vec3 nits, float peakNits) {
    vec3 fd = vec3(saturateExact(nits.x / peakNits), saturateExact(nits.y / peakNits),
                   saturateExact(nits.z / peakNits));
    float yd = dot(kBt2020Luma, fd);
    float g = hlgSystemGamma(peakNits);
    float scale = yd > 0.0f ? pow(yd, (1.0f - g) / g) : 0.0f;
    vec3 e = fd * scale;
    return vec3(hlgOetf(e.x), hlgOetf(e.y), hlgOetf(e.z));
}

// Its inverse: HLG signal -> display light in cd/m² (the OOTF of the inverse OETF).
CHIARO_FN vec3 hlgDecodeDisplay(vec3 signal, float peakNits) {
    vec3 e = vec3(hlgInverseOetf(signal.x), hlgInverseOetf(signal.y), hlgInverseOetf(signal.z));
    float ys = dot(kBt2020Luma, e);
    float g = hlgSystemGamma(peakNits);
    return peakNits * (ys > 0.0f ? pow(ys, g - 1.0f) : 0.0f) * e;
}

#endif
