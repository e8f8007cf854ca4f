// Tone curves shared by the CPU operators (C++, through chiaro/tonemap/tone_curves.h)
// and the GPU renderer (GLSL). Inputs are exposed scene values (or luminance); outputs
// are linear display values in [0,1], to be display-encoded (sRGB OETF) afterwards.
// Literals carry an `f` suffix so the same text is valid C++ (float, not double) and GLSL.
#ifndef CHIARO_TONE_CURVES_GLSL
#define CHIARO_TONE_CURVES_GLSL

// Reinhard et al. 2002, eq. 4: Ld = L (1 + L / Lwhite^2) / (1 + L), where L is the scaled
// luminance a/Lw_avg * Lw (eq. 2). Lwhite is the smallest luminance mapped to pure white;
// pass whiteSq = +inf (or a huge value) for the simple L / (1 + L).
CHIARO_FN float reinhardExtended(float L, float whiteSq) {
    return L * (1.0f + L / whiteSq) / (1.0f + L);
}

// Ward 1994, "A contrast-based scalefactor for luminance display": one global scale so
// that a just-noticeable difference in the world maps to one on the display.
// Lwa: world adaptation luminance (cd/m^2); ldmax: display maximum (cd/m^2).
// Display value in [0,1] = m * Lw / ldmax.
CHIARO_FN float wardContrastScale(float Lwa, float ldmax) {
    return pow((1.219f + pow(ldmax * 0.5f, 0.4f)) / (1.219f + pow(Lwa, 0.4f)), 2.5f);
}

// Drago et al. 2003, eq. 4 (adaptive logarithmic mapping). Lw and LwMax are world
// luminances divided by the world adaptation luminance; bias in [0.5, 1] (paper: 0.85);
// ldmaxScale = Ldmax / 100 (display maximum in units of 100 cd/m^2).
CHIARO_FN float drago2003(float Lw, float LwMax, float bias, float ldmaxScale) {
    float biasPower = log(bias) / log(0.5f);
    float denominator = log(2.0f + 8.0f * pow(Lw / LwMax, biasPower));
    // GLSL has no log10: log10(y) = ln(y) / ln(10).
    return ldmaxScale / (log(LwMax + 1.0f) * 0.4342944819f) * log(Lw + 1.0f) / denominator;
}

// ACES filmic fit by Krzysztof Narkowicz (2015), per channel. The fit includes the
// RRT+ODT's 1/0.6 exposure; feed it exposed scene values (0.18 = mid grey -> ~0.27).
CHIARO_FN vec3 acesNarkowicz(vec3 x) {
    x = max(x, vec3(0.0f));
    vec3 y = (x * (2.51f * x + 0.03f)) / (x * (2.43f * x + 0.59f) + 0.14f);
    return clamp(y, 0.0f, 1.0f);
}

// ACES RRT+ODT fit by Stephen Hill (BakingLab, 2016): sRGB -> ACEScg-ish input matrix
// (with the RRT's saturation), a rational fit of the curve, then back to sRGB primaries.
CHIARO_CONST mat3 kAcesInput = mat3(0.59719f, 0.07600f, 0.02840f,  // columns
                                    0.35458f, 0.90834f, 0.13383f,
                                    0.04823f, 0.01566f, 0.83777f);
CHIARO_CONST mat3 kAcesOutput = mat3(1.60475f, -0.10208f, -0.00327f,
                                     -0.53108f, 1.10813f, -0.07276f,
                                     -0.07367f, -0.00605f, 1.07602f);
CHIARO_FN vec3 acesHill(vec3 x) {
    vec3 v = kAcesInput * max(x, vec3(0.0f));
    vec3 a = v * (v + 0.0245786f) - 0.000090537f;
    vec3 b = v * (0.983729f * v + 0.4329510f) + 0.238081f;
    return clamp(kAcesOutput * (a / b), 0.0f, 1.0f);
}

// John Hable's Uncharted 2 curve (GDC 2010) with his constants, exposure bias 2 and
// linear white point W = 11.2 (which maps to exactly 1).
// Hable's (x(Ax+CB)+DE)/(x(Ax+B)+DF) - E/F, with the constant terms cancelled by hand
// (DE - (E/F)DF = 0) so that f(0) is exactly 0 in float arithmetic.
CHIARO_FN vec3 hablePartial(vec3 x) {
    const float A = 0.15f, B = 0.50f, C = 0.10f, D = 0.20f, E = 0.02f, F = 0.30f;
    return x * ((A * x + C * B) - (E / F) * (A * x + B)) / (x * (A * x + B) + D * F);
}
CHIARO_CONST float kHableWhite = 11.2f;
CHIARO_FN vec3 hable(vec3 x) {
    vec3 curr = hablePartial(2.0f * max(x, vec3(0.0f)));
    vec3 whiteScale = vec3(1.0f) / hablePartial(vec3(kHableWhite));
    return clamp(curr * whiteScale, 0.0f, 1.0f);
}

// Khronos PBR Neutral (2024): identity below 0.76 apart from a small toe offset,
// highlights compressed towards white with a little desaturation.
// Written without branches (both arms computed, then blended with 0/1 weights) so that
// CPU loops over it vectorise; the result is the reference's.
CHIARO_FN vec3 pbrNeutral(vec3 color) {
    const float startCompression = 0.8f - 0.04f;
    const float desaturation = 0.15f;
    color = max(color, vec3(0.0f));
    float x = min(color.x, min(color.y, color.z));
    float toe = 1.0f - step(0.08f, x);
    float offset = toe * (x - 6.25f * x * x) + (1.0f - toe) * 0.04f;
    color -= offset;
    float peak = max(color.x, max(color.y, color.z));
    const float d = 1.0f - startCompression;
    float newPeak = 1.0f - d * d / (peak + d - startCompression);
    vec3 compressed = color * (newPeak / max(peak, 1e-6f));
    float g = 1.0f - 1.0f / (desaturation * (peak - newPeak) + 1.0f);
    compressed = mix(compressed, vec3(newPeak), g);
    return mix(compressed, color, 1.0f - step(startCompression, peak));
}

// AgX base (Troy Sobotka, 2022; polynomial fit and matrices by Benjamin Wrensch):
// inset matrix, log2 encoding over [-12.47, +4.03] EV around 0.18, a sigmoid, outset
// matrix. The sigmoid's output is display-encoded, so it is linearised with a 2.2 power.
CHIARO_CONST mat3 kAgxInset = mat3(0.842479062253094f, 0.0423282422610123f, 0.0423756549057051f,
                                   0.0784335999999992f, 0.878468636469772f, 0.0784336f,
                                   0.0792237451477643f, 0.0791661274605434f, 0.879142973793104f);
CHIARO_CONST mat3 kAgxOutset = mat3(1.19687900512017f, -0.0528968517574562f, -0.0529716355144438f,
                                    -0.0980208811401368f, 1.15190312990417f, -0.0980434501171241f,
                                    -0.0990297440797205f, -0.0989611768448433f, 1.15107367264116f);
CHIARO_FN vec3 agxContrast(vec3 x) {
    vec3 x2 = x * x;
    vec3 x4 = x2 * x2;
    return 15.5f * x4 * x2 - 40.14f * x4 * x + 31.96f * x4 - 6.868f * x2 * x + 0.4298f * x2 +
           0.1191f * x - 0.00232f;
}
CHIARO_FN vec3 agx(vec3 color) {
    const float minEv = -12.47393f, maxEv = 4.026069f;
    vec3 v = kAgxInset * max(color, vec3(1e-10f));
    v = clamp(log2(v), minEv, maxEv);
    v = (v - minEv) / (maxEv - minEv);
    v = agxContrast(v);
    v = kAgxOutset * v;
    return clamp(pow(max(v, vec3(0.0f)), vec3(2.2f)), 0.0f, 1.0f);
}

#endif
