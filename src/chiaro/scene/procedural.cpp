#include "chiaro/scene/procedural.h"

#include "chiaro/core/error.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <numbers>

namespace chiaro {

namespace {
constexpr float kPi = std::numbers::pi_v<float>;

UvRect subRect(UvRect r, float s0, float t0, float s1, float t1) {
    const float w = r.z - r.x, h = r.w - r.y;
    return {r.x + s0 * w, r.y + t0 * h, r.x + s1 * w, r.y + t1 * h};
}
} // namespace

Mesh makeParametric(int nu, int nv, const std::function<glm::vec3(float, float)>& p, UvRect chart) {
    Mesh m;
    nu = std::max(nu, 1);
    nv = std::max(nv, 1);
    for (int j = 0; j <= nv; ++j)
        for (int i = 0; i <= nu; ++i) {
            const float s = float(i) / float(nu), t = float(j) / float(nv);
            m.positions.push_back(p(s, t));
            m.uvs.emplace_back(chart.x + s * (chart.z - chart.x),
                               chart.y + t * (chart.w - chart.y));
        }
    const auto at = [&](int i, int j) { return std::uint32_t(j * (nu + 1) + i); };
    for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
            m.triangles.emplace_back(at(i, j), at(i + 1, j), at(i + 1, j + 1));
            m.triangles.emplace_back(at(i, j), at(i + 1, j + 1), at(i, j + 1));
        }
    // Poles and other collapsed edges give zero-area triangles: drop them.
    std::vector<glm::uvec3> kept;
    for (const auto& t : m.triangles) {
        const glm::vec3 c =
            glm::cross(m.positions[t.y] - m.positions[t.x], m.positions[t.z] - m.positions[t.x]);
        if (glm::dot(c, c) > 0.0f) kept.push_back(t);
    }
    m.triangles = std::move(kept);
    computeNormals(m);
    return m;
}

Mesh makeQuad(glm::vec3 origin, glm::vec3 edgeU, glm::vec3 edgeV, int cells, UvRect chart) {
    return makeParametric(
        cells, cells, [&](float s, float t) { return origin + s * edgeU + t * edgeV; }, chart);
}

Mesh makeSphere(glm::vec3 centre, float radius, int segments, UvRect chart) {
    return makeParametric(
        segments, std::max(2, segments / 2),
        [&](float s, float t) {
            const float phi = 2.0f * kPi * s, theta = kPi * (t - 0.5f); // latitude
            // Exact poles: cos(±π/2) rounds to ~4e-8, which would leave slivers of random
            // orientation instead of triangles that collapse and are dropped.
            if (t == 0.0f || t == 1.0f)
                return centre + glm::vec3(0.0f, t == 0.0f ? -radius : radius, 0.0f);
            return centre + radius * glm::vec3(std::cos(theta) * std::cos(phi), std::sin(theta),
                                               -std::cos(theta) * std::sin(phi));
        },
        chart);
}

Mesh makeTorus(glm::vec3 centre, float majorRadius, float minorRadius, int segments, UvRect chart) {
    return makeParametric(
        segments, std::max(3, segments / 3),
        [&](float s, float t) {
            const float a = 2.0f * kPi * s, b = 2.0f * kPi * t;
            const float ring = majorRadius + minorRadius * std::cos(b);
            return centre +
                   glm::vec3(ring * std::cos(a), minorRadius * std::sin(b), -ring * std::sin(a));
        },
        chart);
}

Mesh makeBox(glm::vec3 lo, glm::vec3 hi, UvRect chart) {
    const glm::vec3 d = hi - lo;
    const glm::vec3 x(d.x, 0, 0), y(0, d.y, 0), z(0, 0, d.z);
    // Six faces, each with edgeU × edgeV pointing out of the box; charts in a 3 × 2 grid
    // with a small gap so that dilation has room.
    struct Face {
        glm::vec3 origin, u, v;
    };
    const Face faces[6] = {{lo, z, y},     {lo + x, y, z}, {lo, x, z},
                           {lo + y, z, x}, {lo, y, x},     {lo + z, x, y}};
    Mesh m;
    for (int f = 0; f < 6; ++f) {
        const float s0 = float(f % 3) / 3.0f, t0 = float(f / 3) / 2.0f;
        const UvRect r =
            subRect(chart, s0 + 0.01f, t0 + 0.01f, s0 + 1.0f / 3.0f - 0.01f, t0 + 0.5f - 0.01f);
        m.append(makeQuad(faces[f].origin, faces[f].u, faces[f].v, 4, r));
    }
    return m;
}

Mesh makeBumpySphereOnPlane(std::size_t triangles) {
    const int segments = std::max(8, int(std::sqrt(double(triangles))));
    Mesh m = makeParametric(
        segments, segments / 2,
        [](float s, float t) {
            const float phi = 2.0f * kPi * s, theta = kPi * (t - 0.5f);
            if (t == 0.0f || t == 1.0f) return glm::vec3(0.0f, t == 0.0f ? 0.05f : 1.95f, 0.0f);
            const glm::vec3 n(std::cos(theta) * std::cos(phi), std::sin(theta),
                              -std::cos(theta) * std::sin(phi));
            // Bumps at a few frequencies: concave pockets give the rays something to hit.
            const float bump =
                0.06f * std::sin(23.0f * phi) * std::sin(17.0f * theta) +
                0.03f * std::sin(61.0f * phi + 3.0f * theta) * std::cos(47.0f * theta);
            return glm::vec3(0.0f, 1.0f, 0.0f) + (0.95f + bump) * n;
        },
        subRect(kFullAtlas, 0.0f, 0.5f, 1.0f, 1.0f));
    m.append(makeQuad({-3.0f, 0.0f, 3.0f}, {6.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -6.0f}, 16,
                      subRect(kFullAtlas, 0.0f, 0.0f, 0.5f, 0.5f)));
    return m;
}

Mesh makeDemoScene() {
    Mesh m = makeQuad({-3.0f, 0.0f, 3.0f}, {6.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -6.0f}, 24,
                      {0.01f, 0.01f, 0.49f, 0.49f});
    m.append(makeSphere({-1.2f, 1.0f, 0.3f}, 1.0f, 96, {0.51f, 0.01f, 0.99f, 0.25f}));
    m.append(makeTorus({1.4f, 0.3f, 0.9f}, 0.75f, 0.3f, 96, {0.51f, 0.27f, 0.99f, 0.49f}));
    m.append(makeBox({0.2f, 0.0f, -2.2f}, {1.8f, 1.6f, -0.8f}, {0.01f, 0.51f, 0.49f, 0.99f}));
    m.append(makeSphere({0.0f, 0.35f, -0.45f}, 0.35f, 48, {0.51f, 0.51f, 0.74f, 0.74f}));
    return m;
}

Mesh makeDeformingBar(float phase) {
    // A tube of length 3 and radius 0.25 along x on a 6 m floor; as `phase` goes 0 → 1 it
    // bends from lying flat into a half-circle arch standing on its ends.
    constexpr float kLength = 3.0f, kRadius = 0.25f;
    const float bend = kPi * std::clamp(phase, 0.0f, 1.0f);
    Mesh m = makeParametric(48, 16, [&](float u, float t) {
        const float a = bend * (u - 0.5f), phi = -2.0f * kPi * t; // faces outward
        glm::vec3 c(kLength * (u - 0.5f), kRadius, 0.0f), n1(0, 1, 0);
        if (bend > 1e-4f) {
            const float R = kLength / bend;
            c = glm::vec3(R * std::sin(a), kRadius + R * (std::cos(a) - std::cos(0.5f * bend)), 0);
            n1 = glm::vec3(std::sin(a), std::cos(a), 0.0f);
        }
        return c + kRadius * (std::cos(phi) * n1 + std::sin(phi) * glm::vec3(0, 0, 1));
    });
    m.append(makeQuad({-3.0f, 0.0f, 3.0f}, {6.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -6.0f}, 48));
    return m;
}

Mesh builtinMesh(std::string_view name) {
    if (name == "demo") return makeDemoScene();
    if (name == "bumpy-sphere") return makeBumpySphereOnPlane(std::size_t(1) << 20);
    if (name == "sphere-on-plane") { // small (1.8k vertices): the slow methods' test mesh
        Mesh m = makeQuad({-3.0f, 0.0f, 3.0f}, {6.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -6.0f}, 24);
        m.append(makeSphere({0.0f, 1.05f, 0.0f}, 1.0f, 48));
        return m;
    }
    if (name == "deforming") return makeDeformingBar(0.5f);
    throw UsageError(fmt::format("unknown built-in 'builtin:{}' (scenes: builtin, "
                                 "builtin:spheres, builtin:cubemap, builtin:cornell; meshes: "
                                 "builtin:demo, builtin:bumpy-sphere, builtin:sphere-on-plane, "
                                 "builtin:deforming)",
                                 name));
}

bool isBuiltinMesh(std::string_view argument, std::string_view* name) {
    constexpr std::string_view kPrefix = "builtin:";
    if (!argument.starts_with(kPrefix)) return false;
    if (name) *name = argument.substr(kPrefix.size());
    return true;
}

} // namespace chiaro
