#include "chiaro/env/sh.h"

#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/core/parallel.h"
#include "chiaro/env/environment.h"

#include <cmath>
#include <fmt/format.h>
#include <glm/trigonometric.hpp>

namespace chiaro::glsl {
#include "common/sh.glsl"
} // namespace chiaro::glsl

namespace chiaro::env {

namespace {
void checkOrder(int order, const char* what) {
    if (order < 1 || order > 4)
        throw Error(fmt::format("{}: the SH order must be 1..4 (got {})", what, order));
}
} // namespace

std::array<float, 16> shBasis(glm::vec3 d) {
    const glsl::Sh16Basis s = glsl::sh16Basis(d);
    std::array<float, 16> y{};
    for (int k = 0; k < 4; ++k) {
        y[std::size_t(k)] = s.a[k];
        y[std::size_t(4 + k)] = s.b[k];
        y[std::size_t(8 + k)] = s.c[k];
        y[std::size_t(12 + k)] = s.d[k];
    }
    return y;
}

std::vector<glm::vec3> projectSh(const Image& e, int order) {
    checkOrder(order, "projectSh");
    if (e.channels() != 3) throw Error("projectSh: the equirect must be RGB (3 channels)");
    const int W = e.width(), H = e.height(), n = shCoefficientCount(order);
    using Sums = std::array<glm::dvec3, 16>;
    const Sums sums = deterministicReduceRows<Sums>(
        H, Sums{},
        [&](int y0, int y1) {
            Sums s{};
            for (int y = y0; y < y1; ++y) {
                // A row's texels share the solid angle: sum L Y over the row in float, then
                // weight once (the basis is smooth, the row has at most a few thousand texels).
                std::array<glm::vec3, 16> row{};
                for (int x = 0; x < W; ++x) {
                    const std::array<float, 16> Y = shBasis(equirectTexelDirection(x, y, W, H));
                    const glm::vec3 L = e.rgb(x, y);
                    for (int i = 0; i < n; ++i) row[std::size_t(i)] += L * Y[std::size_t(i)];
                }
                const double dw = equirectTexelSolidAngle(y, W, H);
                for (int i = 0; i < n; ++i)
                    s[std::size_t(i)] += glm::dvec3(row[std::size_t(i)]) * dw;
            }
            return s;
        },
        [n](Sums a, const Sums& b) {
            for (int i = 0; i < n; ++i) a[std::size_t(i)] += b[std::size_t(i)];
            return a;
        });
    std::vector<glm::vec3> out(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) out[std::size_t(i)] = glm::vec3(sums[std::size_t(i)]);
    return out;
}

glm::vec3 evaluateSh(std::span<const glm::vec3> c, glm::vec3 d) {
    if (c.size() > 16) throw Error("evaluateSh: more than 16 coefficients");
    const std::array<float, 16> Y = shBasis(d);
    glm::vec3 f(0.0f);
    for (std::size_t i = 0; i < c.size(); ++i) f += c[i] * Y[i];
    return f;
}

ShRotation::ShRotation(const glm::mat3& R, int order) : m_order(order) {
    checkOrder(order, "ShRotation");
    const double det = glm::determinant(glm::dmat3(R));
    const glm::dmat3 rtr = glm::transpose(glm::dmat3(R)) * glm::dmat3(R);
    double offIdentity = 0;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            offIdentity = std::max(offIdentity, std::abs(rtr[i][j] - (i == j)));
    if (!(std::abs(det - 1.0) < 1e-3) || !(offIdentity < 1e-3)) // a shear of determinant 1 too
        throw Error(fmt::format("ShRotation: not a rotation (determinant {:.4g}, |RᵀR − I| {:.3g})",
                                det, offIdentity));
    // The fit points: a Fibonacci sphere, and the same points turned back by R.
    constexpr int K = 64;
    const glm::mat3 inverse = glm::transpose(R);
    std::array<std::array<float, 16>, K> at{}, atTurned{};
    for (int k = 0; k < K; ++k) {
        const double z = 1.0 - (2.0 * k + 1.0) / K, r = std::sqrt(1.0 - z * z);
        const double phi = 2.39996322972865332 * k; // the golden angle
        const glm::vec3 d(float(r * std::cos(phi)), float(z), float(r * std::sin(phi)));
        at[std::size_t(k)] = shBasis(d);
        atTurned[std::size_t(k)] = shBasis(inverse * d);
    }
    // For band l (indices l² .. l² + 2l): Y_j(R⁻¹d) = Σ_i M_ij Y_i(d) at every point, so
    // Mᵀ = A Bᵀ (B Bᵀ)⁻¹ with B_ik = Y_i(d_k), A_jk = Y_j(R⁻¹ d_k).
    for (int l = 0; l < order; ++l) {
        const int b0 = l * l, n = 2 * l + 1;
        double G[7][14] = {}, P[7][7] = {}; // G = [B Bᵀ | I] for Gauss-Jordan; P = A Bᵀ
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                double g = 0, p = 0;
                for (int k = 0; k < K; ++k) {
                    g += double(at[std::size_t(k)][std::size_t(b0 + i)]) *
                         at[std::size_t(k)][std::size_t(b0 + j)];
                    p += double(atTurned[std::size_t(k)][std::size_t(b0 + i)]) *
                         at[std::size_t(k)][std::size_t(b0 + j)];
                }
                G[i][j] = g;
                P[i][j] = p;
            }
        for (int i = 0; i < n; ++i) G[i][n + i] = 1;
        for (int c = 0; c < n; ++c) { // B Bᵀ is symmetric positive definite: no pivoting
            const double d = G[c][c];
            for (int j = 0; j < 2 * n; ++j) G[c][j] /= d;
            for (int r = 0; r < n; ++r)
                if (r != c) {
                    const double f = G[r][c];
                    for (int j = 0; j < 2 * n; ++j) G[r][j] -= f * G[c][j];
                }
        }
        for (int j = 0; j < n; ++j) // Mᵀ_ji = Σ_q P_jq G⁻¹_qi
            for (int i = 0; i < n; ++i) {
                double m = 0;
                for (int q = 0; q < n; ++q) m += P[j][q] * G[q][n + i];
                m_matrix[std::size_t((b0 + i) * 16 + b0 + j)] = float(m);
            }
    }
}

std::vector<glm::vec3> ShRotation::apply(std::span<const glm::vec3> in) const {
    const int n = shCoefficientCount(m_order);
    if (int(in.size()) != n)
        throw Error(fmt::format("ShRotation::apply: {} coefficients for order {} (needs {})",
                                in.size(), m_order, n));
    std::vector<glm::vec3> out(std::size_t(n), glm::vec3(0.0f));
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) out[std::size_t(i)] += at(i, j) * in[std::size_t(j)];
    return out;
}

glm::mat3 rotationAboutY(float degrees) {
    const float a = glm::radians(degrees), c = std::cos(a), s = std::sin(a);
    // Columns: the images of +X, +Y, +Z under turnAboutY (x' = c x + s z, z' = -s x + c z).
    return glm::mat3(glm::vec3(c, 0, -s), glm::vec3(0, 1, 0), glm::vec3(s, 0, c));
}

} // namespace chiaro::env
