#include "chiaro/scene/light.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"

#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>

namespace chiaro {

glm::vec3 Light::unitColour() const {
    const float lum = luminance(colour);
    return lum > 0.0f ? colour / lum : glm::vec3(0.0f);
}

void Light::validate(const std::string& what) const {
    auto finite = [](glm::vec3 v) {
        return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
    };
    if (!std::isfinite(intensity) || intensity < 0.0f)
        throw UsageError(
            fmt::format("{}: light intensity must be finite and >= 0 (got {})", what, intensity));
    if (!finite(colour) || colour.x < 0 || colour.y < 0 || colour.z < 0)
        throw UsageError(fmt::format("{}: light colour must be finite and >= 0", what));
    if (!finite(position)) throw UsageError(fmt::format("{}: light position is not finite", what));
    if (type != Type::Point && !(glm::length(direction) > 0.0f && finite(direction)))
        throw UsageError(fmt::format("{}: light direction must be a non-zero vector", what));
    if (!(range >= 0.0f) || !std::isfinite(range))
        throw UsageError(fmt::format("{}: light range must be >= 0 (0 = unbounded)", what));
    if (type == Type::Spot && !(innerConeDegrees >= 0.0f && innerConeDegrees < outerConeDegrees &&
                                outerConeDegrees <= 90.0f))
        throw UsageError(fmt::format("{}: spot cones need 0 <= inner < outer <= 90 degrees", what));
}

float candelaFromLumens(float lumens) {
    return lumens / (4.0f * 3.14159265f);
}

} // namespace chiaro
