#pragma once
// Disk ambient occlusion (Bunnell 2005, "Dynamic Ambient Occlusion and Indirect Lighting",
// GPU Gems 2 ch. 14): the surface approximated by one disk per vertex, and a receiver's
// occlusion the sum of what the other disks cast on it (shaders/common/disk_ao.glsl: the
// shadow term or the point-to-disk form factor, and the facing convention). No rays, so it
// follows a deforming mesh frame by frame.
//
// One pass counts every disk, also those hidden behind others, and over-darkens. Pass k
// weighs each emitter by its own accessibility from pass k − 1 (an element that is itself
// occluded casts less; GPU Gems 2's CD demo read the next element's value there, a bug not
// repeated here), so passes alternate around the true value: two passes are combined by
// their mean (or 0.6 new + 0.4 old, the demo's blend), more by Hoberock & Jia's weighted
// minimum 0.7 min + 0.3 max of the last two.
//
// The O(n²) brute force is the reference the hierarchy (DiskTree) is held to.
#include "chiaro/core/enum_names.h"
#include "chiaro/core/progress.h"
#include "chiaro/scene/mesh.h"

#include <cstdint>
#include <glm/vec3.hpp>
#include <limits>
#include <span>
#include <vector>

namespace chiaro {

/// One disk per vertex of a mesh.
struct DiskElements {
    std::vector<glm::vec3> positions;
    /// Unit: the normalised sum of the adjacent faces' area-weighted normals (their cross
    /// products), so a sliver barely tilts it. (0, 0, 0) for a vertex of no face.
    std::vector<glm::vec3> normals;
    /// Σ over the adjacent triangles of area / 3: the elements tile the surface.
    std::vector<float> areas;
    std::size_t size() const { return positions.size(); }
};

/// The elements of `mesh` (its vertex normals are not used: the disks are the faces').
DiskElements diskElements(const Mesh& mesh);

enum class DiskTerm {
    Shadow,    ///< GPU Gems 2's solid-angle shadow term
    FormFactor ///< the point-to-disk form factor A cosθE cosθR / (π d² + A) (the default)
};
enum class DiskCombine {
    Mean,           ///< the mean of the last two passes (the default)
    Blend,          ///< 0.6 × the last pass + 0.4 × the one before (GPU Gems 2's demo)
    WeightedMinimum ///< 0.7 min + 0.3 max of the last two (Hoberock & Jia)
};
inline constexpr EnumName<DiskTerm> kDiskTermNames[] = {{DiskTerm::Shadow, "shadow"},
                                                        {DiskTerm::FormFactor, "form-factor"}};
inline constexpr EnumName<DiskCombine> kDiskCombineNames[] = {
    {DiskCombine::Mean, "mean"},
    {DiskCombine::Blend, "blend"},
    {DiskCombine::WeightedMinimum, "weighted-minimum"}};

struct DiskAoParams {
    /// 1..8. One by default: with front-facing emitters a closed occluder is counted once,
    /// and the second pass (which weighs each emitter by its own accessibility) takes away
    /// more occlusion than it corrects: against the ray-traced oracle (`ao eval --vertex`,
    /// tree) the RMSE is 0.027 vs 0.037 (bunny), 0.033 vs 0.049 (spot), 0.16 vs 0.23 (a
    /// sphere over a floor), 0.38 vs 0.42 (DamagedHelmet) for 1 vs 2 passes.
    int passes = 1;
    /// The form factor by default: it is cosine-weighted, as AO is, so it converges to the
    /// ray tracer's value (a torus of 1430 vertices against 1024 rays per vertex: RMSE 0.006
    /// in pass 1, 0.019 after 2 passes, against 0.026 and 0.034 for the shadow term, which
    /// measures solid angle; DiskAo.ATorusAgreesWithTheRayTracer).
    DiskTerm term = DiskTerm::FormFactor;
    DiskCombine combine = DiskCombine::Mean;
    /// Elements whose centres are farther from the receiver than this (world units) cast
    /// nothing: the ray tracer's max distance (AoParams::maxDistance), so that an interior
    /// (a room, which at an unlimited distance is all occluded) gets the local AO.
    /// Unlimited by default: the disks see the whole mesh.
    float maxDistance = std::numeric_limits<float>::infinity();
    bool operator==(const DiskAoParams&) const = default;
    /// Throws UsageError for passes outside 1..8 and a max distance not positive.
    void validate() const;
};

/// The result of passes ≥ 2: the last two passes (`previous`, `last`) combined as
/// `params.combine` says. The CPU passes and the GPU pass (render/disk_ao_pass.h) share it.
std::vector<float> combineDiskPasses(const DiskAoParams& params, std::span<const float> previous,
                                     std::span<const float> last);

/// Accessibility (1 − occlusion, in [0, 1]) of every element, every emitter against every
/// receiver: O(n²), parallel over receivers. `passes` holds each pass's values when given
/// (pass 1 first), before the combination. `bentNormals`, when given, gets the last pass's
/// bent normals (GPU Gems 2): normalize(n − Σ t v̂), the element's normal less the
/// directions to its occluders weighted by what each casts; n where nothing occludes.
/// `progress` counts receivers over all passes.
std::vector<float> diskAoBruteForce(const DiskElements& elements, const DiskAoParams& params,
                                    std::vector<std::vector<float>>* passes = nullptr,
                                    std::vector<glm::vec3>* bentNormals = nullptr,
                                    ProgressBar* progress = nullptr);

/// A binary tree over the elements (Bunnell's hierarchy, split in 3-D rather than in UV
/// space): each node splits its elements at the median of the longest axis of their
/// centres; a parent is a disk at their area-weighted centre, of their summed area, facing
/// their summed area-weighted normal. Nodes are stored depth first, so a subtree is a
/// contiguous run ending at `skip`.
struct DiskTree {
    struct Node {
        glm::vec3 position{0.0f}, normal{0.0f};
        float area = 0;
        float boundRadius = 0; ///< of the centres about `position`
        int skip = 0;          ///< the index after this node's subtree
        int element = -1;      ///< a leaf's element, -1 for a parent
    };
    /// nodes[0] is the root; a parent's children are the next node and its `skip`.
    std::vector<Node> nodes;
};

/// The tree of `elements` (O(n log n): the median splits; then its disks and bounds, as
/// refitDiskTree computes them).
DiskTree buildDiskTree(const DiskElements& elements);
/// The same tree over the same elements moved (a deforming mesh's next pose, the same count):
/// each node's disk and bound recomputed bottom up, the splits kept, O(n) (buildDiskTree's
/// second step). On the pose it was built for it gives buildDiskTree's tree exactly; as the
/// mesh deforms the splits stop being medians, which costs the walk time, not correctness
/// (the bounds hold). chiaro rebuilds when the vertex count changes, refits otherwise.
void refitDiskTree(DiskTree& tree, const DiskElements& elements);

struct DiskHierarchyParams {
    /// A parent stands for its subtree when the receiver is at least `epsilon` of its radii
    /// sqrt(A/π) away (and outside its elements' bounds); nearer, the traversal descends.
    /// GPU Gems 2 uses 2 and GPU Gems 3 √(8π) ≈ 5; 8 is the least that keeps the RMSE
    /// against the brute force under 0.01 in one pass on the bumpy sphere on its plane (3.3k
    /// elements, shadow term: 0.016 at 6, 0.008 at 8, 0.005 at 10; two passes smooth the
    /// difference: 0.009 at 6; `DiskAo.TheHierarchyConvergesTo...`).
    float epsilon = 8.0f;
    /// Around that distance, ±`blendZone` of it, the parent and its children are blended
    /// (Hoberock & Jia), so a receiver moving across it sees no step.
    float blendZone = 0.1f;
    bool operator==(const DiskHierarchyParams&) const = default;
    void validate() const; ///< UsageError for epsilon <= 0 or a zone outside [0, 0.5]
};

/// The weight of every node in a pass k > 1 from its elements' accessibility in pass k − 1
/// (`elementWeights`, one per element): a leaf's element's, a parent's the area-weighted mean
/// of its children's. The CPU tree and the GPU's (render/disk_ao_pass.h) share it.
void diskTreeWeights(const DiskTree& tree, std::span<const float> elementWeights,
                     std::vector<float>& nodeWeights);

/// diskAoBruteForce's result through the tree: O(n log n) per pass. A parent's weight in
/// pass k is the area-weighted mean of its elements' accessibility from pass k − 1.
std::vector<float> diskAoHierarchy(const DiskElements& elements, const DiskTree& tree,
                                   const DiskAoParams& params,
                                   const DiskHierarchyParams& hierarchy = {},
                                   std::vector<std::vector<float>>* passes = nullptr,
                                   std::vector<glm::vec3>* bentNormals = nullptr,
                                   ProgressBar* progress = nullptr);

/// The high-quality preset (Hoberock & Jia 2007, GPU Gems 3 ch. 12: triangle leaves): the
/// tree built over the mesh's triangles (centroid, area, unit face normal), its parents
/// disks as in diskAoHierarchy, its leaves the triangles themselves with their exact form
/// factor (triangleFormFactor in common/disk_ao.glsl: clipped to the receiver's horizon,
/// Lambert's polygon formula). Exact in the near field, where vertex disks are worst
/// (contact lines, coarse meshes: a box face of 4 vertices is 2 exact triangles here). The
/// receivers are the vertices, with diskElements' normals; a triangle occludes the receivers
/// in front of its plane, and a vertex's own triangles cast nothing. Pass k > 1 weighs each
/// triangle by the mean of its vertices' accessibility in pass k − 1. 1.1–1.4× the vertex
/// tree's time (twice the elements, a costlier leaf term); against the ray-traced oracle
/// (`ao eval --vertex`, RMSE, vertex tree → triangle leaves): the demo scene 0.334 → 0.097,
/// a sphere on a floor 0.163 → 0.005, spot 0.032 → 0.026, bunny 0.025 → 0.023.
std::vector<float> diskAoTriangles(const Mesh& mesh, const DiskAoParams& params,
                                   const DiskHierarchyParams& hierarchy = {},
                                   std::vector<std::vector<float>>* passes = nullptr,
                                   std::vector<glm::vec3>* bentNormals = nullptr,
                                   ProgressBar* progress = nullptr);

/// The triangles of a mesh as the leaves of a disk tree (diskAoTriangles' tree, and the
/// per-pixel pass's, render/passes/disk_pixel_ao): one element per triangle (centroid,
/// area, unit face normal; element i is triangle i). With a max distance a triangle counts by
/// its part within it (common/disk_ao.glsl's triangleFormFactorWithin), so that a large wall
/// is neither whole nor nothing where its centre crosses it.
struct DiskTriangleTree {
    DiskElements faces;
    DiskTree tree;
    /// Per node, how far its triangles extend from its centre (the max distance's culling).
    std::vector<float> reach;
};
DiskTriangleTree buildDiskTriangleTree(const Mesh& mesh);
/// refitDiskTree for the triangle tree: `mesh` the same triangles moved.
void refitDiskTriangleTree(DiskTriangleTree& tree, const Mesh& mesh);

/// The node weights of a pass k > 1 of the triangle tree from the vertices' accessibility
/// in pass k − 1: each triangle the mean of its corners', a parent the area-weighted mean
/// of its children's (diskTreeWeights).
void diskTriangleWeights(const Mesh& mesh, const DiskTriangleTree& tree,
                         std::span<const float> vertexWeights, std::vector<float>& nodeWeights);

/// The per-pixel evaluation (Hoberock & Jia 2007, GPU Gems 3 ch. 12): diskAoTriangles'
/// accessibility at arbitrary points of the surface (a G-buffer's pixels). In two steps, the
/// first once per pose, the second per frame (the CPU execution and reference of
/// render/passes/disk_pixel_ao):
///   diskPointPasses  the triangle tree, and with passes k ≥ 2 the vertices' passes 1 .. k − 1
///                    (diskAoTriangles), whose accessibility weighs the nodes of the points'
///                    passes k − 1 (`previous`) and k (`last`); 1 in pass 1
///   diskAoAtPoints   the points' pass k (combined with k − 1 as `params.combine` says when
///                    k ≥ 2) at `points` facing unit `normals`
/// A point casts nothing on itself: the triangles whose plane it lies in, within `slack`
/// (world units: the position's float noise) plus a thousandth of their size, are skipped, as
/// are those it lies behind. `bentNormals` (when given) gets pass k's bent normals.
struct DiskPointPasses {
    DiskTriangleTree tree;
    std::vector<float> previous, last; ///< per node
};
DiskPointPasses diskPointPasses(const Mesh& mesh, const DiskAoParams& params,
                                const DiskHierarchyParams& hierarchy);
/// The same for `passes` made for an earlier pose of the mesh: the tree refitted when the
/// triangle count is the same (refitDiskTriangleTree), built otherwise.
void updateDiskPointPasses(DiskPointPasses& passes, const Mesh& mesh, const DiskAoParams& params,
                           const DiskHierarchyParams& hierarchy);
std::vector<float> diskAoAtPoints(const Mesh& mesh, const DiskPointPasses& passes,
                                  const DiskAoParams& params, const DiskHierarchyParams& hierarchy,
                                  std::span<const glm::vec3> points,
                                  std::span<const glm::vec3> normals, float slack = 0.0f,
                                  std::vector<glm::vec3>* bentNormals = nullptr);
/// Both steps at once.
std::vector<float> diskAoTrianglesAt(const Mesh& mesh, const DiskAoParams& params,
                                     const DiskHierarchyParams& hierarchy,
                                     std::span<const glm::vec3> points,
                                     std::span<const glm::vec3> normals, float slack = 0.0f);

} // namespace chiaro
