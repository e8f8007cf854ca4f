#pragma once
// Lets the headers under shaders/common/ compile as C++: glm spells GLSL's types and
// built-ins the same way (vec3, mat3, dot, clamp, mix, log2), so one formula serves both
// the CPU reference and the GPU pass. Include a shared header through this file, inside
// namespace chiaro::glsl, and never include glm's GLSL names into other namespaces.
#include "chiaro/core/fast_math.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <glm/common.hpp>
#include <glm/exponential.hpp>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

// In GLSL the shader loader defines CHIARO_FN as nothing and CHIARO_CONST as `const`
// (shaders/check_glsl.sh does so); in C++ functions must be inline,
// and are forced inline so that per-pixel span loops over them can vectorise.
#define CHIARO_FN [[gnu::always_inline]] inline
#define CHIARO_CONST inline constexpr
// GLSL's `precise` (no fused a*b+c on the GPU); C++ builds never contract (no -mfma, and the
// bit-exact code is compiled with -ffp-contract=off).
#define CHIARO_PRECISE

namespace chiaro::glsl {
using glm::cross;
using glm::dot;
using glm::ivec2;
using glm::ivec4;
using glm::length;
using glm::mat3;
using glm::mat4;
using glm::mix;
using glm::normalize;
using glm::vec2;
using glm::vec3;
using glm::vec4;
using uint = std::uint32_t;
// GLSL's bitfieldReverse; glm's generic version is several times slower than this.
[[gnu::always_inline]] inline uint bitfieldReverse(uint x) {
    x = ((x >> 1u) & 0x55555555u) | ((x & 0x55555555u) << 1u);
    x = ((x >> 2u) & 0x33333333u) | ((x & 0x33333333u) << 2u);
    x = ((x >> 4u) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4u);
    return __builtin_bswap32(x);
}
using glm::floor;
using glm::uvec2;
// GLSL's bit casts and rounding built-ins.
[[gnu::always_inline]] inline uint floatBitsToUint(float x) {
    return std::bit_cast<uint>(x);
}
[[gnu::always_inline]] inline int floatBitsToInt(float x) {
    return std::bit_cast<int>(x);
}
[[gnu::always_inline]] inline float uintBitsToFloat(uint x) {
    return std::bit_cast<float>(x);
}
[[gnu::always_inline]] inline float intBitsToFloat(int x) {
    return std::bit_cast<float>(x);
}
// Ties to even, as GLSL's roundEven (the default rounding mode is round-to-nearest-even).
[[gnu::always_inline]] inline float roundEven(float x) {
    return std::nearbyint(x);
}
using std::abs;
using std::acos;
using std::ceil;
// GLSL's two-argument atan is C's atan2.
[[gnu::always_inline]] inline float atan(float y, float x) {
    return std::atan2(y, x);
}
using std::atan;
using std::cos;
using std::exp;
using std::floor;
using std::sin;
using std::sqrt;
using std::tan;
[[gnu::always_inline]] inline float fract(float x) {
    return x - std::floor(x);
}
[[gnu::always_inline]] inline vec2 fract(vec2 v) {
    return vec2(fract(v.x), fract(v.y));
}
[[gnu::always_inline]] inline float sign(float x) {
    return x > 0.0f ? 1.0f : (x < 0.0f ? -1.0f : 0.0f);
}

// Transcendentals go to chiaro's vectorisable versions (fast_math.h, relative error
// ~1e-7, finer than a GPU's built-ins), so CPU span loops over the shared curves
// vectorise. As in GLSL, results are undefined for x <= 0 in log, log2 and pow.
[[gnu::always_inline]] inline float log(float x) {
    return fastLog(x);
}
[[gnu::always_inline]] inline float log2(float x) {
    return fastLog2(x);
}
[[gnu::always_inline]] inline float exp2(float x) {
    return fastExp2(x);
}
[[gnu::always_inline]] inline float pow(float x, float y) {
    return fastPow(x, y);
}
[[gnu::always_inline]] inline vec3 log2(vec3 v) {
    return vec3(fastLog2(v.x), fastLog2(v.y), fastLog2(v.z));
}
// pow where the result amplifies the error of the base (PQ's exponent 78.84 turns fastPow's
// 1e-6 into 2 codes of 16 bits): the C library's, in double. The GLSL side of a header that
// needs it declares the built-in under this name unless CHIARO_HAVE_POW_ACCURATE is set.
#define CHIARO_HAVE_POW_ACCURATE 1
inline float powAccurate(float x, float y) {
    return float(std::pow(double(x), double(y)));
}
[[gnu::always_inline]] inline vec3 pow(vec3 x, vec3 y) {
    return vec3(fastPow(x.x, y.x), fastPow(x.y, y.y), fastPow(x.z, y.z));
}

// min/max/clamp as bit masks: exact, and unlike a select they do not make GCC 12 turn the
// caller's loop into branches (a select feeding bit tricks or divisions does). (The
// arithmetic form (a + b - |a - b|) / 2 is not exact: its rounding error is relative to
// the larger argument, so min(143, 1) came out 1 - 8e-6.) NaN arguments give b.
[[gnu::always_inline]] inline float maskSelect(bool first, float a, float b) {
    const std::uint32_t m = 0u - std::uint32_t(first);
    return std::bit_cast<float>((std::bit_cast<std::uint32_t>(a) & m) |
                                (std::bit_cast<std::uint32_t>(b) & ~m));
}
[[gnu::always_inline]] inline float max(float a, float b) {
    return maskSelect(a > b, a, b);
}
[[gnu::always_inline]] inline float min(float a, float b) {
    return maskSelect(a < b, a, b);
}
[[gnu::always_inline]] inline float clamp(float x, float lo, float hi) {
    return min(max(x, lo), hi);
}
[[gnu::always_inline]] inline vec3 max(vec3 a, vec3 b) {
    return vec3(max(a.x, b.x), max(a.y, b.y), max(a.z, b.z));
}
[[gnu::always_inline]] inline vec3 min(vec3 a, vec3 b) {
    return vec3(min(a.x, b.x), min(a.y, b.y), min(a.z, b.z));
}
[[gnu::always_inline]] inline vec3 clamp(vec3 x, float lo, float hi) {
    return min(max(x, vec3(lo)), vec3(hi));
}
// GLSL step(edge, x) = x < edge ? 0 : 1, from the sign bit rather than a select.
[[gnu::always_inline]] inline float step(float edge, float x) {
    return 0.5f + std::copysign(0.5f, x - edge);
}
} // namespace chiaro::glsl
