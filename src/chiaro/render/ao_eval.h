#pragma once
// The evaluation harness of the screen-space AO methods (`chiaro ao eval`): for each view,
// the G-buffer on the GPU, each method's AO, and the Embree ray-traced AO of the same
// pixels with the same max distance; then error statistics per method, GPU times, and a
// contact sheet (reference, each method, absolute-difference heat map).
#include "chiaro/ao/raytraced.h"
#include "chiaro/core/progress.h"
#include "chiaro/render/ao_frame.h"

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace chiaro::render {

/// One method in the comparison: a name (`gtao`, `gtao+guardband`, ...) and its settings.
struct AoEvalVariant {
    std::string name;
    SsaoParams params;
    int guardBand = 0; ///< 0..512 pixels per side
    /// Object-space instead: per-pixel disk AO (DiskPixelAoPass, `disks-pixel`) with the
    /// reference's max distance; `params` and the guard band unused.
    bool disksPixel = false;
    /// Throws ParameterError for a guard band out of range or SSAO parameters out of range.
    void validate() const;
};

/// Error of an AO image against the reference over the pixels with geometry.
struct AoMetrics {
    double rmse = 0, bias = 0; ///< bias: mean(method − reference); > 0 is too open
    double edgeRmse = 0;       ///< within `edge` pixels of the image border
    double interiorRmse = 0;   ///< the other pixels: what the edge region is compared with
    /// sqrt(max(0, edge² − interior²)): the part of the edge region's error that the
    /// interior does not have, i.e. what missing off-screen neighbours cost (the guard
    /// band's target; the edge RMSE itself also holds the method's everyday error).
    double edgeExcess = 0;
    double noise = 0; ///< RMS of the error's high-pass (error − its 3×3 mean): banding and noise
    std::size_t pixels = 0, edgePixels = 0;
};

/// Accumulates squared errors over several views; `finish` turns sums into metrics.
class AoMetricsAccumulator {
  public:
    explicit AoMetricsAccumulator(int edge = 32) : m_edge(edge) {}
    /// `covered`: 1 where the reference saw geometry (its depth > 0).
    void add(const Image& ao, const Image& reference, const Image& referenceDepth);
    AoMetrics finish() const;

  private:
    int m_edge;
    double m_se = 0, m_sum = 0, m_edgeSe = 0, m_hp = 0; // m_se - m_edgeSe: the interior's
    std::size_t m_n = 0, m_edgeN = 0, m_hpN = 0;
};

/// `count` views of a scene: along its camera path (the built-in scene), around its bounds
/// from outside (`inside` false), or from within them looking across (interiors such as
/// Sponza). View 0 is the scene's own camera when it has one and no path. `focus`: the
/// bounds to frame (default: the scene's; a lone mesh on a ground plane passes the mesh's).
std::vector<Camera> aoEvalViews(const RenderScene& scene, int count, int width, int height,
                                bool inside, std::optional<Bounds> focus = std::nullopt);

struct AoEvalSettings {
    int width = 640, height = 360;
    float radius = 0.5f; ///< the methods' radius and the reference's max distance
    int referenceSamples = 256;
    int edge = 32;                           ///< the edge region of edge_rmse
    int timeWidth = 1920, timeHeight = 1080; ///< GPU times are measured at this size (0: skip)
    int views = 4;                           ///< how many views aoEvalViews makes, 1..64
    /// With an environment (equirect, RGB cd/m², the chiaro/env layout): each method's
    /// diffuse lighting (SH9 irradiance × AO, along the normal or GTAO's bent normal) is also
    /// scored against the environment's shadowed irradiance, ray-traced with Embree through
    /// `referenceSamples` cosine rays per pixel with no max distance.
    std::shared_ptr<const Image> environment;
    /// Throws ParameterError: a size outside 1..16384, a radius that is not positive, views
    /// outside 1..64,
    /// reference samples outside 1..65536, an edge region not within 1..half the image.
    void validate() const;
};

struct AoEvalMethodResult {
    AoMetrics metrics;
    double ms = 0; ///< GPU time of the AO passes at the timing size
    std::vector<std::pair<std::string, double>> passMs;
    std::vector<Image> images; ///< one AO image per view
};

/// One way of lighting with the environment, against the ray-traced shadowed irradiance.
struct AoEvalLighting {
    std::string name;        ///< "no AO", "ray-traced AO", "gtao: AO + bent normal", ...
    double relativeRmse = 0; ///< sqrt(Σ (E − E_ref)² / Σ E_ref²) over the covered pixels, luminance
    double bias = 0;         ///< Σ (E − E_ref) / Σ E_ref: > 0 too bright
    /// The same against the irradiance shadowed only by what lies within the max distance:
    /// the occlusion AO models, so this is the error of the AO approximation itself (how
    /// well A × E(n) or A × E(bent) stands for ∫ L V cos), without the far occluders no
    /// screen-space method sees.
    double localRelativeRmse = 0, localBias = 0;
};

struct AoEvalResult {
    std::vector<Camera> views;
    std::vector<Image> references;           ///< ray-traced AO per view
    std::vector<AoEvalMethodResult> methods; ///< in the order of the variants
    double referenceSeconds = 0;
    std::uint64_t referenceRays = 0;
    /// Fraction of the covered pixels where the reference is >= 0.99 (nearly open).
    double referenceOpenFraction = 0;
    /// With AoEvalSettings::environment: the ways of lighting, "no AO" first.
    std::vector<AoEvalLighting> lighting;
    /// What makes the comparison weak (a radius so small against the scene that the
    /// reference is open almost everywhere, so every method scores alike).
    std::vector<std::string> warnings;
};

/// Runs the comparison; needs a current GL context. `progress` advances by one per view and
/// per method.
AoEvalResult evaluateAo(const RenderScene& scene, const std::vector<Camera>& views,
                        const std::vector<AoEvalVariant>& variants, const AoEvalSettings& settings,
                        ProgressBar* progress = nullptr);

/// |error| on 0..0.5 to a black-red-yellow-white ramp whose codes rise linearly
/// (display-linear, as Canvas takes it): the heat maps of the AO sheets.
glm::vec3 aoErrorHeat(float error);

/// The contact sheet: one row pair per view (reference and methods; blank and heat maps of
/// |method − reference| on 0..0.5), labelled, display-linear RGB.
Image aoEvalSheet(const AoEvalResult& result, const std::vector<AoEvalVariant>& variants,
                  int tileWidth = 320);

} // namespace chiaro::render
