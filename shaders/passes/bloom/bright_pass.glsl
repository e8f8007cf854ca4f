// The part of a colour above a threshold T (cd/m²), with a soft knee of width
// knee·T around it (quadratic blend), as the bloom prefilter and composite both need it.
// The weight is applied to the whole colour, so hue is kept.
#ifndef CHIARO_BRIGHT_PASS_GLSL
#define CHIARO_BRIGHT_PASS_GLSL

#include "common/bloom_params.glsl"
#include "common/luminance_layout.glsl"

layout(std140, binding = 0) uniform BloomBlock { BloomParams uBloom; };

vec3 brightPart(vec3 c, float threshold, float kneeFraction) {
    float L = max(max(c.r, c.g), c.b);
    float knee = threshold * kneeFraction + 1e-6f;
    float soft = clamp(L - threshold + knee, 0.0f, 2.0f * knee);
    soft = soft * soft / (4.0f * knee);
    float w = max(soft, L - threshold) / max(L, 1e-6f);
    return c * clamp(w, 0.0f, 1.0f);
}

// The threshold: absolute, or a multiple of the adapted luminance kept on the GPU.
float bloomThreshold() {
    return uBloom.relative != 0 ? uBloom.threshold * adaptedLuminance : uBloom.threshold;
}

#endif
