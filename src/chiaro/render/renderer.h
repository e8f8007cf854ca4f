#pragma once
// The frame of `chiaro render`, a frame graph (graph.h) of these passes:
//   vertexAo    meshes, lights (when they move)      → vertexAo.values (object-space AO and
//                                                      indirect light per vertex: --ao disks,
//                                                      disks-gpu; --indirect disks)
//   gbuffer     meshes, vertexAo.values              → gbuffer.* (the output + the AO guard band)
//   diskPixelAo meshes (when they move), gbuffer.viewDepth, gbuffer.normal → ao,
//                                                      ao.bentNormals (--ao disks-pixel)
//   shadow      every shadowed light's depth maps in one atlas (the sun's cascades when the
//               camera moves; the others when a light or a mesh moves) → shadow.atlas,
//               shadow.views, shadow.lights
//   shadowMask  gbuffer.depth, gbuffer.normal, shadow.* → shadow.mask (+ shadow.mask1): each
//               shadowed light's visibility per pixel, PCF/PCSS and contact shadows
//   fog         shadow.* (the lights' in-scattering through the maps) → fog.params and its
//               froxel volumes (--fog-density): medium + in-scattering, then integrated
//   environment equirect → cubes, prefiltered (when it changes) → env.dfg (+ its cubes, SH9)
//   clouds      gbuffer.viewDepth → clouds.params (--clouds): the sun's shadow map through the
//               clouds, the layer ray-marched at reduced resolution, blended into its history
//   ao          gbuffer.viewDepth, gbuffer.normal    → ao, ao.bentNormals (when --ao is set)
//   lighting    gbuffer.*, ao, shadow.mask, fog, clouds, env.dfg → hdr (fog applied) (RGBA16F,
//   cd/m²; sky where empty;
//                                                      or any HdrTarget), hdr.block
//   luminance   hdr                                  → luminance (log-average, percentiles …)
//   adaptation  luminance                            → adaptation (adapted luminance, exposure)
//   bloom       hdr, adaptation                      → bloomed (RGBA16F, cd/m², energy kept)
//   tonemap     bloomed (or hdr), luminance, adaptation → display (RGBA8, sRGB)
// The graph orders them from their declarations and allocates once; a frame allocates
// nothing (a test counts GL object creations). `chiaro render --graph` draws it.
#include "chiaro/core/enum_names.h"
#include "chiaro/core/image.h"
#include "chiaro/render/graph.h"
#include "chiaro/render/hdr_target.h"
#include "chiaro/render/passes/adaptation/adaptation_pass.h"
#include "chiaro/render/passes/bloom/bloom_pass.h"
#include "chiaro/render/passes/clouds/cloud_pass.h"
#include "chiaro/render/passes/disk_pixel_ao/disk_pixel_ao_pass.h"
#include "chiaro/render/passes/environment/environment_pass.h"
#include "chiaro/render/passes/fog/fog_pass.h"
#include "chiaro/render/passes/glare/glare_pass.h"
#include "chiaro/render/passes/luminance/luminance_pass.h"
#include "chiaro/render/passes/ssao/ssao_pass.h"
#include "chiaro/render/passes/tonemap/tonemap_pass.h"
#include "chiaro/render/passes/vertex_ao/vertex_ao_pass.h"
#include "chiaro/render/shadows.h"
#include "chiaro/scene/scene.h"
#include "chiaro/tonemap/operators.h"

#include <memory>
#include <optional>
#include <span>

namespace chiaro::render {

struct RenderOptions {
    int width = 1280, height = 720;
    Operator op = Operator::Reinhard; ///< OperatorInfo::rendered(): the global curves,
                                      ///< reinhard-local, durand02
    /// Manual exposure: EV100 of the luminance mapped to the key (middle grey) —
    /// L = 2^EV100 · 12.5 / 100 cd/m². Unset: auto exposure.
    std::optional<float> ev100;
    bool adaptation = true; ///< eye adaptation across frames; false: jump to the target
    render::AdaptationPass::Params adaptationParams;
    render::LuminancePass::Params luminanceParams;
    /// Shadows of every light: the atlas, cascades, filter and contact shadows (shadows.h).
    ShadowSettings shadows;
    /// Volumetric fog in a froxel grid (passes/fog/fog_pass.h); density 0: none.
    FogSettings fog;
    /// Volumetric clouds over the scene (passes/clouds/cloud_pass.h); coverage 0: none.
    CloudSettings clouds;
    /// How the HDR frame is stored (hdr_target.h): a float format (RGBA16F by default) or a
    /// packed encoding of the HDRFormats sample (RGBE8, RGBM, RGBD, LogLuv, RGB9E5).
    HdrStorage hdrStorage = HdrStorage::Rgba16f;
    /// Pre-expose the stored frame by the previous frame's exposure (every storage but RGBA16F
    /// and RGBA32F): what the fixed-range encodings need; false shows them without it.
    bool preExposure = true;
    bool bloom = true;
    Dither dither = Dither::Ordered; ///< before 8 bits
    /// The display: sRGB (SDR), or an HDR display's PQ or HLG signal at peakNits
    /// (render/passes/tonemap/tonemap_pass.h; readDisplay() then gives 16 bits).
    DisplaySignal display;
    /// Blue shift of night vision before the tone curve, from the eye's adapted luminance
    /// (common/blue_shift.glsl; `tonemap --blue-shift` on the CPU).
    bool blueShift = false;
    BloomPass::Params bloomParams;
    /// Star streaks and lens ghosts after bloom (glare_presets.h); unset: none.
    std::optional<GlarePass::Params> glare;
    /// Screen-space AO on the ambient term; unset: none.
    std::optional<SsaoParams> ssao;
    /// Object-space AO per vertex on the ambient term (disk AO, recomputed when a mesh
    /// moves); unset: none. One AO at a time: not with `ssao`.
    std::optional<VertexAoParams> vertexAo;
    /// Indirect light per vertex from the scene's lights (bounced by the disks or gathered
    /// with rays, recomputed when a mesh or the sun moves), added as reflected light; unset:
    /// none.
    std::optional<IndirectParams> indirect;
    /// The ambient's specular part (metallic-roughness materials), occluded by the AO's
    /// bent normal; off: the ambient is diffuse only (see DeferredLightingPass::Params).
    bool ambientSpecular = false;
    /// The environment's cubes (face size, prefiltered levels, samples), when the scene has
    /// one (RenderScene::environment).
    EnvironmentPass::Params environmentParams;
    /// Extra G-buffer pixels on every side for screen-space AO (the guard band), 0..512.
    int aoGuardBand = 0;
    /// Keep every texture of the frame graph after the frame, none sharing memory, so that
    /// any can be inspected by name (the viewer's resource inspector); costs memory.
    bool keepAllResources = false;
    bool operator==(const RenderOptions&) const = default;
    /// Throws UsageError: size outside 1..16384, or an operator the GPU does not have.
    void validate() const;
};

/// The memory traffic of the HDR frame (`hdr`) in one frame: written once by the lighting,
/// then read in full by each pass that reads it, as many times as it reads it (bloom and glare
/// twice: their bright pass and their composite). Texture caches and compression are not
/// modelled: it is the bytes the storage format decides.
struct HdrTraffic {
    struct Reader {
        std::string pass;
        int reads = 1;
    };
    std::vector<Reader> readers;
    int reads = 0;                   ///< full-frame reads in all
    double bytesPerFrame = 0;        ///< (1 + reads) × pixels × bits per pixel / 8
    double rgba16fBytesPerFrame = 0; ///< the same frame stored as RGBA16F (the default)
};

class ShadowMapsPass;
class VolumePass;

class Renderer {
  public:
    /// Uploads the scene; needs a current GL context.
    Renderer(const RenderScene& scene, const RenderOptions& options);
    ~Renderer();
    /// A time-of-day step: the environment's new radiance (same size or not) and its sun's
    /// disc, and the scene's first directional light (the shadowed sun) along `sun`'s
    /// direction (into the scene) with its illuminance and colour. The next frame
    /// re-prefilters the environment and re-renders the shadow map. Throws Error when the
    /// scene had no environment or no sun.
    void updateSky(const EnvironmentLight& environment, const Light& sun);
    /// A deforming mesh's next pose: new vertices for scene object `object` (same vertex and
    /// triangle count; chiaro::Error otherwise). The next frame redraws it, re-renders the
    /// shadow map and recomputes the object-space AO. The depth range and the shadow map stay
    /// fitted to the first pose's bounds.
    void updateMesh(std::size_t object, const Mesh& mesh);
    /// Renders one frame. `dt`: seconds since the previous frame (adaptation); `cut`:
    /// reset adaptation (first frame, camera cut). A pre-exposed target takes its pre-exposure
    /// from the previous frame; on a cut (and the first frame), which has none, the frame is
    /// rendered again, reading the results back each time, until its pre-exposure is within
    /// half a stop of the one it asks for, or 5 renders (one with a manual EV100 in a
    /// wide-range storage, whose pre-exposure is known).
    void render(const Camera& camera, float dt, bool cut);
    /// Applies the tunables of `options` (renderParameters(): bloom, adaptation, the AO's
    /// radius, falloff and thickness) and the manual exposure to the next frames, keeping
    /// the frame graph and the eye's state. Returns false, changing nothing, when `options`
    /// differs in anything else: that needs a new Renderer.
    bool setTunables(const RenderOptions& options);
    const RenderOptions& options() const;
    /// The display image of the last frame (RGB, row 0 at the top): 8-bit sRGB, or 16-bit
    /// PQ/HLG for an HDR display.
    EncodedImage readDisplay() const;
    /// The HDR frame before bloom, exposure and tone mapping: RGB cd/m², row 0 at the top
    /// (decoded and divided by the pre-exposure as every pass that reads it does).
    Image readHdr() const;
    /// How the HDR frame is stored, and the pre-exposure the last frame was stored with (1
    /// when not pre-exposed; a read-back).
    const HdrTarget& hdrTarget() const;
    float preExposure() const;
    /// The HDR frame's memory traffic per frame (HdrTraffic).
    HdrTraffic hdrTraffic() const;
    /// Renders of the last call to render() (more than 1 on a cut while the pre-exposure
    /// settled).
    int lastRenderCount() const;
    /// The AO of the last frame (1 channel, row 0 at the top): the screen-space AO, or the
    /// object-space AO as the G-buffer interpolated it (times any occlusion texture); all 1
    /// without AO.
    Image readAo() const;
    /// The object-space AO and light pass (nullptr without RenderOptions::vertexAo and
    /// indirect): its per-vertex values and its CPU time.
    const VertexAoPass* vertexAo() const;
    /// The per-pixel disk AO pass (nullptr unless RenderOptions::vertexAo's method is
    /// disks-pixel).
    const DiskPixelAoPass* diskPixelAo() const;
    render::AdaptationState adaptation() const;
    render::LuminanceResult luminance() const;
    /// The last frame's luminance histogram (LuminancePass::histogram).
    std::vector<std::uint32_t> luminanceHistogram() const;
    /// Per-pass GPU times (ms) as last measured, stages nested after their pass.
    std::vector<gpu::GpuTimers::Entry> passTimes();
    /// The tone-mapping settings of the renderer's curve (`chiaro tonemap`'s, for a frame in
    /// cd/m²): with the read-back adaptation state as ToneMapSettings::frame, the CPU operator
    /// maps readHdr() to readDisplay() (before bloom's and dither's changes).
    ToneMapSettings toneMapSettings() const;
    /// Lights the shadow atlas or mask had no room for, one line each (ShadowPlan::warnings).
    const std::vector<std::string>& shadowWarnings() const;
    /// The scene's lights as the renderer holds them (updateSky moves the sun).
    std::span<const Light> lights() const;
    /// The shadow maps pass (nullptr without shadowed lights): its plan and atlas.
    const ShadowMapsPass* shadowMaps() const;
    /// The clouds pass (nullptr without RenderOptions::clouds): its result and shadow map.
    const CloudPass* clouds() const;
    /// The direct volume rendering pass; nullptr without a volume.
    const VolumePass* volume() const;
    /// The frame graph (inspection: resources by name, the diagram).
    const FrameGraph& graph() const;

  private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

} // namespace chiaro::render
