#pragma once
// Spherical harmonics of order 3 and 4 (9 or 16 coefficients; bands l < order) for
// precomputed radiance transfer: the projection of an environment's radiance and the
// rotation of coefficients, so a turning environment relights a PRT bake at no precompute
// cost. The basis, its order and its axes are common/sh.glsl's (its first nine functions
// are common/sh9.glsl's, so order 3 here equals projectSh9).
#include "chiaro/core/image.h"

#include <array>
#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <span>
#include <vector>

namespace chiaro::env {

/// Coefficients of an order: order² (order 1..4).
constexpr int shCoefficientCount(int order) {
    return order * order;
}

/// Y_0 .. Y_15 at the unit direction `d` (common/sh.glsl's sh16Basis).
std::array<float, 16> shBasis(glm::vec3 d);

/// The radiance coefficients L_i = ∫ L(ω) Y_i(ω) dω of an RGB equirect (chiaro/env's layout)
/// for i < order², each texel weighted by its exact solid angle; rows are summed in double
/// in fixed blocks (the same result for any thread count). Units of the radiance (cd/m²).
/// Throws Error for an order outside 1..4 or an image that is not RGB.
std::vector<glm::vec3> projectSh(const Image& equirect, int order);

/// f(ω) = Σ c_i Y_i(ω) for i < c.size() (a square count, at most 16).
glm::vec3 evaluateSh(std::span<const glm::vec3> c, glm::vec3 d);

/// The linear map of SH coefficients that rotates the function they describe: for
/// g(ω) = f(R⁻¹ω) (f turned by R), g's coefficients are `apply(f's)`. Rotations keep every
/// band to itself, so the map is block-diagonal, one (2l+1)² block per band.
///
/// Method: each block is fitted from point values. A band-l function is fixed by its values
/// at 2l+1 points in general position (the idea of the zonal-harmonic rotation, Sloan's
/// "Stupid SH tricks" §"Rotation"); here 64 Fibonacci-sphere points are fitted by least
/// squares in double, which is exact for band-limited functions and well conditioned for
/// every band (B Bᵀ ≈ (64/4π) I). Building and applying it costs ~20 µs (`prt render
/// --stats-json`'s rotate_us); it is accurate to float precision (~1e-6), tested against
/// point evaluation.
class ShRotation {
  public:
    /// `rotation` a proper rotation (orthonormal, determinant 1); order 1..4.
    ShRotation(const glm::mat3& rotation, int order);
    int order() const { return m_order; }
    /// Rotated coefficients of `in` (order² entries).
    std::vector<glm::vec3> apply(std::span<const glm::vec3> in) const;
    /// The map's entry (i, j): out_i = Σ_j M_ij in_j.
    float at(int i, int j) const { return m_matrix[std::size_t(i * 16 + j)]; }

  private:
    int m_order;
    std::array<float, 256> m_matrix{};
};

/// The rotation that turns the environment by `degrees` about +Y (EnvironmentLight's
/// rotationDegrees and turnAboutY's convention: +90 takes what was at -Z to -X).
glm::mat3 rotationAboutY(float degrees);

} // namespace chiaro::env
