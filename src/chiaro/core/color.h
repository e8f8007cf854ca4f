#pragma once
// Colour helpers: Rec.709 luminance, sRGB OETF/EOTF, Rec.709 <-> XYZ.
// The formulas live in shaders/common/color.glsl, shared with the GPU.
#include "chiaro/core/glsl.h"

namespace chiaro::glsl {
#include "common/color.glsl"
} // namespace chiaro::glsl

namespace chiaro {
using glsl::luminance;
using glsl::rec709ToXyz;
using glsl::srgbEotf;
using glsl::srgbOetf;
using glsl::xyzToRec709;

/// Luminance of interleaved RGB at p (the hot-loop form).
inline float luminanceOf(const float* p) {
    return glsl::luminance(glsl::vec3(p[0], p[1], p[2]));
}
} // namespace chiaro
