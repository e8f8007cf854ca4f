#include "chiaro/env/cube_map.h"

#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/core/parallel.h"
#include "chiaro/env/environment.h"

#include <algorithm>
#include <cmath>

namespace chiaro::glsl {
#include "common/ibl.glsl"
#include "common/lighting.glsl"
} // namespace chiaro::glsl

namespace chiaro::env {

CubeMap::CubeMap(int size) : m_size(size) {
    if (size < 1) throw Error("a cube map needs faces of at least 1x1");
    for (auto& f : m_faces) f = Image(size, size, 3);
}

glm::vec3 CubeMap::texelDirection(int f, int x, int y) const {
    const float n = float(m_size);
    return glm::normalize(glsl::cubeDirection(
        f, {2.0f * (float(x) + 0.5f) / n - 1.0f, 2.0f * (float(y) + 0.5f) / n - 1.0f}));
}

double CubeMap::texelSolidAngle(int x, int y) const {
    const float n = float(m_size);
    const glm::vec2 st0(2.0f * float(x) / n - 1.0f, 2.0f * float(y) / n - 1.0f);
    const glm::vec2 st1(2.0f * float(x + 1) / n - 1.0f, 2.0f * float(y + 1) / n - 1.0f);
    return std::abs(glsl::cubeTexelSolidAngle(st0, st1));
}

namespace {
/// GL's table 8.19: the face direction d falls on and the point (s, t) in [-1, 1]² on it.
int faceOf(glm::vec3 d, float& s, float& t) {
    const glm::vec3 a = glm::abs(d);
    if (a.x >= a.y && a.x >= a.z) {
        s = (d.x > 0 ? -d.z : d.z) / a.x;
        t = -d.y / a.x;
        return d.x > 0 ? 0 : 1;
    }
    if (a.y >= a.z) {
        s = d.x / a.y;
        t = (d.y > 0 ? d.z : -d.z) / a.y;
        return d.y > 0 ? 2 : 3;
    }
    s = (d.z > 0 ? d.x : -d.x) / a.z;
    t = -d.y / a.z;
    return d.z > 0 ? 4 : 5;
}
} // namespace

glm::vec3 CubeMap::sample(glm::vec3 d) const {
    float sc, tc;
    const int f = faceOf(d, sc, tc);
    const float n = float(m_size);
    const float fx = (sc + 1.0f) * 0.5f * n - 0.5f, fy = (tc + 1.0f) * 0.5f * n - 0.5f;
    const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    const float ax = fx - float(x0), ay = fy - float(y0);
    // A tap past the face's edge is the texel of the neighbouring face in that direction
    // (nearest), so filtering is seamless as GL_TEXTURE_CUBE_MAP_SEAMLESS makes it.
    auto at = [&](int x, int y) {
        if (x >= 0 && y >= 0 && x < m_size && y < m_size) return m_faces[std::size_t(f)].rgb(x, y);
        const glm::vec3 dir = glsl::cubeDirection(
            f, {2.0f * (float(x) + 0.5f) / n - 1.0f, 2.0f * (float(y) + 0.5f) / n - 1.0f});
        float s, t;
        const int g = faceOf(dir, s, t);
        const int gx = std::clamp(int((s + 1.0f) * 0.5f * n), 0, m_size - 1);
        const int gy = std::clamp(int((t + 1.0f) * 0.5f * n), 0, m_size - 1);
        return m_faces[std::size_t(g)].rgb(gx, gy);
    };
    return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), ax),
                    glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), ax), ay);
}

CubeMap CubeMap::downsampled() const {
    const int n = std::max(m_size / 2, 1);
    CubeMap out(n);
    for (int f = 0; f < 6; ++f)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                glm::dvec3 sum(0);
                double w = 0;
                for (int j = 0; j < 2; ++j)
                    for (int i = 0; i < 2; ++i) {
                        const int sx = std::min(2 * x + i, m_size - 1);
                        const int sy = std::min(2 * y + j, m_size - 1);
                        const double a = texelSolidAngle(sx, sy);
                        sum += a * glm::dvec3(m_faces[std::size_t(f)].rgb(sx, sy));
                        w += a;
                    }
                out.face(f).setRgb(x, y, glm::vec3(sum / w));
            }
    return out;
}

namespace {
/// The cube seen in a mirror x -> -x: +X and -X trade places and every face flips left to
/// right. GL's faces are laid out for a left-handed view (RenderMan's, DirectX's): a cross
/// of them, looked at from inside, would show this right-handed world mirrored.
CubeMap mirroredX(const CubeMap& c) {
    const int n = c.size();
    CubeMap out(n);
    const int partner[6] = {1, 0, 2, 3, 4, 5};
    for (int f = 0; f < 6; ++f)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                out.face(partner[f]).setRgb(n - 1 - x, y, c.face(f).rgb(x, y));
    return out;
}
// Cell (column, row) of each GL face (+X -X +Y -Y +Z -Z) in the crosses.
constexpr int kHorizontalCells[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {3, 1}};
constexpr int kVerticalCells[6][2] = {{2, 1}, {0, 1}, {1, 0}, {1, 2}, {1, 1}, {1, 3}};
} // namespace

Image cubeToCross(const CubeMap& cube) {
    const CubeMap c = mirroredX(cube);
    const int n = c.size();
    Image out(4 * n, 3 * n, 3);
    for (int f = 0; f < 6; ++f)
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x)
                out.setRgb(kHorizontalCells[f][0] * n + x, kHorizontalCells[f][1] * n + y,
                           c.face(f).rgb(x, y));
    return out;
}

CubeMap crossToCube(const Image& cross, bool vertical) {
    const int n = vertical ? cross.width() / 3 : cross.width() / 4;
    if (n < 1 || cross.width() != (vertical ? 3 : 4) * n ||
        cross.height() != (vertical ? 4 : 3) * n)
        throw Error("a cube cross must be 4:3 (horizontal) or 3:4 (vertical) in whole cells");
    CubeMap cube(n);
    for (int f = 0; f < 6; ++f) {
        const int cx = (vertical ? kVerticalCells : kHorizontalCells)[f][0];
        const int cy = (vertical ? kVerticalCells : kHorizontalCells)[f][1];
        const bool flip = vertical && f == 5; // -Z hangs below -Y upside down
        for (int y = 0; y < n; ++y)
            for (int x = 0; x < n; ++x) {
                const int sx = flip ? n - 1 - x : x, sy = flip ? n - 1 - y : y;
                cube.face(f).setRgb(x, y, cross.rgb(cx * n + sx, cy * n + sy));
            }
    }
    return mirroredX(cube);
}

CubeMap equirectToCube(const Image& e, int size) {
    CubeMap cube(size);
    const float n = float(size);
    for (int f = 0; f < 6; ++f)
        parallelRows(size, [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = 0; x < size; ++x) {
                    glm::vec3 sum(0);
                    for (int j = 0; j < 2; ++j)
                        for (int i = 0; i < 2; ++i) {
                            const glm::vec2 st(
                                2.0f * (float(x) + 0.25f + 0.5f * float(i)) / n - 1.0f,
                                2.0f * (float(y) + 0.25f + 0.5f * float(j)) / n - 1.0f);
                            sum += sampleEquirect(e, glsl::cubeDirection(f, st));
                        }
                    cube.face(f).setRgb(x, y, 0.25f * sum);
                }
        });
    return cube;
}

Image cubeToEquirect(const CubeMap& cube, int width, int height) {
    Image out(width, height, 3);
    parallelRows(height, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < width; ++x) {
                glm::vec3 sum(0);
                for (int j = 0; j < 2; ++j)
                    for (int i = 0; i < 2; ++i)
                        sum += cube.sample(glsl::equirectDirection(
                            {(float(x) + 0.25f + 0.5f * float(i)) / float(width),
                             (float(y) + 0.25f + 0.5f * float(j)) / float(height)}));
                out.setRgb(x, y, 0.25f * sum);
            }
    });
    return out;
}

} // namespace chiaro::env
