// Eye adaptation with inertia, one invocation per frame, state kept on the GPU (no
// read-back stall): common/adaptation.glsl's exponential approach in log L towards the
// measured trimmed average, faster towards light than towards dark, then clamped to the
// allowed range. A reset (camera cut, first frame) jumps to the target.
// The target is the measured trimmed average (the eye ignores the extremes), or for a frame
// exposed for itself the log-average of Reinhard's eq. 1, as `chiaro tonemap` uses.
#include "common/adaptation.glsl"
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
        current = adaptLuminance(current, target, uAdapt.dt, uAdapt.tauLight, uAdapt.tauDark);
    }
    current = clamp(current, uAdapt.minLuminance, uAdapt.maxLuminance);
    adaptedLuminance = current;
    targetLuminance = target;
    measuredLuminance = measured;
    ev100 = ev100FromLuminance(current);
    exposure = uAdapt.key / current;
}
