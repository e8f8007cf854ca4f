#pragma once
// Where a secondary ray starts. Wächter & Binder, "A Fast and Robust Method for Avoiding
// Self-Intersection" (Ray Tracing Gems, ch. 6): move the hit point along the geometric
// normal by a fixed number of float ulps (integer arithmetic on the bit pattern), so the
// offset scales with the point's magnitude — large enough to escape the surface's rounding
// error, small enough (a few hundred ulps) that a ray leaving a contact point does not
// jump through the touching surface. Near the origin, where ulps become tiny, a small
// absolute offset takes over.
#include <bit>
#include <cmath>
#include <cstdint>
#include <glm/vec3.hpp>

namespace chiaro {

/// `p` on the surface, `n` the unit geometric normal on the side the ray leaves from.
inline glm::vec3 offsetRayOrigin(glm::vec3 p, glm::vec3 n) {
    constexpr float kOriginBand = 1.0f / 32.0f; // below this magnitude use an absolute offset
    constexpr float kAbsoluteScale = 1.0f / 65536.0f;
    constexpr float kUlpScale = 256.0f;
    glm::vec3 out;
    for (int k = 0; k < 3; ++k) {
        const auto ulps = std::int32_t(kUlpScale * n[k]);
        const auto bits = std::bit_cast<std::int32_t>(p[k]);
        // Moving away from zero means adding ulps to a positive float's bits and
        // subtracting from a negative one's.
        const float shifted = std::bit_cast<float>(bits + (p[k] < 0.0f ? -ulps : ulps));
        out[k] = std::fabs(p[k]) < kOriginBand ? p[k] + kAbsoluteScale * n[k] : shifted;
    }
    return out;
}

} // namespace chiaro
