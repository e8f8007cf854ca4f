#pragma once
// Lights in photometric units, as KHR_lights_punctual defines them: point and spot
// intensity in candela (lm/sr), directional illuminance in lux (lm/m²). The renderer
// carries cd/m² from here to the tone mapper.
#include "chiaro/core/enum_names.h"

#include <glm/vec3.hpp>
#include <string>

namespace chiaro {

struct Light {
    enum class Type { Point, Spot, Directional };
    Type type = Type::Point;
    glm::vec3 position{0.0f};               ///< world space (point, spot)
    glm::vec3 direction{0.0f, -1.0f, 0.0f}; ///< world space, from the light into the scene
    glm::vec3 colour{1.0f};                 ///< linear RGB, scaled to luminance 1 on upload
    float intensity = 100.0f;               ///< cd (point, spot) or lux (directional)
    float range = 0.0f;                     ///< metres; 0 = unbounded
    float innerConeDegrees = 0.0f, outerConeDegrees = 45.0f; ///< spot half-angles

    /// Throws UsageError naming `what` for NaN/Inf or negative intensity, a zero colour or
    /// direction, negative range or cone angles out of order.
    void validate(const std::string& what) const;
    /// `colour` scaled to luminance 1 (Rec. 709), as every pass uploads it: intensity then
    /// carries the light's photometric quantity alone. Black for a colour of no luminance.
    glm::vec3 unitColour() const;
};

inline constexpr EnumName<Light::Type> kLightTypeNames[] = {
    {Light::Type::Point, "point"},
    {Light::Type::Spot, "spot"},
    {Light::Type::Directional, "directional"}};

/// Luminous intensity (cd) of an isotropic point light of `lumens` (Φ / 4π).
float candelaFromLumens(float lumens);

} // namespace chiaro
