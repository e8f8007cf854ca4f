#pragma once
// Nine spherical-harmonic coefficients of an environment's radiance and the irradiance they
// give (Ramamoorthi & Hanrahan 2001): the basis and its order are common/sh9.glsl's.
// Also the exact irradiance, by direct integration, that the SH estimate is checked against.
#include "chiaro/core/image.h"

#include <array>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace chiaro::env {

struct Sh9 {
    /// L_lm, RGB, in the order of common/sh9.glsl; units of the radiance (cd/m²).
    std::array<glm::vec3, 9> radiance{};
    /// A_l L_lm per coefficient (A_0 = pi, A_1 = 2 pi / 3, A_2 = pi / 4), as vec4 for the
    /// lighting pass's block: sh9Irradiance of these is the irradiance, lux.
    std::array<glm::vec4, 9> irradianceCoefficients() const;
    /// E(n) in lux from the nine coefficients (clamped at 0, as the shader does).
    glm::vec3 irradiance(glm::vec3 n) const;
};

/// Projects an RGB equirect onto the basis with each texel's exact solid angle (row sums in
/// float lanes, rows combined in double in fixed blocks: the same result for any thread
/// count). Runs at 1.2x the time of a memcpy of the map (bench/env_bench).
Sh9 projectSh9(const Image& equirect);

/// E(n) = sum over texels of L max(n . w, 0) dw: the exact irradiance (lux) of the
/// equirect as given (piecewise constant texels), in double.
glm::dvec3 exactIrradiance(const Image& equirect, glm::vec3 n);

/// The exact irradiance map: for every texel direction of a `width` x width/2 equirect, the
/// irradiance from `equirect` reduced to at most 256 x 128 (solid-angle weighted; the cosine
/// lobe is smooth, so the reduction changes E by well under 1%).
Image irradianceMap(const Image& equirect, int width);

} // namespace chiaro::env
