#include "chiaro/env/sh9.h"

#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/core/parallel.h"
#include "chiaro/env/environment.h"

#include <cmath>

namespace chiaro::glsl {
#include "common/ibl.glsl"
#include "common/lighting.glsl"
#include "common/sh9.glsl"
} // namespace chiaro::glsl

namespace chiaro::env {

namespace {
constexpr float kZonal[9] = {3.14159265f, 2.0943951f,  2.0943951f,  2.0943951f, 0.78539816f,
                             0.78539816f, 0.78539816f, 0.78539816f, 0.78539816f};

glm::vec3 texelDir(int x, int y, int W, int H) {
    return equirectTexelDirection(x, y, W, H);
}
} // namespace

std::array<glm::vec4, 9> Sh9::irradianceCoefficients() const {
    std::array<glm::vec4, 9> e{};
    for (int i = 0; i < 9; ++i)
        e[std::size_t(i)] = glm::vec4(kZonal[i] * radiance[std::size_t(i)], 0.0f);
    return e;
}

glm::vec3 Sh9::irradiance(glm::vec3 n) const {
    std::array<glm::vec4, 9> e = irradianceCoefficients();
    return glsl::sh9Irradiance(e.data(), n);
}

Sh9 projectSh9(const Image& e) {
    if (e.channels() != 3) throw Error("projectSh9: the equirect must be RGB (3 channels)");
    const int W = e.width(), H = e.height();
    // Separable: for a texel at polar angle theta and azimuth phi the direction is
    // (st sp, ct, -st cp). Per row, the radiance is summed against the five azimuthal
    // factors 1, cos phi, sin phi, cos 2phi, sin 2phi (a contiguous, vectorisable pass over
    // the row: the projection runs at the speed of reading the map), and the row's sums are
    // then turned into the nine coefficients with the row's theta terms, in double.
    const std::size_t w = std::size_t(W);
    std::vector<float> cp(w), sp(w), c2(w), s2(w);
    for (int x = 0; x < W; ++x) {
        const glm::vec3 d = texelDir(x, H / 2, W, H); // on the equator: (sp, 0, -cp)
        const float sx = d.x, cx = -d.z, n = std::sqrt(sx * sx + cx * cx);
        sp[std::size_t(x)] = sx / n;
        cp[std::size_t(x)] = cx / n;
        c2[std::size_t(x)] =
            cp[std::size_t(x)] * cp[std::size_t(x)] - sp[std::size_t(x)] * sp[std::size_t(x)];
        s2[std::size_t(x)] = 2 * sp[std::size_t(x)] * cp[std::size_t(x)];
    }
    // The factors repeated for each channel of a texel: f3[k][3x + c] = factor k of column x.
    std::array<std::vector<float>, 4> f3;
    for (auto& f : f3) f.resize(3 * w);
    for (std::size_t x = 0; x < w; ++x)
        for (std::size_t c = 0; c < 3; ++c) {
            f3[0][3 * x + c] = cp[x];
            f3[1][3 * x + c] = sp[x];
            f3[2][3 * x + c] = c2[x];
            f3[3][3 * x + c] = s2[x];
        }
    using Sums = std::array<glm::dvec3, 9>;
    const Sums sums = deterministicReduceRows<Sums>(
        H, Sums{},
        [&](int y0, int y1) {
            Sums s{};
            for (int y = y0; y < y1; ++y) {
                const double dw = equirectTexelSolidAngle(y, W, H);
                const glm::vec3 dc = texelDir(0, y, W, H);
                const double ct = dc.y, st = std::sqrt(std::max(0.0, 1.0 - ct * ct));
                const float* row = e.row(y);
                // r[c][k]: channel c against factor k (1, cos, sin, cos 2, sin 2). The row is
                // read as one flat run of RGB floats against factors repeated per channel, in
                // 24 independent lanes (a multiple of 3 and of the vector width, so each lane
                // keeps one channel): contiguous loads that vectorise without reassociating.
                constexpr int kLanes = 24;
                float lanes[5][kLanes] = {};
                const std::size_t n = 3 * w;
                std::size_t i = 0;
                for (; i + kLanes <= n; i += kLanes)
                    for (int j = 0; j < kLanes; ++j) {
                        const float L = row[i + std::size_t(j)];
                        lanes[0][j] += L;
                        lanes[1][j] += L * f3[0][i + std::size_t(j)];
                        lanes[2][j] += L * f3[1][i + std::size_t(j)];
                        lanes[3][j] += L * f3[2][i + std::size_t(j)];
                        lanes[4][j] += L * f3[3][i + std::size_t(j)];
                    }
                double r[3][5] = {};
                for (; i < n; ++i) { // the tail (W not a multiple of 8)
                    const float L = row[i];
                    const int c = int(i % 3);
                    r[c][0] += L;
                    for (int k = 0; k < 4; ++k) r[c][k + 1] += L * f3[k][i];
                }
                for (int k = 0; k < 5; ++k)
                    for (int j = 0; j < kLanes; ++j) r[j % 3][k] += lanes[k][j];
                for (int c = 0; c < 3; ++c) {
                    const double S0 = r[c][0], Sc = r[c][1], Ss = r[c][2], Sc2 = r[c][3],
                                 Ss2 = r[c][4];
                    // x = st sp, y = ct, z = -st cp; sp² = (1 - cos2)/2, cp² = (1 + cos2)/2.
                    const double yx[9] = {0.282095 * S0,
                                          0.488603 * ct * S0,
                                          -0.488603 * st * Sc,
                                          0.488603 * st * Ss,
                                          1.092548 * st * ct * Ss,
                                          -1.092548 * ct * st * Sc,
                                          0.315392 * (3 * st * st * 0.5 * (S0 + Sc2) - S0),
                                          -1.092548 * st * st * 0.5 * Ss2,
                                          0.546274 * (st * st * 0.5 * (S0 - Sc2) - ct * ct * S0)};
                    for (int i = 0; i < 9; ++i) s[std::size_t(i)][c] += dw * yx[i];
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
    parallelRows(
        outH,
        [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = 0; x < outW; ++x) {
                    const glm::vec3 n = texelDir(x, y, outW, outH);
                    glm::vec3 s(0);
                    for (std::size_t i = 0; i < dirs.size(); ++i)
                        s += power[i] * std::max(glm::dot(n, dirs[i]), 0.0f);
                    out.setRgb(x, y, s);
                }
        },
        1);
    return out;
}

} // namespace chiaro::env
