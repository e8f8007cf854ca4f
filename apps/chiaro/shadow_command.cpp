#include "shadow_command.h"

#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/io/image_io.h"
#include "chiaro/io/output_set.h"
#include "chiaro/render/ao_eval.h"
#include "chiaro/render/shadow_eval.h"
#include "chiaro/scene/scene_loader.h"
#include "cli_util.h"
#include "render_setup.h"
#include "ssao_options.h"

#include <filesystem>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace chiaro::cli {

struct ShadowCommand::Options {
    CLI::App* shadow = nullptr;
    CLI::App* eval = nullptr;
    std::string scene = "builtin", output, size = "640x360", timeSize = "1920x1080";
    int views = 2, tile = 320;
    bool inside = false, ground = false, noTiming = false, allowExternalFiles = false;
    render::ShadowEvalSettings settings;
};

namespace {

// A scene without lights gets one of each type around its bounds: the sun from above and to
// the side, a spot over one corner aimed at the centre, a point light over the other.
void addTestLights(RenderScene& scene, const Bounds& b) {
    const glm::vec3 c = b.centre(), e = b.hi - b.lo;
    const float size = std::max({e.x, e.y, e.z, 1e-3f});
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = glm::normalize(glm::vec3(0.5f, -1.0f, 0.35f));
    sun.intensity = 50000;
    scene.lights.push_back(sun);
    Light spot;
    spot.type = Light::Type::Spot;
    spot.position = c + glm::vec3(0.9f, 1.2f, 0.7f) * size;
    spot.direction = glm::normalize(c - spot.position);
    spot.outerConeDegrees = 40;
    spot.innerConeDegrees = 30;
    spot.intensity = 200 * size * size;
    scene.lights.push_back(spot);
    Light point;
    point.position = c + glm::vec3(-0.6f, 0.9f, -0.5f) * size;
    point.intensity = 100 * size * size;
    scene.lights.push_back(point);
}

} // namespace

ShadowCommand::ShadowCommand(CLI::App& app) : m(std::make_unique<Options>()) {
    Options& o = *m;
    o.shadow = app.add_subcommand("shadow", "Shadows: the shadow mask against ray tracing");
    o.shadow->require_subcommand(1);
    o.eval = o.shadow->add_subcommand(
        "eval", "Every shadowed light's shadow mask (the renderer's maps, filter and contact "
                "shadows) against Embree's visibility from the same light, per pixel; writes "
                "results.json and sheet.png (the frame and each light's mismatch map) to a folder");
    CLI::App* c = o.eval;
    c->add_option("SCENE", o.scene,
                  "builtin (the room: sun, lamps, desk lamp), a glTF or a mesh; a scene without "
                  "lights gets a sun, a spot and a point light around it")
        ->capture_default_str();
    c->add_option("-o,--output", o.output, "Output folder")->required();
    c->add_option("--size", o.size, "Image size WxH of the compared views")->capture_default_str();
    c->add_option("--views", o.views, "Views (1..64): the scene's camera path, or around it")
        ->capture_default_str();
    c->add_flag("--inside", o.inside, "Views from inside the bounds (an interior)");
    c->add_flag("--ground", o.ground, "Put a ground plane under a mesh");
    c->add_option("--penumbra-band", o.settings.penumbraBand,
                  "Pixels left out around the ray-traced shadow's edges, where the filter's "
                  "penumbra belongs (0..64)")
        ->capture_default_str();
    c->add_option("--time-size", o.timeSize, "Size WxH at which the passes' GPU time is measured")
        ->capture_default_str();
    c->add_flag("--no-timing", o.noTiming, "Do not measure the GPU time");
    c->add_option("--tile", o.tile, "Width of each picture in the sheet (32..1024)")
        ->capture_default_str();
    addShadowOptions(c, o.settings.shadows, nullptr);
    addAllowExternalFiles(c, o.allowExternalFiles);
    c->footer("\nExamples:\n  chiaro shadow eval builtin -o out/shadows\n"
              "  chiaro shadow eval bunny.ply --ground -o eval --shadow-filter pcss\n");
}

ShadowCommand::~ShadowCommand() = default;

bool ShadowCommand::selected() const {
    return m->shadow->parsed();
}

std::string ShadowCommand::option(const std::string& parameter) const {
    if (parameter == "size") return "--size";
    if (parameter == "time size") return "--time-size";
    return renderSetupOption(parameter);
}

int ShadowCommand::run(const Logger& log, bool quiet) const {
    const Options& o = *m;
    render::ShadowEvalSettings s = o.settings;
    std::tie(s.width, s.height) = parseSize("--size", o.size);
    if (o.noTiming)
        s.timeWidth = s.timeHeight = 0;
    else
        std::tie(s.timeWidth, s.timeHeight) = parseSize("--time-size", o.timeSize);
    s.views = o.views;
    if (o.tile < 32 || o.tile > 1024) throw UsageError("--tile must be within 32..1024");
    s.validate();
    if (!isGeneratedScene(o.scene) && !fs::exists(o.scene)) throw IoError(o.scene, "no such file");
    // The folder and both outputs before any work; a failed run leaves neither behind.
    const fs::path dir = o.output;
    TemporaryFolder folder(dir);
    OutputSet outputs({}, false);
    const fs::path resultsTemp = outputs.add(dir / "results.json");
    const fs::path sheetTemp = outputs.add(dir / "sheet.png");
    LoadOptions lo;
    lo.width = s.width;
    lo.height = s.height;
    lo.ground = o.ground;
    lo.allowExternalFiles = o.allowExternalFiles;
    LoadReport loaded;
    RenderScene scene = loadSceneArgument(o.scene, lo, log, &loaded);
    if (scene.lights.empty()) {
        addTestLights(scene, loaded.subject);
        log.info("{}: no lights; added a sun, a spot and a point light", o.scene);
    }
    const std::vector<Camera> views =
        render::aoEvalViews(scene, s.views, s.width, s.height, o.inside, loaded.subject);
    gpu::EglContext context(gpu::ContextOptions{gpu::Platform::Auto, false});
    log.info("GPU: {} ({}); scene {}: {} object(s), {} light(s)", context.info().renderer,
             context.info().version, scene.name, scene.objects.size(), scene.lights.size());
    ProgressBar bar("shadow eval", std::uint64_t(views.size()),
                    quiet ? ProgressMode::Never : ProgressMode::Auto);
    const render::ShadowEvalResult r = render::evaluateShadows(scene, views, s, &bar);
    bar.finish();
    context.check("shadow evaluation");
    for (const std::string& w : r.warnings) log.warn("{}: {}", o.scene, w);

    json perType = json::object();
    json perLight = json::array();
    for (const char* type : {"directional", "spot", "point"}) {
        std::size_t pixels = 0, bad = 0, leaks = 0, falseShadow = 0, count = 0;
        for (const auto& l : r.lights)
            if (l.type == type) {
                pixels += l.pixels;
                bad += l.leaks + l.falseShadow;
                leaks += l.leaks;
                falseShadow += l.falseShadow;
                ++count;
            }
        if (count)
            perType[type] = {{"mismatch", pixels ? double(bad) / double(pixels) : 0.0},
                             {"leaks", leaks},
                             {"false_shadow", falseShadow},
                             {"pixels", pixels},
                             {"lights", count},
                             {"penumbra_band_px", s.penumbraBand}};
    }
    for (const auto& l : r.lights)
        perLight.push_back({{"light", l.light},
                            {"type", l.type},
                            {"mismatch", l.mismatch()},
                            {"leaks", l.leaks},
                            {"false_shadow", l.falseShadow},
                            {"pixels", l.pixels},
                            {"band_pixels", l.bandPixels}});
    json results = {{"scene", o.scene},
                    {"views", views.size()},
                    {"size", fmt::format("{}x{}", s.width, s.height)},
                    {"gpu", context.info().renderer},
                    {"filter", std::string(enumName<render::ShadowFilter>(
                                   render::kShadowFilterNames, s.shadows.filter))},
                    {"atlas", s.shadows.atlasSize},
                    {"contact_shadows_m", s.shadows.contactLength},
                    {"lights", perType},
                    {"per_light", perLight},
                    {"warnings", r.warnings}};
    if (s.timeWidth > 0)
        results["gpu_ms"] = {{"size", fmt::format("{}x{}", s.timeWidth, s.timeHeight)},
                             {"shadow_all_maps", r.allMapsMs},
                             {"shadow_cascades", r.cascadesMs},
                             {"shadow_mask", r.maskMs},
                             {"frame", r.frameMs}};

    outputs.addInputs(loaded.files);
    outputs.write(resultsTemp, [&](const fs::path& p) { writeText(p, results.dump(2) + "\n"); });
    outputs.write(sheetTemp,
                  [&](const fs::path& p) { writeImage(p, render::shadowEvalSheet(r, o.tile)); });
    outputs.commit();
    folder.keep();
    if (!quiet) {
        for (const auto& [type, v] : perType.items())
            std::printf("%-12s mismatch %.3f%% (%zu leaks, %zu false shadow of %zu pixels)\n",
                        type.c_str(), 100 * v["mismatch"].get<double>(),
                        v["leaks"].get<std::size_t>(), v["false_shadow"].get<std::size_t>(),
                        v["pixels"].get<std::size_t>());
        if (s.timeWidth > 0)
            std::printf("GPU at %dx%d: all maps %.1f ms, cascades %.1f ms, mask %.1f ms, frame "
                        "%.1f ms\n",
                        s.timeWidth, s.timeHeight, r.allMapsMs, r.cascadesMs, r.maskMs, r.frameMs);
    }
    log.info("wrote {} and results.json", (dir / "sheet.png").string());
    return 0;
}

} // namespace chiaro::cli
