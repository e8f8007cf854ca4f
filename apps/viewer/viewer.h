#pragma once
// The interactive viewer (`chiaro view`): the renderer of `chiaro render` in a GLFW window,
// with Dear ImGui panels over it. The frame is the renderer's own display target, blitted
// to the window, so a screenshot of the frame equals `chiaro render` with the same camera
// and options.
//
// Panels: tone mapping (operator, auto / manual EV100 exposure, adaptation with a live plot
// of adapted vs measured luminance), every tunable of renderParameters() as a slider (its
// help as tooltip), AO method and quality with each AO stage's GPU time, the sky's sun
// (Preetham, moved live), the GPU time of every pass and a frame-time graph, the frame's
// luminance histogram under the tone curve applied to it, the resource inspector (any texture of
// the frame graph, full-window or picture-in-picture, with a probe of the value under the cursor in
// its units), and ground truth on demand (Embree AO of the view, the SSAO's error map and
// RMSE).
//
// Keys: H or F1 hide the panels · F frame the scene · C next scene camera · Tab orbit / fly
// · W A S D Q E fly (Shift: ×5) · left drag orbit (fly: look) · middle drag pan · wheel
// dolly · right click orbit around the point under the cursor · P screenshot (PNG, the
// frame) · X HDR capture (EXR, cd/m²) · K record / stop a camera path · G ground-truth AO
// · I inspector full window / picture-in-picture · R reload shaders · V v-sync · Esc quit.
#include "chiaro/core/log.h"
#include "chiaro/env/sky.h"
#include "chiaro/render/renderer.h"
#include "chiaro/scene/mesh.h"
#include "chiaro/scene/scene.h"

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

namespace chiaro::viewer {

/// A scene as the command's options make it: ready for a Renderer.
struct LoadedScene {
    RenderScene scene;
    render::RenderOptions options;
    std::optional<Camera> camera; ///< --camera; unset: the scene's
    Bounds subject;
    std::vector<std::string> warnings; ///< shown in the window (a missing texture …)
    /// Lit by an analytic sky: its parameters and rotation (the Sky panel moves its sun).
    std::optional<env::SkyParams> sky;
    float skyRotationDegrees = 0.0f;
};

/// Loads the scene at a path (or builtin name) with the command's options; throws
/// chiaro::Error naming the file. The viewer calls it at start, for File > Open and for a
/// dropped file.
using SceneLoader = std::function<LoadedScene(const std::string& scene)>;

struct ViewerOptions {
    int width = 1280, height = 720; ///< the window's size at start
    bool vsync = true;
    bool hideUi = false;
    int frames = 0;                        ///< stop after this many frames (0: when closed)
    std::filesystem::path screenshot;      ///< the last frame's PNG (without the panels)
    std::filesystem::path script;          ///< input events to replay (viewer_script.h)
    std::filesystem::path shaderDirectory; ///< hot reload (R) from here ("": not available)
    /// Compile from `shaderDirectory` from the start (an explicit --shader-dir), not only
    /// once R is pressed.
    bool shaderDirectoryFromStart = false;
    std::filesystem::path captureDirectory = "."; ///< where P, X and K write
    bool visible = true;
};

/// Opens the window and runs until it is closed, Esc, the script's quit, or `frames`.
/// Throws chiaro::Error when the window or the first scene cannot be made (later failures
/// are shown in the window and the viewer carries on). Returns the exit code.
int runViewer(const ViewerOptions& options, const std::string& scene, const SceneLoader& loader,
              const Logger& log);

} // namespace chiaro::viewer
