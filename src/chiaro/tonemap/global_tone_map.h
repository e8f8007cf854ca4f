#pragma once
// shaders/common/global_tone_map.glsl compiled as C++: the GPU tone-mapping pass's
// per-pixel function, used on the CPU by the tests that hold the two against each other.
#include "chiaro/core/color.h"
#include "chiaro/tonemap/tone_curves.h"

namespace chiaro::glsl {
#include "common/global_tone_map.glsl"
} // namespace chiaro::glsl
