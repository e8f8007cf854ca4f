#pragma once
// A shadow ray towards one of the scene's lights (photometric, as scene/light.h), with the
// renderer's own formulas for what the light sends (common/lighting.glsl): the direct light
// per vertex of the indirect-light passes (disk_light.h) and the shadow evaluation's ray-traced
// visibility (render/shadow_eval.h) both trace it.
#include "chiaro/ao/embree.h"
#include "chiaro/scene/light.h"

#include <glm/vec3.hpp>

namespace chiaro {

/// What `light` sends to point `p`.
struct LightRay {
    glm::vec3 toLight{0.0f}; ///< unit, from p towards the light
    float distance = 0;      ///< to the light; infinity for a directional light
    /// Illuminance (lux) on a surface facing the light: the intensity over r², windowed by the
    /// range and the spot cone; a directional light's lux. 0 where the light does not reach.
    float illuminance = 0;
};

LightRay lightRayAt(const Light& light, glm::vec3 p);

/// Whether `scene` blocks the ray from `origin` (offsetRayOrigin's) along `ray.toLight` before
/// it reaches the light (0.1% short of a point or spot light, unbounded for a directional one).
bool occluded(const EmbreeScene& scene, glm::vec3 origin, const LightRay& ray);

} // namespace chiaro
