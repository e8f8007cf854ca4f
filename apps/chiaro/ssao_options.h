#pragma once
// Command-line options of screen-space AO, shared by `chiaro render --ao` and
// `chiaro ao eval`, and the scene argument both take (builtin, glTF or any mesh).
#include "chiaro/core/log.h"
#include "chiaro/render/passes/ssao/ssao_pass.h"
#include "chiaro/render/render_parameters.h"
#include "chiaro/scene/scene.h"
#include "chiaro/scene/scene_loader.h"

#include <CLI/CLI.hpp>
#include <optional>
#include <string>

namespace chiaro::cli {

struct SsaoOptions {
    std::string quality = "high", noise = "tile4x4";
    std::optional<double>
        radius; ///< unset: the caller's default (defaultAoRadius in ao/raytraced.h)
    int samples = 0, steps = 0, iterations = 1; ///< 0: the quality preset's
    bool noBlur = false, halfRes = false, temporal = false, haloFix = false, multiBounce = false;
    double thickness = 0, falloff = 0.1;
};

/// A tunable's help for --help: its text, unit and default (the range is its check's).
std::string renderParameterHelp(const render::RenderParameter& p);

/// The check of a tunable's value against its range, in the library's words.
CLI::Validator renderParameterRange(const render::RenderParameter& p);

/// The --ao-* option that sets an SSAO parameter (ParameterError's name), if there is one.
std::optional<std::string> ssaoOption(const std::string& parameter);

/// Adds --ao-quality, --ao-radius, --ao-samples, --ao-steps, --ao-noise, --ao-no-blur,
/// --ao-half-res, --ao-temporal, --ao-halo-fix, --ao-iterations, --ao-multibounce,
/// and, with `tunables`, --ao-radius, --ao-thickness, --ao-falloff (from
/// render::renderParameters(); render and view add those with the other tunables).
void addSsaoOptions(CLI::App* cmd, SsaoOptions& o, bool tunables = true);

/// The parameters for `method`, with `defaultRadius` where --ao-radius is not given.
/// Throws UsageError for bad values; sample counts out of range are clamped with a warning.
render::SsaoParams ssaoParams(const SsaoOptions& o, render::SsaoMethod method, float defaultRadius,
                              const Logger& log);

/// 'builtin', a glTF 2.0 file, or any mesh assimp reads (then with a ground plane under it
/// when `ground`, and lit by nothing). Sets the camera (the file's, or framing the mesh)
/// for width × height) and `subject` (when given) to the bounds without the ground plane.
/// Throws IoError naming the file. `report` gets the files the scene was read from.
RenderScene loadSceneArgument(const std::string& scene, const LoadOptions& options,
                              const Logger& log, LoadReport* report = nullptr);

} // namespace chiaro::cli
