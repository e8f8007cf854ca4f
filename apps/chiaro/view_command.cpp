#include "view_command.h"

#include "chiaro/core/error.h"
#include "cli_util.h"
#include "render_setup.h"
#include "viewer.h"
#include "viewer_script.h"

#include <algorithm>
#include <fmt/format.h>

namespace fs = std::filesystem;

namespace chiaro::cli {

struct ViewCommand::Options {
    CLI::App* cmd = nullptr;
    RenderSetupOptions setup;
    std::string screenshot, script, shaderDir, captureDir = ".";
    int frames = 0;
    bool exit = false, hideUi = false, noVsync = false;
};

ViewCommand::ViewCommand(CLI::App& app) : m(std::make_unique<Options>()) {
    Options& o = *m;
    o.cmd = app.add_subcommand(
        "view", "Interactive viewer: the renderer of chiaro render in a window (GLFW + Dear "
                "ImGui), every pass's parameters live, the resource inspector, ray-traced AO "
                "on demand. Needs a display (X11; over SSH: ssh -X, or xvfb-run with "
                "--screenshot)");
    addRenderSetupOptions(o.cmd, o.setup);
    o.cmd->add_option("--screenshot", o.screenshot,
                      "Save the last frame (without the panels) as PNG when the viewer stops");
    o.cmd->add_option("--frames", o.frames, "Stop after this many frames (0: when closed)")
        ->capture_default_str();
    o.cmd->add_flag("--exit", o.exit,
                    "Stop after --frames or at the script's end (the default "
                    "when either is given)");
    o.cmd->add_flag("--hide-ui", o.hideUi, "Start with the panels hidden (H shows them)");
    o.cmd->add_flag("--no-vsync", o.noVsync, "Do not wait for the display's refresh (V toggles)");
    o.cmd->add_option("--script", o.script,
                      "Replay a JSON list of input events: keys, drags, waits in frames, "
                      "control changes, screenshots (see docs/viewer.md)");
    o.cmd->add_option("--shader-dir", o.shaderDir,
                      "Compile the shaders of this folder from the start, and again on R (hot "
                      "reload). Without it the embedded shaders run, and R in a build folder "
                      "switches to the source tree's shaders/");
    o.cmd
        ->add_option("--capture-dir", o.captureDir,
                     "Where P (screenshot), X (HDR capture) and K (camera path) write")
        ->capture_default_str();
    o.cmd->footer("\nKeys: H panels · F frame · C scene camera · Tab orbit/fly · WASDQE fly · "
                  "left drag orbit · middle drag pan · wheel dolly · right click orbit here · "
                  "P screenshot · X HDR · K record path · G ground-truth AO · I inspector "
                  "full/PiP · R reload shaders · V v-sync · Esc quit\n"
                  "Examples:\n  chiaro view builtin:spheres --environment studio.exr\n"
                  "  xvfb-run -s '-screen 0 1280x720x24' chiaro view --frames 10 "
                  "--screenshot shot.png   # over SSH without X forwarding");
}

ViewCommand::~ViewCommand() = default;

bool ViewCommand::selected() const {
    return bool(*m->cmd);
}

std::string ViewCommand::option(const std::string& parameter) const {
    return renderSetupOption(parameter);
}

int ViewCommand::run(const Logger& log, bool quiet) const {
    (void)quiet;
    const Options& o = *m;
    const render::RenderOptions ro = checkRenderSetup(o.setup);
    if (ro.display.hdr())
        throw UsageError("--display " + o.setup.display +
                         ": the viewer's window is SDR (chiaro render writes PQ/HLG files)");
    if (o.frames < 0 || o.frames > 10000000) throw UsageError("--frames must be within 0..10^7");
    if (!o.screenshot.empty() && extensionOf(o.screenshot) != ".png")
        throw UsageError(fmt::format("{}: --screenshot must be .png", o.screenshot));
    if (o.exit && o.frames == 0 && o.script.empty())
        throw UsageError("--exit needs --frames N or --script FILE");
    viewer::ViewerOptions vo;
    vo.width = ro.width;
    vo.height = ro.height;
    vo.vsync = !o.noVsync && o.frames == 0 && o.script.empty(); // scripted runs go flat out
    vo.hideUi = o.hideUi;
    vo.frames = o.frames;
    vo.screenshot = o.screenshot;
    vo.script = o.script;
    vo.captureDirectory = o.captureDir;
    if (!o.shaderDir.empty()) {
        vo.shaderDirectory = o.shaderDir;
        vo.shaderDirectoryFromStart = true;
    }
#if defined(CHIARO_SOURCE_SHADERS) && defined(CHIARO_BUILD_DIR)
    else {
        // Run from its build folder (not installed), R reloads the source tree's shaders.
        std::error_code ec;
        const fs::path exe = fs::canonical("/proc/self/exe", ec);
        const fs::path build = fs::weakly_canonical(CHIARO_BUILD_DIR, ec);
        const auto [b, e] = std::mismatch(build.begin(), build.end(), exe.begin(), exe.end());
        if (!ec && b == build.end() && fs::is_directory(CHIARO_SOURCE_SHADERS))
            vo.shaderDirectory = CHIARO_SOURCE_SHADERS;
    }
#endif
    if (!vo.shaderDirectory.empty() && !fs::is_directory(vo.shaderDirectory))
        throw IoError(vo.shaderDirectory, "--shader-dir: not a folder");
    if (!o.script.empty()) viewer::loadScript(o.script); // a bad script fails before a window

    if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY"))
        throw Error("chiaro view needs a display: none is set (DISPLAY). Over SSH use ssh -X, "
                    "or run it under xvfb-run with --frames N --screenshot FILE; chiaro "
                    "render needs none");
    const viewer::SceneLoader loader = [&](const std::string& scene) {
        RenderSetup s = loadRenderSetup(o.setup, scene, log);
        viewer::LoadedScene l;
        l.scene = std::move(s.scene);
        l.options = s.options;
        l.camera = s.camera;
        l.subject = s.subject;
        l.warnings = std::move(s.warnings);
        if (s.sky) l.sky = s.skyParams;
        l.skyRotationDegrees = o.setup.environmentRotation;
        return l;
    };
    return viewer::runViewer(vo, o.setup.scene, loader, log);
}

} // namespace chiaro::cli
