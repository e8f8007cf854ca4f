#pragma once
// The renderer's tunables: the numbers of the passes' parameter blocks a user adjusts
// (bloom, eye adaptation, AO), each with its name, option, default, range, unit and help.
// `chiaro render`/`chiaro view` make their options from this list and the viewer makes
// its sliders (the help as tooltip) from it: one list, so they cannot disagree. A change of
// one of them needs no new frame graph (Renderer::setTunables).
#include "chiaro/render/renderer.h"

#include <span>
#include <string_view>

namespace chiaro::render {

struct RenderParameter {
    std::string_view name;   ///< as ParameterError names it: "bloom strength"
    std::string_view option; ///< the CLI's: "--bloom-strength"
    std::string_view pass;   ///< the pass whose block it sets: "bloom", "adaptation", "ao"
    double defaultValue;     ///< NaN: it depends on the scene (the AO radius)
    double min, max;
    std::string_view unit; ///< "" when none
    std::string_view help;
    bool logarithmic; ///< a slider over decades
    /// The value in `options`, or null when its pass is off there (no AO).
    float* (*field)(RenderOptions& options);
};

/// Every tunable, grouped by pass in frame order.
std::span<const RenderParameter> renderParameters();
/// The one named `name`; throws chiaro::Error for an unknown name.
const RenderParameter& renderParameter(std::string_view name);

} // namespace chiaro::render
