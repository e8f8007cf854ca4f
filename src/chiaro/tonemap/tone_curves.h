#pragma once
// The tone curves of shaders/common/tone_curves.glsl, compiled as C++. The GPU renderer
// includes the same file, so the CPU reference and the shader cannot drift apart.
#include "chiaro/core/glsl.h"

namespace chiaro::glsl {
#include "common/tone_curves.glsl"
} // namespace chiaro::glsl

namespace chiaro {
using glsl::acesHill;
using glsl::acesNarkowicz;
using glsl::agx;
using glsl::drago2003;
using glsl::hable;
using glsl::pbrNeutral;
using glsl::reinhardExtended;
using glsl::wardContrastScale;
} // namespace chiaro
