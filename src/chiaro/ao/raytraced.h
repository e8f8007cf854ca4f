#pragma once
// Ray-traced ambient occlusion: the reference of every approximation in chiaro.
//
//   A(p, n) = 1 − (1/π) ∫_Ω V(p, ω) (n·ω) dω
//
// estimated with cosine-weighted directions, so each of the N rays carries weight 1/N:
// A ≈ 1 − (1/N) Σ w(t_i), where w = 1 for a hit closer than the max distance (or the
// distance falloff's weight) and 0 for a miss. Directions come from an Owen-scrambled
// Sobol sequence seeded by the point's index, so a result depends on nothing but the
// point, its index and the parameters — not on the thread count or the batch a point
// lands in.
//
// The bent normal is the normalised mean of the unoccluded directions. Because the
// directions are cosine-distributed this is the *cosine-weighted* mean (∫ V ω cosθ dω
// normalised): at the foot of a wall it leans 32.5° away from the wall, not the 45° of
// the uniform-weighted mean.
#include "chiaro/ao/embree.h"
#include "chiaro/core/enum_names.h"
#include "chiaro/core/progress.h"
#include "chiaro/scene/mesh.h"

#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <vector>

namespace chiaro {

enum class AoFalloff {
    None,   ///< every hit closer than maxDistance occludes fully
    Linear, ///< a hit at distance t occludes 1 − t/R
    Smooth, ///< a hit at distance t occludes 1 − (t/R)², as in most real-time AO
};
enum class AoSampler { Sobol, Random };
inline constexpr EnumName<AoFalloff> kAoFalloffNames[] = {
    {AoFalloff::None, "none"}, {AoFalloff::Linear, "linear"}, {AoFalloff::Smooth, "smooth"}};
inline constexpr EnumName<AoSampler> kAoSamplerNames[] = {{AoSampler::Sobol, "sobol"},
                                                          {AoSampler::Random, "random"}};

struct AoParams {
    int samples = 64; ///< rays per point; 1..65536
    /// Rays stop here (scene units). Infinite gives "true" AO; localAoDistance() of
    /// the scene is what the real-time comparisons use (see localAoDistance).
    float maxDistance = std::numeric_limits<float>::infinity();
    AoFalloff falloff = AoFalloff::None; ///< needs a finite maxDistance
    AoSampler sampler = AoSampler::Sobol;
    std::uint32_t seed = 0;
    /// Throws UsageError for samples outside 1..65536, a max distance that is not
    /// positive, or a falloff without a finite max distance.
    void validate() const;
};

/// The default max distance for "local" AO: 10% of the scene's bounding radius, about the
/// radius real-time screen-space methods use.
float localAoDistance(const Bounds& bounds);

/// The default AO radius (the renderer's, `ao eval`'s). Where the format defines its unit
/// as the metre (glTF, the built-in scene: `unitsAreMetres`) it is 0.5 m (XeGTAO's default
/// effect radius), but no more than localAoDistance, so a small model is not all inside one
/// radius; where the unit is unknown (OBJ, PLY, FBX: millimetres as often as metres) it is
/// localAoDistance of the subject.
float defaultAoRadius(const Bounds& subject, bool unitsAreMetres);

/// A point where AO is estimated. `geometricNormal` is the normal of the surface the
/// point lies on, turned to the side of `normal`; rays start offset along it, and
/// directions of `normal`'s hemisphere that dip below that surface are mirrored above it
/// (a smooth-shaded coarse mesh would otherwise shadow itself). For vertices pass the
/// vertex normal as both.
struct SurfacePoint {
    glm::vec3 position, normal, geometricNormal;
};

struct AoStats {
    std::uint64_t rays = 0;
    double seconds = 0;
    double mraysPerSecond() const { return seconds > 0 ? double(rays) / seconds * 1e-6 : 0.0; }
};

/// What AoTracer::trace also gathers when asked: the diffuse lighting of an environment
/// through the same rays, E = ∫ L(ω) V(ω) (n·ω) dω ≈ (π / N) Σ L(ω_i) (1 − w_i) with w_i a
/// ray's occlusion (cosine-distributed rays: no cosine in the sum). The ground truth of
/// shadowed environment lighting that `ao eval --environment` scores the AO methods against.
struct AoIrradiance {
    std::function<glm::vec3(glm::vec3)> radiance; ///< world direction → cd/m²
    std::span<glm::vec3> out;                     ///< lux, one per point
};

class AoTracer {
  public:
    AoTracer(const EmbreeScene& scene, const AoParams& params);

    /// AO of each point into `ao`, and the bent normal into `bent` unless it is empty.
    /// Point i is seeded by `seeds[i]` (or by i when `seeds` is empty). Parallel (oneTBB)
    /// and deterministic. `progress`, if given, gets the point count as its total and advances by
    /// one per point.
    AoStats trace(std::span<const SurfacePoint> points, std::span<float> ao,
                  std::span<glm::vec3> bent = {}, std::span<const std::uint32_t> seeds = {},
                  ProgressBar* progress = nullptr, const AoIrradiance* irradiance = nullptr) const;

  private:
    const EmbreeScene& m_scene;
    AoParams m_params;
};

/// Makes the `params.samples` rays of a point: AoTracer traces exactly these, and the
/// benchmark traces them with a bare Embree loop for comparison.
class AoRayGenerator {
  public:
    explicit AoRayGenerator(const AoParams& params);
    /// The seed of the point with index `index`.
    std::uint32_t seedOf(std::uint32_t index) const;
    /// Rays (and, if not null, their directions) of one point.
    void make(const SurfacePoint& point, std::uint32_t seed, RTCRay* rays,
              glm::vec3* directions = nullptr) const;

  private:
    AoParams m_params;
    std::vector<std::uint32_t> m_reversedSobol1; ///< bit-reversed Sobol dimension 1, per sample
};

/// The vertices the per-vertex bakes without a tracer of their own (PRT, the hemicube, PRT's
/// evaluation) bake: those in a triangle whose normal is not zero, ascending. The others
/// keep their defaults.
std::vector<std::uint32_t> bakedVertices(const Mesh& mesh);

/// Per-vertex AO and bent normals of a mesh with normals. Vertices no triangle uses get
/// AO 1 and their own normal.
struct VertexAo {
    std::vector<float> ao;
    std::vector<glm::vec3> bent;
    AoStats stats;
};
VertexAo bakeVertexAo(const EmbreeScene& scene, const Mesh& mesh, const AoParams& params,
                      bool bentNormals, ProgressBar* progress = nullptr);

} // namespace chiaro
