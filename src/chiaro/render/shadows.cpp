#include "chiaro/render/shadows.h"

#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/trigonometric.hpp>

namespace chiaro::glsl {
#include "common/shadow_params.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

void ShadowSettings::validate() const {
    if (atlasSize < 256 || atlasSize > 16384 || !std::has_single_bit(unsigned(atlasSize)))
        throw ParameterError("shadow atlas", "must be a power of two within 256..16384");
    if (cascades < 1 || cascades > 4)
        throw ParameterError("shadow cascades", "must be within 1..4");
    if (!(splitLambda >= 0 && splitLambda <= 1))
        throw ParameterError("shadow split lambda", "must be within 0..1");
    if (!(cascadeBlend >= 0 && cascadeBlend <= 0.5f))
        throw ParameterError("cascade blend", "must be within 0..0.5");
    if (!(std::isfinite(maxDistance) && maxDistance >= 0))
        throw ParameterError("shadow distance", "must be finite and >= 0 (0: the scene's)");
    if (maxLights < 0 || maxLights > 8)
        throw ParameterError("shadowed lights", "must be within 0..8");
    if (!(pcfRadius >= 0.5f && pcfRadius <= 8))
        throw ParameterError("PCF radius", "must be within 0.5..8 texels");
    if (!(std::isfinite(lightRadius) && lightRadius >= 0 && lightRadius <= 10))
        throw ParameterError("light radius", "must be within 0..10 m");
    if (!(sunAngularRadiusDegrees >= 0 && sunAngularRadiusDegrees <= 10))
        throw ParameterError("sun angular radius", "must be within 0..10 degrees");
    if (!(std::isfinite(contactLength) && contactLength >= 0 && contactLength <= 10))
        throw ParameterError("contact shadow length", "must be within 0..10 m");
}

std::vector<float> cascadeSplits(float zNear, float zFar, int count, float lambda) {
    std::vector<float> z(std::size_t(count) + 1);
    for (int i = 0; i <= count; ++i) {
        const float t = float(i) / float(count);
        const float log = zNear * std::pow(zFar / zNear, t);
        const float uniform = zNear + (zFar - zNear) * t;
        z[std::size_t(i)] = lambda * log + (1 - lambda) * uniform;
    }
    z.front() = zNear;
    z.back() = zFar;
    return z;
}

std::pair<glm::vec3, float> frustumSliceSphere(const Camera& camera, float z0, float z1) {
    // A slice's corners at depth z lie z·t from the axis, t = |(tan x, tan y)|. The centre on
    // the axis at depth c equidistant from the near and far corners is
    //     c = (z0 + z1)(1 + t²) / 2,
    // or the far face's centre when that lies beyond it (a wide, shallow slice).
    const float ty = std::tan(glm::radians(camera.fovYDegrees) * 0.5f);
    const float tx = ty * camera.aspect();
    const float t2 = tx * tx + ty * ty;
    float c = 0.5f * (z0 + z1) * (1 + t2);
    if (c > z1) c = z1;
    const float r =
        std::sqrt(std::max((z1 - c) * (z1 - c) + z1 * z1 * t2, (c - z0) * (c - z0) + z0 * z0 * t2));
    const glm::vec3 forward = glm::normalize(camera.target - camera.eye);
    return {camera.eye + forward * c, r};
}

namespace {
glm::vec3 stableUp(glm::vec3 d) {
    return std::abs(d.y) > 0.99f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
}
} // namespace

ShadowView cascadeView(glm::vec3 direction, glm::vec3 centre, float radius, int size,
                       glm::vec3 sceneCentre, float sceneRadius) {
    const glm::vec3 d = glm::normalize(direction);
    // The light's frame turns only with the light, never with the camera: snapping in it
    // keeps texels fixed in the world.
    const glm::mat4 view = glm::lookAt(glm::vec3(0.0f), d, stableUp(d));
    const float texel = 2 * radius / float(size);
    glm::vec3 c = glm::vec3(view * glm::vec4(centre, 1.0f));
    c.x = std::floor(c.x / texel) * texel;
    c.y = std::floor(c.y / texel) * texel;
    // Depth: every caster of the scene, and the slice itself.
    const glm::vec3 s = glm::vec3(view * glm::vec4(sceneCentre, 1.0f));
    const float zNear = std::min(-s.z - sceneRadius, -c.z - radius);
    const float zFar = std::max(-s.z + sceneRadius, -c.z + radius);
    const glm::mat4 proj = glm::ortho(c.x - radius, c.x + radius, c.y - radius, c.y + radius,
                                      zNear - 0.01f * sceneRadius, zFar + 0.01f * sceneRadius);
    ShadowView v;
    v.worldToClip = proj * view;
    v.size = size;
    v.texelWorld = texel;
    v.zNear = zNear - 0.01f * sceneRadius; // the projection's own planes: linear depth = these
    v.zFar = zFar + 0.01f * sceneRadius;
    return v;
}

namespace {
// A perspective view from `eye` along `forward` with half-angle tan `halfTan`, its near plane
// a small fraction of its far one.
ShadowView perspectiveView(glm::vec3 eye, glm::vec3 forward, glm::vec3 up, float halfTan, int size,
                           float zFar) {
    const float zNear = std::max(0.02f, zFar * 2e-4f);
    const glm::mat4 view = glm::lookAt(eye, eye + forward, up);
    const glm::mat4 proj = glm::perspective(2 * std::atan(halfTan), 1.0f, zNear, zFar);
    ShadowView v;
    v.worldToClip = proj * view;
    v.size = size;
    v.perspective = true;
    v.texelWorld = 2 * halfTan / float(size);
    v.zNear = zNear;
    v.zFar = zFar;
    return v;
}
// Out to the light's range, or to the far side of the scene's bounding sphere.
float reach(const Light& light, glm::vec3 sceneCentre, float sceneRadius) {
    const float scene = glm::length(light.position - sceneCentre) + sceneRadius;
    return light.range > 0 ? std::min(light.range, scene) : scene;
}
// tan of a half-angle whose view is `border` texels wider on each side than `halfTan`'s.
float widened(float halfTan, int size, int border) {
    return halfTan * float(size) / float(std::max(size - 2 * border, 1));
}
} // namespace

ShadowView spotView(const Light& light, int size, int border, glm::vec3 sceneCentre,
                    float sceneRadius) {
    const glm::vec3 d = glm::normalize(light.direction);
    const float half = std::min(light.outerConeDegrees, kWideSpotDegrees);
    return perspectiveView(light.position, d, stableUp(d),
                           widened(std::tan(glm::radians(half)), size, border), size,
                           reach(light, sceneCentre, sceneRadius));
}

std::array<ShadowView, 6> pointViews(const Light& light, int size, int border,
                                     glm::vec3 sceneCentre, float sceneRadius) {
    static const glm::vec3 axes[6] = {{1, 0, 0},  {-1, 0, 0}, {0, 1, 0},
                                      {0, -1, 0}, {0, 0, 1},  {0, 0, -1}};
    static const glm::vec3 ups[6] = {{0, -1, 0}, {0, -1, 0}, {0, 0, 1},
                                     {0, 0, -1}, {0, -1, 0}, {0, -1, 0}};
    const float far = reach(light, sceneCentre, sceneRadius);
    const float t = widened(1.0f, size, border);
    std::array<ShadowView, 6> v;
    for (int f = 0; f < 6; ++f)
        v[std::size_t(f)] = perspectiveView(light.position, axes[f], ups[f], t, size, far);
    return v;
}

int pointFace(glm::vec3 d) {
    return glsl::pointShadowFace(d);
}

AtlasAllocator::AtlasAllocator(int atlasSize) : m_size(atlasSize) {
    const int levels = std::countr_zero(unsigned(atlasSize)) + 1;
    m_free.resize(std::size_t(levels));
    m_free[0].push_back({0, 0});
}

std::optional<std::array<int, 2>> AtlasAllocator::allocate(int size) {
    if (size < 1 || size > m_size || !std::has_single_bit(unsigned(size))) return std::nullopt;
    const int level = std::countr_zero(unsigned(m_size)) - std::countr_zero(unsigned(size));
    // The smallest free tile at least as large, split down to `size` (its other quarters
    // stay free at each level).
    int from = level;
    while (from >= 0 && m_free[std::size_t(from)].empty()) --from;
    if (from < 0) return std::nullopt;
    for (; from < level; ++from) {
        const std::array<int, 2> t = m_free[std::size_t(from)].back();
        m_free[std::size_t(from)].pop_back();
        const int half = m_size >> (from + 1);
        auto& next = m_free[std::size_t(from) + 1];
        // Pushed in reverse so that tiles are taken row by row from the corner.
        next.push_back({t[0] + half, t[1] + half});
        next.push_back({t[0], t[1] + half});
        next.push_back({t[0] + half, t[1]});
        next.push_back(t);
    }
    const std::array<int, 2> t = m_free[std::size_t(level)].back();
    m_free[std::size_t(level)].pop_back();
    return t;
}

int ShadowPlan::channelOf(int light) const {
    for (const Entry& e : lights)
        if (e.light == light) return e.channel;
    return -1;
}

ShadowPlan planShadows(std::span<const Light> lights, const ShadowSettings& s) {
    ShadowPlan plan;
    if (!s.enabled) return plan;
    std::vector<int> order;
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t i = 0; i < lights.size(); ++i)
            if ((lights[i].type == Light::Type::Directional) == (pass == 0))
                order.push_back(int(i));
    AtlasAllocator atlas(s.atlasSize);
    bool cascaded = false;
    constexpr int kMinTile = 64;
    for (int i : order) {
        const Light& l = lights[std::size_t(i)];
        if (int(plan.lights.size()) == s.maxLights) {
            plan.warnings.push_back(
                fmt::format("light {} ({}): no shadow, past the {} shadowed lights the mask holds",
                            i, enumName<Light::Type>(kLightTypeNames, l.type), s.maxLights));
            continue;
        }
        int count = 1, size = s.atlasSize / 4;
        if (l.type == Light::Type::Directional && !cascaded) count = s.cascades;
        // Point lights, and spots wider than one perspective view holds well (kWideSpot),
        // get six faces.
        if (l.type == Light::Type::Point ||
            (l.type == Light::Type::Spot && l.outerConeDegrees > kWideSpotDegrees))
            count = 6, size = s.atlasSize / 8;
        std::vector<std::array<int, 2>> tiles;
        for (size = std::max(size, kMinTile); size >= kMinTile; size /= 2) {
            // All of a light's views or none: try on a copy of the allocator.
            AtlasAllocator trial = atlas;
            tiles.clear();
            for (int k = 0; k < count; ++k)
                if (auto t = trial.allocate(size)) tiles.push_back(*t);
            if (int(tiles.size()) == count) {
                atlas = trial;
                break;
            }
        }
        if (int(tiles.size()) != count) {
            plan.warnings.push_back(
                fmt::format("light {} ({}): no shadow, the {}-texel shadow atlas is full", i,
                            enumName<Light::Type>(kLightTypeNames, l.type), s.atlasSize));
            continue;
        }
        if (l.type == Light::Type::Directional) cascaded = true;
        ShadowPlan::Entry e;
        e.light = i;
        e.firstView = int(plan.views.size());
        e.viewCount = count;
        e.tileSize = size;
        e.channel = int(plan.lights.size());
        for (const auto& t : tiles) {
            ShadowView v;
            v.x = t[0];
            v.y = t[1];
            v.size = size;
            plan.views.push_back(v);
        }
        plan.lights.push_back(e);
    }
    return plan;
}

} // namespace chiaro::render
