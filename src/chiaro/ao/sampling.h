#pragma once
// The sampling sequences of shaders/common/sampling.glsl, compiled as C++; the GPU AO
// passes include the same file.
#include "chiaro/core/glsl.h"

#include <glm/mat3x3.hpp>

namespace chiaro::glsl {
#include "common/sampling.glsl"
} // namespace chiaro::glsl

namespace chiaro {
using glsl::concentricDisk;
using glsl::cosineHemisphere;
using glsl::frameAround;
using glsl::hashCombine;
using glsl::hashPcg;
using glsl::owenScramble;
using glsl::random2;
using glsl::scrambledSobol2;
using glsl::sobolSeeds;
} // namespace chiaro
