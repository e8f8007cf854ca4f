#pragma once
// Indirect diffuse light with the disks (Bunnell 2005, GPU Gems 2 §14.4): every element
// reflects the light it receives, ρ E, and each receiver gathers Σ F ρ_E E_E over the other
// elements with the point-to-disk form factor F (common/disk_ao.glsl's diskLightTransfer),
// elements seen from behind counting negatively (the chapter's occlusion without rays).
// Bounce k gathers what bounce k − 1 left; the result is the indirect irradiance, lux,
// clamped at 0. The O(n²) form is the reference for the tree (diskIndirectLightTree), which
// the renderer uses (`render --indirect disks`). The direct irradiance it starts from is
// directIrradiance's: the scene's lights, with shadow rays.
#include "chiaro/ao/disks.h"
#include "chiaro/ao/embree.h"
#include "chiaro/core/progress.h"
#include "chiaro/scene/light.h"

#include <glm/vec3.hpp>
#include <span>
#include <vector>

namespace chiaro {

struct DiskLightParams {
    int bounces = 1;               ///< 1..8
    bool negativeBackFaces = true; ///< GPU Gems 2's negative back-face contributions
    bool operator==(const DiskLightParams&) const = default;
    void validate() const; ///< UsageError for bounces outside 1..8
};

/// Indirect irradiance of every element (lux) from `direct` irradiance (lux) reflected with
/// `albedo` (per element, linear RGB in [0, 1]).
std::vector<glm::vec3> diskIndirectLight(const DiskElements& elements,
                                         std::span<const glm::vec3> albedo,
                                         std::span<const glm::vec3> direct,
                                         const DiskLightParams& params,
                                         ProgressBar* progress = nullptr);

/// diskIndirectLight through the tree (tree = buildDiskTree(elements)): a parent emits the
/// area-weighted mean of its elements' reflected light ρ E, through the disk of its summed
/// area and normal, from ε of its radii on (the AO's walk, disk_tree_walk.h). O(n log n)
/// per bounce; ε → ∞ gives the brute force.
std::vector<glm::vec3> diskIndirectLightTree(const DiskElements& elements, const DiskTree& tree,
                                             std::span<const glm::vec3> albedo,
                                             std::span<const glm::vec3> direct,
                                             const DiskLightParams& params,
                                             const DiskHierarchyParams& hierarchy = {});

/// The same bounces gathered with rays instead of disks, so with visibility (the reference
/// the disks are measured against, and the renderer's `--indirect rays`): per vertex of
/// `mesh` (which `scene` traces), `samples` cosine-weighted rays (the AO baker's, seeded by
/// the vertex), each hit's reflected light ρ E interpolated over its triangle's vertices,
/// E_ind = (1/N) Σ ρ E (back faces reflect nothing). Bounce k gathers bounce k − 1's. Per
/// vertex, lux RGB; vertices of no triangle get 0. Throws UsageError for samples outside
/// 1..65536.
std::vector<glm::vec3> rayIndirectLight(const EmbreeScene& scene, const Mesh& mesh,
                                        std::span<const glm::vec3> albedo,
                                        std::span<const glm::vec3> direct,
                                        const DiskLightParams& params, int samples = 64);

/// The direct irradiance (lux, linear RGB: each light's colour scaled to luminance 1, as the
/// renderer does) at the points p with normals n from `lights`, in the renderer's units and
/// formulas (common/lighting.glsl: E = I cos θ / r² windowed by the range, the spot cone; a
/// directional light's lux times cos θ), each light's visibility traced through `scene`
/// (every light shadowed, not only the renderer's sun).
std::vector<glm::vec3> directIrradiance(const EmbreeScene& scene, std::span<const glm::vec3> p,
                                        std::span<const glm::vec3> n,
                                        std::span<const Light> lights);

} // namespace chiaro
