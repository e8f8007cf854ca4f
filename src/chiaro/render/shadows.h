#pragma once
// The shadow maps of every light, laid out in one depth atlas: what each light's views are
// (cascades for a directional light, one perspective view for a spot, six for a point
// light), where in the atlas each view lives, and the settings the passes share
// (passes/shadow/shadow_maps_pass.h renders the atlas, shadow_mask_pass.h resolves it per
// pixel into the screen-space shadow mask that the lighting reads: "deferred shadowing").
//
// Cascades (Zhang et al. 2006, "Parallel-split shadow maps"; Engel 2006, "Cascaded shadow
// maps"): the camera's depth range [n, f] is split at the "practical" points
//     z_i = λ · n (f/n)^(i/N) + (1 − λ) · (n + (f − n) i/N),
// the logarithmic scheme (even texel density in perspective) blended with the uniform one
// (which the log scheme starves far away). Each cascade is an orthographic view around the
// bounding sphere of its slice of the frustum, whose size does not change as the camera
// turns, and whose centre is snapped to whole texels in the light's frame: so a static edge
// falls on the same texels from frame to frame and does not shimmer. Its depth range covers
// the whole scene along the light, so casters outside the slice still cast.
#include "chiaro/core/enum_names.h"
#include "chiaro/scene/camera.h"
#include "chiaro/scene/light.h"

#include <array>
#include <glm/mat4x4.hpp>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace chiaro::render {

enum class ShadowFilter {
    Hard, ///< one bilinear depth-compare tap (2×2 texels)
    Pcf,  ///< percentage-closer filtering: 16 bilinear taps over a disc of `pcfRadius` texels
    /// Percentage-closer soft shadows (Fernando 2005): a blocker search, then PCF over the
    /// penumbra the light's size gives at that blocker distance (contact-hardening)
    Pcss,
};
inline constexpr EnumName<ShadowFilter> kShadowFilterNames[] = {
    {ShadowFilter::Hard, "hard"}, {ShadowFilter::Pcf, "pcf"}, {ShadowFilter::Pcss, "pcss"}};

/// The shadows of a frame: `chiaro render --shadow-*`.
struct ShadowSettings {
    bool enabled = true;
    /// The atlas's side, texels (one GL_DEPTH_COMPONENT32F texture): 256..16384. Cascades and
    /// spot maps get a quarter of it each, point-light faces an eighth; when the atlas is full,
    /// a light's tiles are halved, down to 64 texels, and past that the light casts no shadow
    /// (a warning names it).
    int atlasSize = 4096;
    int cascades = 4;          ///< of the first directional light (the sun), 1..4
    float splitLambda = 0.75f; ///< the practical split scheme's λ: 0 uniform, 1 logarithmic
    /// The last fraction of each cascade's depth range is blended with the next one, 0..0.5.
    float cascadeBlend = 0.1f;
    /// View depth (m) the cascades reach; 0: the far side of the scene's bounding sphere.
    float maxDistance = 0;
    /// Lights with a shadow, at most 8 (two RGBA8 mask textures); the first ones in the
    /// scene's order (directional lights first). The others are lit unshadowed.
    int maxLights = 8;
    ShadowFilter filter = ShadowFilter::Pcf;
    float pcfRadius = 1.5f; ///< texels (pcf; the least kernel of pcss), 0.5..8
    /// PCSS's light sizes: a point or spot light's radius (m), and the sun's angular radius.
    float lightRadius = 0.05f;
    float sunAngularRadiusDegrees = 0.265f;
    /// Screen-space contact shadows (a short ray march in the depth buffer towards the light)
    /// over this length (m); 0: none. For what the maps' resolution and bias miss.
    float contactLength = 0.1f;
    bool operator==(const ShadowSettings&) const = default;
    /// Throws ParameterError naming the field out of range.
    void validate() const;
};

/// The practical split scheme: count + 1 depths from zNear to zFar (both included).
std::vector<float> cascadeSplits(float zNear, float zFar, int count, float lambda);

/// One view of the atlas: a light's camera and where its map lies.
struct ShadowView {
    glm::mat4 worldToClip{1.0f}; ///< world → the view's clip space (OpenGL)
    int x = 0, y = 0, size = 0;  ///< the tile in the atlas, texels
    bool perspective = false;
    /// World size of one texel: at light-space depth 1 for a perspective view (× the depth),
    /// everywhere for an orthographic one.
    float texelWorld = 0;
    float zNear = 0, zFar = 0; ///< the view's depth range (perspective: to linearise depth)
};

/// The bounding sphere (centre, radius) of the camera's frustum between view depths z0 and
/// z1 (> 0): the sphere of least radius through the slice's corners.
std::pair<glm::vec3, float> frustumSliceSphere(const Camera& camera, float z0, float z1);

/// An orthographic view along `direction` (into the scene) around the sphere (centre,
/// radius), its centre snapped to texels of a `size`-texel map, its depth range covering the
/// sphere (sceneCentre, sceneRadius) of every caster.
ShadowView cascadeView(glm::vec3 direction, glm::vec3 centre, float radius, int size,
                       glm::vec3 sceneCentre, float sceneRadius);

/// Spot lights with a wider outer cone get a point light's six faces (a perspective view of
/// a 160° cone would spread its texels thin, and past 90° it cannot hold the cone at all).
inline constexpr float kWideSpotDegrees = 60.0f;

/// A spot light's perspective view: its cone plus `border` texels on every side (the
/// filter's footprint stays inside the tile), out to its range or the far side of the scene.
ShadowView spotView(const Light& light, int size, int border, glm::vec3 sceneCentre,
                    float sceneRadius);

/// A point light's six faces (+X, −X, +Y, −Y, +Z, −Z): 90° frusta widened by `border` texels,
/// so that a point on one face's edge still has its filter's footprint in that face.
std::array<ShadowView, 6> pointViews(const Light& light, int size, int border,
                                     glm::vec3 sceneCentre, float sceneRadius);

/// Which face of pointViews() a direction from the light falls in: its major axis
/// (common/shadow_params.glsl's pointShadowFace, which the mask shader uses).
int pointFace(glm::vec3 fromLight);

/// A buddy allocator of square power-of-two tiles in a square atlas.
class AtlasAllocator {
  public:
    explicit AtlasAllocator(int atlasSize);
    /// A free tile of side `size` (a power of two ≤ the atlas), or none when it is full.
    std::optional<std::array<int, 2>> allocate(int size);

  private:
    int m_size;
    std::vector<std::vector<std::array<int, 2>>> m_free; // per level: 0 = the whole atlas
};

/// The shadowed lights of a scene and their tiles.
struct ShadowPlan {
    struct Entry {
        int light = -1;    ///< index in the scene's lights
        int firstView = 0; ///< into the plan's views
        int viewCount = 0; ///< cascades, 1 (spot) or 6 (point)
        int tileSize = 0;  ///< texels per view
        int channel = 0;   ///< shadow-mask channel: texture channel / 4, component channel % 4
        /// The cascades' far view depths (m) in the last frame (ShadowMapsPass fills them).
        std::array<float, 4> cascadeEnd{};
    };
    std::vector<Entry> lights;
    /// The views' tiles (their matrices are filled per frame: ShadowMapsPass).
    std::vector<ShadowView> views;
    /// One line per light left without a shadow, and why.
    std::vector<std::string> warnings;
    /// The mask channel of scene light `light`, or −1 when it has no shadow.
    int channelOf(int light) const;
};

/// Directional lights first (the first one takes the cascades; others one view each, fitted
/// to the scene), then spot and point lights in the scene's order, up to maxLights.
ShadowPlan planShadows(std::span<const Light> lights, const ShadowSettings& settings);

} // namespace chiaro::render
