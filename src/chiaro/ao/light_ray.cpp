#include "chiaro/ao/light_ray.h"

#include "chiaro/core/glsl.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <limits>

namespace chiaro::glsl {
#include "common/lighting.glsl"
} // namespace chiaro::glsl

namespace chiaro {

LightRay lightRayAt(const Light& l, glm::vec3 p) {
    LightRay r;
    if (l.type == Light::Type::Directional) {
        r.toLight = -glm::normalize(l.direction);
        r.distance = std::numeric_limits<float>::infinity();
        r.illuminance = l.intensity;
        return r;
    }
    const glm::vec3 v = l.position - p;
    r.distance = glm::length(v);
    r.toLight = r.distance > 0 ? v / r.distance : glm::vec3(0, 1, 0);
    // pointIlluminance facing the light: I / r², windowed by the range.
    r.illuminance = glsl::pointIlluminance(l.intensity, v, r.toLight, l.range);
    if (l.type == Light::Type::Spot)
        r.illuminance *= glsl::spotFactor(v, glm::normalize(l.direction),
                                          std::cos(glm::radians(l.innerConeDegrees)),
                                          std::cos(glm::radians(l.outerConeDegrees)));
    return r;
}

bool occluded(const EmbreeScene& scene, glm::vec3 origin, const LightRay& light) {
    RTCRay ray{};
    ray.org_x = origin.x, ray.org_y = origin.y, ray.org_z = origin.z;
    ray.dir_x = light.toLight.x, ray.dir_y = light.toLight.y, ray.dir_z = light.toLight.z;
    ray.tnear = 0.0f;
    ray.tfar = std::isfinite(light.distance) ? light.distance * 0.999f : 1e30f;
    ray.mask = 0xFFFFFFFFu;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    rtcOccluded1(scene.get(), &ctx, &ray);
    return ray.tfar < 0.0f; // Embree sets tfar to -inf on a hit
}

} // namespace chiaro
