// Eye adaptation with inertia, one invocation per frame, state kept on the GPU (no
// read-back stall): the adapted luminance approaches the measured trimmed average
// exponentially in log2 L, faster towards light than towards dark,
//     log2 La += (log2 Lt − log2 La) · (1 − exp(−dt / τ)),  τ = τ_light if Lt > La else τ_dark,
// then is clamped to the allowed range. A reset (camera cut, first frame) jumps to Lt.
// The target is the measured trimmed average (the eye ignores the extremes), or for a frame
// exposed for itself the log-average of Reinhard's eq. 1, as `chiaro tonemap` uses.
#include "common/exposure.glsl"
#include "common/luminance_layout.glsl"

layout(local_size_x = 1) in;
uniform float uDt;          // seconds since the previous frame
uniform float uTauLight;    // s, adapting to brighter
uniform float uTauDark;     // s, adapting to darker
uniform float uMinLuminance;
uniform float uMaxLuminance;
uniform float uKey;         // middle grey the adapted luminance maps to (0.18)
uniform int uReset;
uniform int uTargetLogAverage; // 1: the log-average instead of the trimmed average

void main() {
    float measured = uTargetLogAverage != 0 ? logAverage : trimmedAverage;
    float target = clamp(measured > 0.0f ? measured : uMinLuminance, uMinLuminance, uMaxLuminance);
    float current = adaptedLuminance;
    if (uReset != 0 || !(current > 0.0f)) {
        current = target;
    } else {
        float tau = target > current ? uTauLight : uTauDark;
        float k = 1.0f - exp(-uDt / max(tau, 1e-6f));
        current = exp2(mix(log2(current), log2(target), k));
    }
    current = clamp(current, uMinLuminance, uMaxLuminance);
    adaptedLuminance = current;
    targetLuminance = target;
    ev100 = ev100FromLuminance(current);
    exposure = uKey / current;
}
