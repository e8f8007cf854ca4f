#include "chiaro/render/render_parameters.h"

#include "chiaro/core/error.h"

#include <fmt/format.h>
#include <limits>

namespace chiaro::render {

namespace {

constexpr double kSceneDefault = std::numeric_limits<double>::quiet_NaN();

float* aoRadius(RenderOptions& o) {
    return o.ssao ? &o.ssao->radius : nullptr;
}
float* gtaoThickness(RenderOptions& o) {
    return o.ssao ? &o.ssao->gtao.thickness : nullptr;
}
float* gtaoFalloff(RenderOptions& o) {
    return o.ssao ? &o.ssao->gtao.falloff : nullptr;
}

// Defaults are the structs' own (checked by RenderParameters.DefaultsAreTheStructs).
const RenderParameter kParameters[] = {
    {"AO radius", "--ao-radius", "ao", kSceneDefault, 1e-4, 1e6, "scene units",
     "AO radius: occluders farther away do not count (default: glTF and builtin, in metres: "
     "0.5, or 10% of the scene's bounding radius when that is less; other formats, units "
     "unknown: 10% of the bounding radius)",
     true, aoRadius},
    {"GTAO thickness", "--ao-thickness", "ao", 0.0, 0.0, 1.0, "",
     "GTAO thin-occluder heuristic: horizon relaxation 0 (off) .. 1", false, gtaoThickness},
    {"GTAO falloff", "--ao-falloff", "ao", 0.1, 1e-3, 1.0, "of the radius",
     "GTAO distance falloff width, a fraction of the radius", false, gtaoFalloff},
    {"adaptation light time", "--adaptation-light-time", "adaptation", 0.4, 0.01, 60.0, "s",
     "Eye adaptation towards brighter: time constant tau of the exponential (photopic "
     "adaptation takes a fraction of a second)",
     true, [](RenderOptions& o) { return &o.adaptationParams.tauLight; }},
    {"adaptation dark time", "--adaptation-dark-time", "adaptation", 4.0, 0.01, 120.0, "s",
     "Eye adaptation towards darker: time constant tau (dark adaptation takes seconds to "
     "minutes; engines use 1-5 s)",
     true, [](RenderOptions& o) { return &o.adaptationParams.tauDark; }},
    {"key", "--key", "adaptation", 0.18, 0.01, 1.0, "",
     "Middle grey: the scaled value the adapted luminance maps to before the curve "
     "(Reinhard's key a)",
     false, [](RenderOptions& o) { return &o.adaptationParams.key; }},
    {"bloom strength", "--bloom-strength", "bloom", 0.04, 0.0, 1.0, "",
     "Fraction of the energy above the threshold that bloom spreads", false,
     [](RenderOptions& o) { return &o.bloomParams.strength; }},
    {"bloom threshold", "--bloom-threshold", "bloom", 4.0, 0.0, 64.0, "x adapted luminance",
     "Where bloom starts, in multiples of the eye's adapted luminance", false,
     [](RenderOptions& o) { return &o.bloomParams.threshold; }},
    {"bloom knee", "--bloom-knee", "bloom", 0.5, 0.0, 1.0, "of the threshold",
     "Soft knee below the threshold, a fraction of it", false,
     [](RenderOptions& o) { return &o.bloomParams.knee; }},
};

} // namespace

std::span<const RenderParameter> renderParameters() {
    return kParameters;
}

const RenderParameter& renderParameter(std::string_view name) {
    for (const RenderParameter& p : kParameters)
        if (p.name == name) return p;
    throw Error(fmt::format("no render parameter named '{}'", name));
}

} // namespace chiaro::render
