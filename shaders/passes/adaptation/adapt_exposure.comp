// Eye adaptation with inertia, one invocation per frame, state kept on the GPU (no
// read-back stall): the adapted luminance approaches the measured trimmed average
// exponentially in log2 L, faster towards light than towards dark,
//     log2 La += (log2 Lt − log2 La) · (1 − exp(−dt / τ)),  τ = τ_light if Lt > La else τ_dark,
// then is clamped to the allowed range. A reset (camera cut, first frame) jumps to Lt.
// The target is the measured trimmed average (the eye ignores the extremes), or for a frame
// exposed for itself the log-average of Reinhard's eq. 1, as `chiaro tonemap` uses.
#include "common/adaptation_params.glsl"
#include "common/exposure.glsl"
#include "common/luminance_layout.glsl"

layout(local_size_x = 1) in;
layout(std140, binding = 0) uniform AdaptationBlock { AdaptationParams uAdapt; };

void main() {
    float measured = uAdapt.targetLogAverage != 0 ? logAverage : trimmedAverage;
    float target = clamp(measured > 0.0f ? measured : uAdapt.minLuminance, uAdapt.minLuminance, uAdapt.maxLuminance);
    float current = adaptedLuminance;
    if (uAdapt.reset != 0 || !(current > 0.0f)) {
        current = target;
    } else {
        float tau = target > current ? uAdapt.tauLight : uAdapt.tauDark;
        float k = 1.0f - exp(-uAdapt.dt / max(tau, 1e-6f));
        current = exp2(mix(log2(current), log2(target), k));
    }
    current = clamp(current, uAdapt.minLuminance, uAdapt.maxLuminance);
    adaptedLuminance = current;
    targetLuminance = target;
    ev100 = ev100FromLuminance(current);
    exposure = uAdapt.key / current;
}
