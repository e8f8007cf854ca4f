#include "chiaro/env/sh9.h"

#include "chiaro/core/glsl.h"
#include "chiaro/core/parallel.h"
#include "chiaro/env/environment.h"

#include <cmath>

namespace chiaro::glsl {
#include "common/lighting.glsl"
#include "common/ibl.glsl"
#include "common/sh9.glsl"
} // namespace chiaro::glsl

namespace chiaro::env {

namespace {
constexpr float kZonal[9] = {3.14159265f, 2.0943951f, 2.0943951f, 2.0943951f, 0.78539816f,
                             0.78539816f, 0.78539816f, 0.78539816f, 0.78539816f};

glm::vec3 texelDir(int x, int y, int W, int H) {
    return equirectTexelDirection(x, y, W, H);
}
} // namespace

std::array<glm::vec4, 9> Sh9::irradianceCoefficients() const {
    std::array<glm::vec4, 9> e{};
    for (int i = 0; i < 9; ++i) e[std::size_t(i)] = glm::vec4(kZonal[i] * radiance[std::size_t(i)], 0.0f);
    return e;
}

glm::vec3 Sh9::irradiance(glm::vec3 n) const {
    std::array<glm::vec4, 9> e = irradianceCoefficients();
    return glsl::sh9Irradiance(e.data(), n);
}

Sh9 projectSh9(const Image& e) {
    const int W = e.width(), H = e.height();
    using Sums = std::array<glm::dvec3, 9>;
    const Sums sums = deterministicReduceRows<Sums>(
        H, Sums{},
        [&](int y0, int y1) {
            Sums s{};
            for (int y = y0; y < y1; ++y) {
                const double dw = equirectTexelSolidAngle(y, W, H);
                const float* row = e.row(y);
                for (int x = 0; x < W; ++x) {
                    const glsl::Sh9Basis b = glsl::sh9Basis(texelDir(x, y, W, H));
                    const float basis[9] = {b.a.x, b.a.y, b.a.z, b.a.w, b.b.x,
                                            b.b.y, b.b.z, b.b.w, b.c};
                    const glm::dvec3 L(row[3 * x], row[3 * x + 1], row[3 * x + 2]);
                    for (int i = 0; i < 9; ++i) s[std::size_t(i)] += L * (dw * basis[i]);
                }
            }
            return s;
        },
        [](Sums a, const Sums& b) {
            for (int i = 0; i < 9; ++i) a[std::size_t(i)] += b[std::size_t(i)];
            return a;
        });
    Sh9 out;
    for (int i = 0; i < 9; ++i) out.radiance[std::size_t(i)] = glm::vec3(sums[std::size_t(i)]);
    return out;
}

glm::dvec3 exactIrradiance(const Image& e, glm::vec3 n) {
    const int W = e.width(), H = e.height();
    n = glm::normalize(n);
    return deterministicReduceRows<glm::dvec3>(
        H, glm::dvec3(0),
        [&](int y0, int y1) {
            glm::dvec3 s(0);
            for (int y = y0; y < y1; ++y) {
                const double dw = equirectTexelSolidAngle(y, W, H);
                for (int x = 0; x < W; ++x) {
                    const float c = glm::dot(n, texelDir(x, y, W, H));
                    if (c > 0) s += glm::dvec3(e.rgb(x, y)) * (dw * c);
                }
            }
            return s;
        },
        [](glm::dvec3 a, glm::dvec3 b) { return a + b; });
}

Image irradianceMap(const Image& equirect, int width) {
    const Image src = downsampleEquirect(equirect, 256);
    const int W = src.width(), H = src.height();
    std::vector<glm::vec3> dirs, power; // each source texel: direction, L dw
    for (int y = 0; y < H; ++y) {
        const float dw = float(equirectTexelSolidAngle(y, W, H));
        for (int x = 0; x < W; ++x) {
            dirs.push_back(texelDir(x, y, W, H));
            power.push_back(src.rgb(x, y) * dw);
        }
    }
    const int outW = width, outH = width / 2;
    Image out(outW, outH, 3);
    parallelRows(outH, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < outW; ++x) {
                const glm::vec3 n = texelDir(x, y, outW, outH);
                glm::vec3 s(0);
                for (std::size_t i = 0; i < dirs.size(); ++i)
                    s += power[i] * std::max(glm::dot(n, dirs[i]), 0.0f);
                out.setRgb(x, y, s);
            }
    }, 1);
    return out;
}

} // namespace chiaro::env
