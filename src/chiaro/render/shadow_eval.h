#pragma once
// The shadow evaluation (`chiaro shadow eval`): the renderer's shadow mask of every shadowed
// light against ray-traced visibility from the same light, per pixel.
//
// For each view the renderer draws the frame; Embree traces the primary ray of every pixel
// (the same camera) and, from its hit, a ray to each light. A pixel is compared where the
// light reaches it (inside a spot's cone and a light's range, facing it by more than
// `grazing`) and where the rasterised depth agrees with the traced one (not on a silhouette,
// where the two see different surfaces). The mask is lit where it is above 1/2. Pixels
// within `penumbraBand` pixels of a change in the traced visibility are left out: that is
// where the filter's penumbra (PCF's few texels, PCSS's light size) belongs. The mismatch is
// the fraction of the others where mask and rays disagree: light leaks (lit where a ray is
// blocked) and false shadow (acne, over-biased contacts).
#include "chiaro/core/image.h"
#include "chiaro/core/progress.h"
#include "chiaro/render/renderer.h"
#include "chiaro/scene/scene.h"

#include <string>
#include <vector>

namespace chiaro::render {

struct ShadowEvalSettings {
    int width = 640, height = 360;
    int views = 2;        ///< aoEvalViews' views, 1..64
    int penumbraBand = 3; ///< pixels left out around the traced shadow's edges, 0..64
    float grazing = 0.1f; ///< pixels with |n·l| below this are left out (the terminator)
    /// The GPU time of the shadow passes is measured at this size (0: not measured).
    int timeWidth = 1920, timeHeight = 1080;
    ShadowSettings shadows;
    /// Throws ParameterError for values out of range.
    void validate() const;
};

/// One shadowed light over every view.
struct ShadowLightEval {
    int light = -1;              ///< index in the scene's lights
    std::string type;            ///< "directional", "spot" or "point"
    std::size_t pixels = 0;      ///< compared, outside the penumbra band
    std::size_t leaks = 0;       ///< lit in the mask, blocked for the rays
    std::size_t falseShadow = 0; ///< shadowed in the mask, open for the rays
    std::size_t bandPixels = 0;  ///< left out in the band
    double mismatch() const { return pixels ? double(leaks + falseShadow) / double(pixels) : 0.0; }
};

struct ShadowEvalResult {
    std::vector<Camera> views;
    std::vector<ShadowLightEval> lights; ///< in the plan's order
    /// Per view: the frame (display, RGB), then per light its mismatch map (RGB: grey lit
    /// and agreeing, black shadowed and agreeing, red leaks, blue false shadow, dark yellow
    /// the band, dark outside the comparison).
    std::vector<Image> frames;
    std::vector<std::vector<Image>> maps;
    /// GPU times at the timing size (ms): every map rendered ("shadow", the first frame),
    /// the cascades alone ("shadow.cascades", the camera moved) and the mask.
    double allMapsMs = 0, cascadesMs = 0, maskMs = 0, frameMs = 0;
    std::vector<std::string> warnings; ///< the plan's: lights left without a shadow
};

/// Channel `channel` of the last frame's shadow mask (1 lit; ShadowPlan::Entry::channel), row
/// 0 at the top, the output's size: needs RenderOptions::keepAllResources.
Image readShadowMask(const Renderer& renderer, int channel);

/// Needs a current GL context. `progress` advances by one per view.
ShadowEvalResult evaluateShadows(const RenderScene& scene, const std::vector<Camera>& views,
                                 const ShadowEvalSettings& settings,
                                 ProgressBar* progress = nullptr);

/// The sheet: per view a row of the frame and each light's mismatch map, labelled.
Image shadowEvalSheet(const ShadowEvalResult& result, int tileWidth = 320);

} // namespace chiaro::render
