#pragma once
// Lets the headers under shaders/common/ compile as C++: glm spells GLSL's types and
// built-ins the same way (vec3, mat3, dot, clamp, mix, log2), so one formula serves both
// the CPU reference and the GPU pass. Include a shared header through this file, inside
// namespace chiaro::glsl, and never include glm's GLSL names into other namespaces.
#include "chiaro/core/fast_math.h"

#include <cmath>
#include <glm/common.hpp>
#include <glm/exponential.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

// In GLSL the shader loader defines CHIARO_FN as nothing; in C++ functions must be inline.
#define CHIARO_FN inline
#define CHIARO_CONST inline constexpr

namespace chiaro::glsl {
using glm::clamp;
using glm::dot;
using glm::exp;
using glm::exp2;
using glm::log;
using glm::log2;
using glm::mat3;
using glm::max;
using glm::min;
using glm::mix;
using glm::pow;
using glm::vec2;
using glm::vec3;
using glm::vec4;
inline float log10(float x) {
    return std::log10(x);
}
} // namespace chiaro::glsl
