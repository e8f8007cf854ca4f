#pragma once
// The options `chiaro render` and `chiaro view` share: the scene and how it is lit, the
// camera, the tone curve and exposure, the AO and the passes' parameters. One list, so the
// viewer takes every option the renderer does and a frame set up the same way renders the
// same pixels in both.
#include "chiaro/core/log.h"
#include "chiaro/env/sky.h"
#include "chiaro/render/renderer.h"
#include "chiaro/scene/scene_loader.h"
#include "ssao_options.h"

#include <CLI/CLI.hpp>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace chiaro::cli {

struct RenderSetupOptions {
    CLI::App* cmd = nullptr;
    std::string scene = "builtin", size = "1280x720", camera, op = "reinhard", exposure = "auto";
    double ev100 = 0;
    bool noAdaptation = false, allowExternalFiles = false, noBloom = false, ambientSpecular = false;
    bool blueShift = false;
    std::string glare = "bloom"; ///< a preset of render::glarePresets()
    std::string bloomFilter = "box";
    double ambient = -1, sun = -1, groundAmbient = -1;
    std::string sky, environment, background;
    double environmentNits = 0;
    float environmentRotation = 0, turbidity = 2.5f, sunElevation = 35, sunAzimuth = 135,
          albedo = 0.2f;
    int environmentSize = 256;
    std::string sunDirection = "-0.4,-0.8,-0.45";
    std::string shading = "scene", cameraPath, dither = "ordered";
    std::string display = "sdr"; ///< sdr | pq | hlg
    double peakNits = 1000;
    render::HdrStorage hdrStorage = render::HdrStorage::Rgba16f;
    bool noPreExposure = false;
    std::string ao = "none"; ///< none, an SSAO method, or an object-space one (disks, disks-gpu)
    int aoGuardBand = 0;
    int diskPasses = 1;          ///< --ao disks*: passes (DiskAoParams::passes)
    bool triangleLeaves = false; ///< --ao disks: the tree's leaves the triangles, exact
    /// --ao disks*: occluders' max distance, "auto" (unlimited from outside the scene, the
    /// AO radius inside: an interior), "inf" or world units
    std::string diskMaxDistance = "auto";
    std::string diskExecution = "auto"; ///< --ao disks-pixel: auto, gpu or cpu
    std::string indirect = "none";      ///< none | disks | rays
    int indirectBounces = 1, indirectSamples = 64;
    SsaoOptions ssao;
    /// --shadow-*, --no-shadows, --contact-shadows, --light-radius (render/shadows.h)
    render::ShadowSettings shadows;
    bool noShadows = false;
    /// --fog-* (render/passes/fog/fog_pass.h)
    render::FogSettings fog;
    std::string fogGrid = "auto";
    bool noFogShadows = false, noFogTemporal = false;
    /// --clouds, --cloud-* (render/passes/clouds/cloud_pass.h)
    render::CloudSettings clouds;
    std::string cloudLayer, cloudWind, cloudOffset;
    bool noCloudShadows = false;
    /// The passes' tunables (render::renderParameters()), by name, as given.
    std::map<std::string, double> tunables;

    bool given(const char* option) const { return cmd->count(option) > 0; }
    /// --ao names an object-space method (per vertex: the disks) rather than a screen-space one.
    bool vertexAo() const;
};

/// The shadow options (--shadow-*, --pcf-radius, --light-radius, --contact-shadows; and
/// --no-shadows when `noShadows` is given): render's, view's and `shadow eval`'s.
void addShadowOptions(CLI::App* cmd, render::ShadowSettings& settings, bool* noShadows);

/// Adds the shared options to `cmd` (render's and view's).
void addRenderSetupOptions(CLI::App* cmd, RenderSetupOptions& o);

/// The option that sets a library parameter of these options, for Command::option.
std::string renderSetupOption(const std::string& parameter);

/// What the options make of a scene: ready for render::Renderer.
struct RenderSetup {
    RenderScene scene;
    render::RenderOptions options;
    std::optional<Camera> camera;             ///< --camera; unset: the scene's (or its path's)
    std::vector<std::filesystem::path> files; ///< every file read: scene, .bin, textures, env
    Bounds subject;
    std::vector<std::string> warnings; ///< the loader's (also logged): missing textures …
    bool sky = false;                  ///< lit by Preetham's sky (skyParams)
    env::SkyParams skyParams;
};

/// Checks every option that needs no file (throws UsageError naming the option); returns
/// the render options as far as they are known before the scene is read.
render::RenderOptions checkRenderSetup(const RenderSetupOptions& o);
/// The files the options name (the scene unless generated, the camera path, the
/// environment): inputs no output may overwrite.
std::vector<std::filesystem::path> renderSetupInputs(const RenderSetupOptions& o,
                                                     const std::string& scene);
/// Reads `scene` (a path or builtin name; the options' SCENE by default) and its
/// environment, and lights it as the options say. Throws chiaro::Error naming the file.
RenderSetup loadRenderSetup(const RenderSetupOptions& o, const std::string& scene,
                            const Logger& log);

} // namespace chiaro::cli
