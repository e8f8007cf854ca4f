#include "ssao_options.h"

#include "chiaro/core/error.h"
#include "chiaro/render/render_parameters.h"
#include "chiaro/scene/scene_loader.h"
#include "cli_util.h"

#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>

namespace chiaro::cli {

std::string renderParameterHelp(const render::RenderParameter& p) {
    // The range is the option's check, which --help prints beside the type.
    std::vector<std::string> notes;
    if (!p.unit.empty()) notes.emplace_back(p.unit);
    if (!std::isnan(p.defaultValue)) notes.push_back(fmt::format("default {:g}", p.defaultValue));
    std::string h(p.help);
    if (!notes.empty()) h += " (" + fmt::format("{}", fmt::join(notes, "; ")) + ")";
    return h;
}

CLI::Validator renderParameterRange(const render::RenderParameter& p) {
    const double lo = p.min, hi = p.max;
    return CLI::Validator(
        [lo, hi](std::string& s) -> std::string {
            double v = 0;
            try {
                std::size_t used = 0;
                v = std::stod(s, &used);
                if (used != s.size()) return "must be a number (got '" + s + "')";
            } catch (const std::exception&) {
                return "must be a number (got '" + s + "')";
            }
            if (!(v >= lo && v <= hi))
                return fmt::format("must be within {:g}..{:g} (got {})", lo, hi, s);
            return "";
        },
        fmt::format("{:g}..{:g}", lo, hi));
}

std::optional<std::string> ssaoOption(const std::string& parameter) {
    if (parameter == "radius") return "--ao-radius";
    for (const render::RenderParameter& p : render::renderParameters())
        if (p.name == parameter) return std::string(p.option);
    if (parameter == "AO quality") return "--ao-quality";
    if (parameter == "AO noise") return "--ao-noise";
    return std::nullopt;
}

void addSsaoOptions(CLI::App* cmd, SsaoOptions& o, bool tunables) {
    cmd->add_option("--ao-quality", o.quality,
                    "Sample-count preset: low, medium, high, ultra (crytek/hemisphere points "
                    "8/16/32/64; hbao directions x steps 4x3/6x4/8x6/16x8; gtao slices x steps "
                    "1x4/2x4/2x6/4x10)")
        ->check(CLI::IsMember(enumNames<render::SsaoQuality>(render::kSsaoQualityNames)))
        ->capture_default_str();
    if (tunables) { // else the caller adds them with the other tunables
        auto add = [&](const char* name, auto& value) {
            const render::RenderParameter& p = render::renderParameter(name);
            cmd->add_option(std::string(p.option), value, renderParameterHelp(p))
                ->check(renderParameterRange(p));
        };
        add("AO radius", o.radius);
        add("GTAO thickness", o.thickness);
        add("GTAO falloff", o.falloff);
    }
    cmd->add_option("--ao-samples", o.samples,
                    "Override the preset: points (crytek, hemisphere), directions (hbao), "
                    "slices (gtao); 1..256");
    cmd->add_option("--ao-steps", o.steps, "Override the preset: steps (hbao, gtao); 1..64");
    cmd->add_option("--ao-noise", o.noise, "Per-pixel noise")
        ->check(CLI::IsMember(enumNames<render::SsaoNoise>(render::kSsaoNoiseNames)))
        ->capture_default_str();
    cmd->add_flag("--ao-no-blur", o.noBlur, "Turn the depth-aware bilateral blur off");
    cmd->add_flag("--ao-half-res", o.halfRes, "Estimate at half resolution, upsample depth-aware");
    cmd->add_flag("--ao-temporal", o.temporal, "Accumulate AO across the frames of a sequence");
    cmd->add_flag("--ao-halo-fix", o.haloFix,
                  "Crytek/hemisphere: clip occluder depths with a blurred depth (halo fix)");
    cmd->add_option("--ao-iterations", o.iterations,
                    "Converged still mode: average this many noise patterns (1..256)")
        ->capture_default_str();
    cmd->add_flag("--ao-multibounce", o.multiBounce, "GTAO's multi-bounce fit on the ambient term");
}

render::SsaoParams ssaoParams(const SsaoOptions& o, render::SsaoMethod method, float defaultRadius,
                              const Logger& log) {
    render::SsaoParams p;
    p.method = method;
    p.applyQuality(render::parseSsaoQuality(o.quality));
    p.radius = o.radius ? float(*o.radius) : defaultRadius;
    if (o.samples != 0)
        p.crytek.samples = p.hemisphere.samples = p.hbao.directions = p.gtao.slices = o.samples;
    if (o.steps != 0) p.hbao.steps = p.gtao.steps = o.steps;
    p.noise = render::parseSsaoNoise(o.noise);
    p.blur = !o.noBlur;
    p.halfResolution = o.halfRes;
    p.temporal = o.temporal;
    p.haloFix = o.haloFix;
    p.iterations = o.iterations;
    p.gtao.multiBounce = o.multiBounce;
    p.gtao.thickness = float(o.thickness);
    p.gtao.falloff = float(o.falloff);
    for (const std::string& w : p.clampCounts()) log.warn("{}", w);
    p.validate();
    return p;
}

RenderScene loadSceneArgument(const std::string& arg, const LoadOptions& options, const Logger& log,
                              LoadReport* reportOut) {
    LoadReport report;
    RenderScene scene = loadScene(arg, options, &report);
    for (const auto& w : report.warnings) log.warn("{}", w);
    if (arg != "builtin") log.info("{}: {}", arg, report.summary);
    if (reportOut) *reportOut = std::move(report);
    return scene;
}

} // namespace chiaro::cli
