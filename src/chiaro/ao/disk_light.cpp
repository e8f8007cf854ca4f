#include "chiaro/ao/disk_light.h"

#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/core/parallel.h"

#include <fmt/format.h>

namespace chiaro::glsl {
#include "common/disk_ao.glsl"
} // namespace chiaro::glsl

namespace chiaro {

void DiskLightParams::validate() const {
    if (bounces < 1 || bounces > 8)
        throw UsageError(fmt::format("disk light: bounces must be 1..8 (got {})", bounces));
}

std::vector<glm::vec3> diskIndirectLight(const DiskElements& e, std::span<const glm::vec3> albedo,
                                         std::span<const glm::vec3> direct,
                                         const DiskLightParams& params, ProgressBar* progress) {
    params.validate();
    const std::size_t n = e.size();
    if (albedo.size() != n || direct.size() != n)
        throw Error("disk light: one albedo and one direct irradiance per element");
    constexpr float kInvPi = 0.31830988618f;
    if (progress) progress->setTotal(std::uint64_t(n) * std::uint64_t(params.bounces));
    std::vector<glm::vec3> total(n, glm::vec3(0.0f)), previous(direct.begin(), direct.end()),
        current(n);
    for (int b = 0; b < params.bounces; ++b) {
        parallelFor(n, [&](std::size_t r) {
            const glm::vec3 p = e.positions[r], nr = e.normals[r];
            glm::vec3 sum(0.0f);
            for (std::size_t s = 0; s < n; ++s) {
                if (s == r || e.areas[s] <= 0.0f) continue;
                const float f =
                    glsl::diskLightTransfer(e.positions[s] - p, nr, e.normals[s],
                                            e.areas[s] * kInvPi, params.negativeBackFaces);
                sum += f * albedo[s] * previous[s];
            }
            current[r] = glm::max(sum, glm::vec3(0.0f));
            if (progress) progress->add(1);
        });
        for (std::size_t i = 0; i < n; ++i) total[i] += current[i];
        previous.swap(current);
    }
    return total;
}

} // namespace chiaro
