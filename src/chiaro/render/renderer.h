#pragma once
// The frame: a list of passes over named resources, each timed with GPU queries.
//   shadow      sun depth map (first frame only)   → shadowMap
//   gbuffer     meshes                             → depth, normal, baseColor, material, emissive
//               (larger by the AO guard band on every side when one is set)
//   ao.*        G-buffer                           → AO (screen-space, when enabled; ssao.h)
//   lighting    G-buffer, AO (or white), shadowMap → hdr (RGBA16F, cd/m²; sky where empty)
//   luminance   hdr                                → log-average, percentiles, trimmed mean
//   adaptation  luminance                          → adapted luminance, exposure (GPU state)
//   bloom       hdr, adapted luminance             → bloomed (RGBA16F, cd/m², energy kept)
//   tonemap     bloomed, exposure                  → display (RGBA8, sRGB)
// Resources are allocated once; a frame allocates nothing.
#include "chiaro/core/image.h"
#include "chiaro/render/passes/adaptation/adaptation_pass.h"
#include "chiaro/render/passes/bloom/bloom_pass.h"
#include "chiaro/render/passes/luminance/luminance_pass.h"
#include "chiaro/render/passes/ssao/ssao_pass.h"
#include "chiaro/render/passes/tonemap/tonemap_pass.h"
#include "chiaro/render/scene.h"
#include "chiaro/tonemap/operators.h"

#include <memory>
#include <optional>

namespace chiaro::render {

struct RenderOptions {
    int width = 1280, height = 720;
    Operator op = Operator::Reinhard; ///< any global operator (not reinhard-local, ward-histogram)
    /// Manual exposure: EV100 of the luminance mapped to the key (middle grey) —
    /// L = 2^EV100 · 12.5 / 100 cd/m². Unset: auto exposure.
    std::optional<float> ev100;
    bool adaptation = true; ///< eye adaptation across frames; false: jump to the target
    render::AdaptationPass::Params adaptationParams;
    render::LuminancePass::Params luminanceParams;
    int shadowMapSize = 2048;
    /// The lighting pass's HDR target: GL_RGBA16F (default), GL_RGBA32F, GL_R11F_G11F_B10F.
    GLenum hdrFormat = GL_RGBA16F;
    bool bloom = true;
    render::ToneMapPass::Dither dither = render::ToneMapPass::Dither::Ordered; ///< before 8 bits
    BloomPass::Params bloomParams;
    /// Screen-space AO on the ambient term; unset: none.
    std::optional<SsaoParams> ssao;
    /// The ambient's specular part (metallic-roughness materials), occluded by the AO's
    /// bent normal; off: the ambient is diffuse only (see DeferredLightingPass::Params).
    bool ambientSpecular = false;
    /// Extra G-buffer pixels on every side for screen-space AO (the guard band), 0..512.
    int aoGuardBand = 0;
    /// Throws UsageError: size outside 1..16384, or an operator the GPU does not have.
    void validate() const;
};

class Renderer {
  public:
    /// Uploads the scene; needs a current GL context.
    Renderer(const RenderScene& scene, const RenderOptions& options);
    ~Renderer();
    /// Renders one frame. `dt`: seconds since the previous frame (adaptation); `cut`:
    /// reset adaptation (first frame, camera cut).
    void render(const Camera& camera, float dt, bool cut);
    /// The display image of the last frame (RGB 8-bit, sRGB, row 0 at the top).
    EncodedImage readDisplay() const;
    /// The HDR frame before bloom, exposure and tone mapping: RGB cd/m², row 0 at the top.
    Image readHdr() const;
    /// The screen-space AO of the last frame (1 channel, row 0 at the top); all 1 without AO.
    Image readAo() const;
    render::AdaptationState adaptation() const;
    render::LuminanceResult luminance() const;
    /// Per-pass GPU times (ms) as last measured.
    std::vector<std::pair<std::string, double>> passTimes();

  private:
    struct Impl;
    std::unique_ptr<Impl> m;
};

} // namespace chiaro::render
