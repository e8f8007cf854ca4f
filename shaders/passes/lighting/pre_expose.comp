// The frame's pre-exposure, before the lighting pass writes the HDR target: one invocation
// reads the previous frame's adaptation and luminance results (common/pre_exposure.glsl) and
// writes HdrTargetBlock.hdrPreExposure, which the writer and every reader of `hdr` use.
#include "common/luminance_layout.glsl"
#include "common/pre_exposure.glsl"

layout(local_size_x = 1) in;
layout(std430, binding = 7) buffer HdrTargetBlock { float hdrPreExposure; };
uniform float uTop;   // the fixed-range storage's window; 0 for a wide-range one
uniform float uFloor;

void main() {
    hdrPreExposure = nextPreExposure(exposure, adaptedLuminance, highLuminance, hdrPreExposure,
                                     uTop, uFloor);
}
