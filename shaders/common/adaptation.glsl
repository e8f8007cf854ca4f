// Eye adaptation with inertia: the adapted luminance approaches the target exponentially in
// log L, faster towards light than towards dark (Ferwerda et al. 1996's cone adaptation is
// fast, the rods' dark adaptation slow; the time constants are the caller's):
//     log La += (log Lt − log La) · (1 − exp(−dt / τ)),  τ = τ_light if Lt > La else τ_dark.
// Shared by the renderer's adaptation pass (passes/adaptation/adapt_exposure.comp) and the
// tone mapper's sequences (chiaro/tonemap/sequence.h), so a rendered sequence and a
// sequence of its HDR frames adapt alike.
#ifndef CHIARO_ADAPTATION_GLSL
#define CHIARO_ADAPTATION_GLSL

// The fraction 1 − exp(−dt / τ) of the way to the target covered in one step of dt seconds.
CHIARO_FN float adaptationStep(bool brighter, float dt, float tauLight, float tauDark) {
    float tau = brighter ? tauLight : tauDark;
    return 1.0f - exp(-dt / max(tau, 1e-6f));
}

// The adapted luminance after dt seconds of looking at `target` (both > 0, any unit).
CHIARO_FN float adaptLuminance(float current, float target, float dt, float tauLight,
                               float tauDark) {
    float k = adaptationStep(target > current, dt, tauLight, tauDark);
    return exp2(mix(log2(current), log2(target), k));
}

#endif
