#pragma once
// AO maps in UV space: which surface point each texel of the atlas stands for, the bake,
// and the dilation that keeps bilinear filtering and mip-maps from pulling the empty
// background into the seams.
#include "chiaro/ao/raytraced.h"
#include "chiaro/core/image.h"

#include <span>

namespace chiaro {

/// The largest AO map side chiaro bakes: 8192² is 67M texels, a few GB of bake state.
inline constexpr int kMaxAoMapResolution = 8192;

/// The texels a mesh covers in its UV atlas. Row 0 is the top of the image, i.e. v = 1
/// (UVs have (0,0) at the bottom-left). A texel whose centre lies in a triangle takes the
/// point under its centre; a texel the triangle only partly covers (conservative
/// rasterisation) takes the triangle's point nearest to its centre, so thin islands and
/// island borders are baked too.
struct TexelPoints {
    int width = 0, height = 0;
    std::vector<SurfacePoint> points;
    std::vector<std::uint32_t> texels; ///< y * width + x of each point
};

/// Throws UsageError when the mesh has no UVs or the resolution is outside
/// 1..kMaxAoMapResolution.
TexelPoints rasteriseUvAtlas(const Mesh& mesh, int resolution);

/// Grows the covered region of `image` (one value per texel where `covered`) by `passes`
/// texels: each empty texel next to covered ones (8-neighbourhood) takes their mean.
void dilate(Image& image, std::vector<std::uint8_t>& covered, int passes);

struct AoMaps {
    Image ao;   ///< 1 channel, 1 where uncovered
    Image bent; ///< 3 channels, object-space unit vectors (0 where uncovered); empty if not asked
    std::size_t coveredTexels = 0;
    /// Covered texels whose point lies inside geometry (the hemicube's validity mask: they
    /// see back faces), filled from their valid neighbours by the dilation (0 where none is
    /// near: hidden under geometry).
    std::size_t invalidTexels = 0;
    AoStats stats;
};

struct TexelBakeParams {
    int resolution = 1024;
    int padding = 4; ///< texels of dilation around each UV island
    bool bentNormals = false;
    /// Throws ParameterError for a resolution outside 1..kMaxAoMapResolution or a padding
    /// outside 0..256.
    void validate() const;
};

AoMaps bakeAoMaps(const EmbreeScene& scene, const Mesh& mesh, const AoParams& params,
                  const TexelBakeParams& texel, ProgressBar* progress = nullptr);

/// The maps of values baked at the points of `tp` (`bent` empty when not asked): each
/// valid point's texel takes its values (`valid` empty: all are), then the dilation of
/// `texel.padding` texels fills the invalid texels and the islands' borders from their valid
/// neighbours; invalid texels left get AO 0, uncovered ones 1.
AoMaps aoMapsFromPoints(const TexelPoints& tp, std::span<const float> ao,
                        std::span<const glm::vec3> bent, std::span<const std::uint8_t> valid,
                        const TexelBakeParams& texel);

} // namespace chiaro
