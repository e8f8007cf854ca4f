#pragma once
// Indirect diffuse light with the disks (Bunnell 2005, GPU Gems 2 §14.4): every element
// reflects the light it receives, ρ E, and each receiver gathers Σ F ρ_E E_E over the other
// elements with the point-to-disk form factor F (common/disk_ao.glsl's diskLightTransfer),
// elements seen from behind counting negatively (the chapter's occlusion without rays).
// Bounce k gathers what bounce k − 1 left; the result is the indirect irradiance, lux,
// clamped at 0. The O(n²) form, the reference for the tree and the GPU.
#include "chiaro/ao/disks.h"
#include "chiaro/core/progress.h"

#include <glm/vec3.hpp>
#include <span>
#include <vector>

namespace chiaro {

struct DiskLightParams {
    int bounces = 1;               ///< 1..8
    bool negativeBackFaces = true; ///< GPU Gems 2's negative back-face contributions
    void validate() const;         ///< UsageError for bounces outside 1..8
};

/// Indirect irradiance of every element (lux) from `direct` irradiance (lux) reflected with
/// `albedo` (per element, linear RGB in [0, 1]).
std::vector<glm::vec3> diskIndirectLight(const DiskElements& elements,
                                         std::span<const glm::vec3> albedo,
                                         std::span<const glm::vec3> direct,
                                         const DiskLightParams& params,
                                         ProgressBar* progress = nullptr);

} // namespace chiaro
