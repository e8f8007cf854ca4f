#include "ao_eval_command.h"

#include "chiaro/ao/raytraced.h"
#include "chiaro/core/error.h"
#include "chiaro/env/environment.h"
#include "chiaro/gpu/context.h"
#include "chiaro/io/image_io.h"
#include "chiaro/render/ao_eval.h"
#include "chiaro/render/vertex_ao_eval.h"
#include "chiaro/scene/scene_loader.h"
#include "cli_util.h"
#include "mesh_argument.h"
#include "ssao_options.h"

#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <sstream>
#include <unistd.h>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace chiaro::cli {

struct AoEvalCommand::Options {
    CLI::App* cmd = nullptr;
    std::string scene = "builtin", output, size = "640x360", timeSize = "1920x1080",
                maxDistance = "auto";
    std::string methods = "crytek,hemisphere,hbao,gtao,gtao+guardband,gtao+noblur,gtao+halfres,"
                          "gtao+ultra,gtao+converged,crytek+halofix,hbao+guardband";
    int views = 4, gtSamples = 256, guardBand = 64, edge = 32, tile = 320;
    std::string environment;
    double environmentNits = 0;
    bool inside = false, ground = false, progress = false, noTiming = false, images = false,
         allowExternalFiles = false, vertex = false;
    int samples = 64;                       ///< --vertex: rays per vertex of raytraced and prt
    int diskPasses = DiskAoParams{}.passes; ///< --vertex: the disks' passes
    int hemicubeRes = HemicubeParams{}.resolution; ///< --vertex: the hemicube's top face
    bool scaling = false;                          ///< --vertex: also the time-vs-vertices plot
    SsaoOptions ssao;
};

namespace {

// "gtao+guardband+noblur" → the variant: the base method with the options, then each
// suffix applied in order.
render::AoEvalVariant parseVariant(const std::string& name, const AoEvalCommand::Options& o,
                                   float radius, const Logger& log) {
    std::vector<std::string> parts;
    std::stringstream ss(name);
    for (std::string p; std::getline(ss, p, '+');) parts.push_back(p);
    if (parts.empty() || parts[0].empty())
        throw UsageError(fmt::format("--methods: empty method name in '{}'", name));
    const auto& perVertex = render::vertexAoMethodNames();
    if (std::find(perVertex.begin(), perVertex.end(), parts[0]) != perVertex.end())
        throw UsageError(fmt::format("--methods: {} is a per-vertex method: add --vertex (the "
                                     "screen-space methods are crytek, hemisphere, hbao, gtao)",
                                     parts[0]));
    render::AoEvalVariant v;
    v.name = name;
    if (parts[0] == "disks-pixel") { // object-space, per pixel: the reference's max distance
        if (parts.size() > 1)
            throw UsageError(fmt::format("--methods: disks-pixel takes no suffixes ('{}')", name));
        v.disksPixel = true;
        return v;
    }
    v.params = ssaoParams(o.ssao, render::parseSsaoMethod(parts[0]), radius, log);
    for (std::size_t i = 1; i < parts.size(); ++i) {
        const std::string& s = parts[i];
        if (s == "guardband")
            v.guardBand = o.guardBand;
        else if (s == "noblur")
            v.params.blur = false;
        else if (s == "halfres")
            v.params.halfResolution = true;
        else if (s == "converged")
            v.params.iterations = 16;
        else if (s == "halofix")
            v.params.haloFix = true;
        else if (s == "raw")
            v.params.crytek.normalise = false;
        else if (s == "ign")
            v.params.noise = render::SsaoNoise::InterleavedGradient;
        else if (s == "bluenoise")
            v.params.noise = render::SsaoNoise::BlueNoise;
        else if (s == "tile4x4")
            v.params.noise = render::SsaoNoise::Tile4x4;
        else if (s == "low" || s == "medium" || s == "high" || s == "ultra")
            v.params.applyQuality(render::parseSsaoQuality(s));
        else
            throw UsageError(fmt::format(
                "--methods: unknown suffix '+{}' in '{}' (guardband, noblur, halfres, converged, "
                "halofix, raw, ign, bluenoise, tile4x4, low, medium, high, ultra)",
                s, name));
    }
    return v;
}

std::string markdownTable(const render::AoEvalResult& r,
                          const std::vector<render::AoEvalVariant>& variants, const json& meta) {
    std::string md = fmt::format(
        "Scene `{}`, {} view(s) at {}, max distance R = {:.4g}, reference {} rays/pixel; "
        "GPU times at {} on {}.\n\n",
        meta["scene"].get<std::string>(), r.views.size(), meta["size"].get<std::string>(),
        meta["radius"].get<double>(), meta["gt_samples"].get<int>(),
        meta["time_size"].get<std::string>(), meta["gpu"].get<std::string>());
    std::string lighting;
    if (!r.lighting.empty()) {
        lighting = fmt::format(
            "\nDiffuse lighting by the environment `{}` (SH9 irradiance × AO, along the normal or "
            "the bent normal) against its shadowed irradiance, ray-traced: shadowed by "
            "everything (no max distance), and by what lies within R (the occlusion AO models). "
            "Relative RMSE and bias of the luminance.\n\n"
            "| lighting | rel. RMSE, all occluders | bias | rel. RMSE, within R | bias |\n"
            "|---|---:|---:|---:|---:|\n",
            meta["environment"].get<std::string>());
        for (const auto& l : r.lighting)
            lighting += fmt::format("| {} | {:.4f} | {:+.4f} | {:.4f} | {:+.4f} |\n", l.name,
                                    l.relativeRmse, l.bias, l.localRelativeRmse, l.localBias);
    }
    md += "| method | RMSE | bias | edge RMSE | interior RMSE | edge excess | noise | GPU ms |\n"
          "|---|---:|---:|---:|---:|---:|---:|---:|\n";
    for (std::size_t i = 0; i < variants.size(); ++i) {
        const auto& m = r.methods[i].metrics;
        md +=
            fmt::format("| {} | {:.4f} | {:+.4f} | {:.4f} | {:.4f} | {:.4f} | {:.4f} | {:.2f} |\n",
                        variants[i].name, m.rmse, m.bias, m.edgeRmse, m.interiorRmse, m.edgeExcess,
                        m.noise, r.methods[i].ms);
    }
    return md + lighting;
}

} // namespace

AoEvalCommand::AoEvalCommand(CLI::App& ao) : m(std::make_unique<Options>()) {
    Options& o = *m;
    o.cmd = ao.add_subcommand(
        "eval", "Screen-space AO (crytek, hemisphere, hbao, gtao) against ray-traced ground "
                "truth: RMSE, bias, edge RMSE, noise and GPU time per method, a contact sheet; "
                "with --vertex, the object-space methods per vertex of a mesh");
    o.cmd->add_option("SCENE", o.scene, "'builtin', a glTF 2.0 file, or any mesh (see --ground)")
        ->capture_default_str();
    o.cmd
        ->add_option("-o,--output", o.output,
                     "Folder for sheet.png, results.md and results.json (created)")
        ->required();
    o.cmd->add_option("--views", o.views, "Number of views (1..64)")->capture_default_str();
    o.cmd
        ->add_option("--methods", o.methods,
                     "Comma-separated methods, each crytek|hemisphere|hbao|gtao with optional "
                     "suffixes +guardband +noblur +halfres +converged +halofix +raw +ign "
                     "+bluenoise +tile4x4 +low +medium +high +ultra")
        ->capture_default_str();
    o.cmd
        ->add_option("--max-distance", o.maxDistance,
                     "AO radius R (the methods' and the reference's max distance), scene units; "
                     "'auto': the renderer's default (glTF and builtin, in metres: min(0.5, "
                     "local); other formats: local); 'local': 10% of the bounding radius")
        ->capture_default_str();
    o.cmd->add_option("--size", o.size, "Image size WxH")->capture_default_str();
    o.cmd->add_option("--environment", o.environment,
                      "Also score each method's diffuse lighting by this HDR environment (SH9 × "
                      "AO, along the normal or GTAO's bent normal) against its shadowed "
                      "irradiance ray-traced with no max distance: relative RMSE in results.md");
    o.cmd->add_option("--environment-nits-per-unit", o.environmentNits,
                      "cd/m² per environment unit (default: the EXR's whiteLuminance, else 179)");
    o.cmd->add_option("--gt-samples", o.gtSamples, "Reference rays per pixel (1..65536)")
        ->capture_default_str();
    o.cmd->add_option("--time-size", o.timeSize, "Size WxH at which GPU times are measured")
        ->capture_default_str();
    o.cmd->add_flag("--no-timing", o.noTiming, "Skip the GPU timing runs");
    o.cmd->add_option("--guard-band", o.guardBand, "Pixels per side for +guardband (1..512)")
        ->capture_default_str();
    o.cmd->add_option("--edge", o.edge, "Width of the edge region of edge RMSE, pixels")
        ->capture_default_str();
    o.cmd->add_option("--tile", o.tile, "Width of one picture in sheet.png, pixels (32..1024)")
        ->capture_default_str();
    o.cmd->add_flag("--inside", o.inside, "Views from inside the bounds (interiors: Sponza)");
    o.cmd->add_flag("--ground", o.ground, "Put a ground plane under the scene (a lone mesh)");
    addAllowExternalFiles(o.cmd, o.allowExternalFiles);
    o.cmd->add_flag("--images", o.images,
                    "Also write every view's AO images (viewK_reference.png, viewK_METHOD.png)");
    o.cmd->add_flag("--progress", o.progress, "Show progress even when stderr is not a terminal");
    o.cmd->add_flag(
        "--vertex", o.vertex,
        "Object-space AO per vertex of a mesh instead: methods raytraced, disks (brute force), "
        "disks-hier (the tree), disks-tri (the tree with triangle leaves), disks-gpu (brute "
        "force on the GPU), disks-gpu-hier (the tree walked on the GPU), hemicube, prt "
        "against the ray-traced oracle "
        "(--gt-samples, default "
        "1024 here; no max distance). Default --methods here: raytraced, disks, disks-hier, "
        "prt (hemicube draws the mesh 5 times per vertex: minutes for 10k vertices on "
        "llvmpipe; disks-gpu is slow there too)");
    o.cmd->add_option("--samples", o.samples, "--vertex: rays per vertex of raytraced and prt")
        ->capture_default_str();
    o.cmd->add_flag("--scaling", o.scaling,
                    "--vertex: also time each method on tori of 1k to 351k vertices (a method "
                    "stops where it would pass 20 s) and plot time against vertices "
                    "(scaling.png, log-log)");
    o.cmd->add_option("--disk-passes", o.diskPasses, "--vertex: passes of the disk AO (1..8)")
        ->capture_default_str();
    o.cmd
        ->add_option("--hemicube-resolution", o.hemicubeRes,
                     "--vertex: the hemicube's top face, texels (a power of two, 16..512)")
        ->capture_default_str();
    addSsaoOptions(o.cmd, o.ssao);
    o.cmd->footer("\nExamples:\n  chiaro ao eval builtin -o out/ao-eval --views 4\n"
                  "  chiaro ao eval sponza.glb --inside -o eval-sponza\n"
                  "  chiaro ao eval bunny.obj --ground --methods gtao,gtao+ultra -o eval-bunny\n"
                  "  chiaro ao eval --vertex bunny.ply -o eval-bunny-vertex   # object-space AO");
}

AoEvalCommand::~AoEvalCommand() = default;

std::string AoEvalCommand::option(const std::string& parameter) const {
    if (m->vertex && parameter == "resolution") return "--hemicube-resolution";
    if (m->vertex && parameter == "passes") return "--disk-passes";
    if (m->vertex && parameter == "samples") return "--samples";
    if (parameter == "reference samples" || parameter == "samples") return "--gt-samples";
    if (parameter == "radius") return "--max-distance"; // the methods' and the reference's
    if (const auto ao = ssaoOption(parameter)) return *ao;
    return optionFor(parameter);
}

bool AoEvalCommand::selected() const {
    return bool(*m->cmd);
}

namespace {

/// `ao eval --vertex MESH -o DIR`: the object-space methods per vertex (render/vertex_ao_eval.h).
int runVertex(const AoEvalCommand::Options& o, const CLI::App& cmd, const Logger& log, bool quiet) {
    // The screen-space evaluation's options mean nothing here: refused, not ignored.
    for (const char* other : {"--max-distance", "--environment", "--views", "--ground", "--inside",
                              "--time-size", "--size", "--guard-band", "--edge", "--images"})
        if (cmd.count(other) > 0)
            throw UsageError(
                fmt::format("{} is for the screen-space evaluation, not --vertex", other));
    render::VertexAoEvalParams p;
    if (cmd.count("--methods")) {
        p.methods.clear();
        std::stringstream ss(o.methods);
        for (std::string name; std::getline(ss, name, ',');) p.methods.push_back(name);
    }
    p.samples = o.samples;
    if (o.diskPasses < 1 || o.diskPasses > 8)
        throw UsageError(fmt::format("--disk-passes must be within 1..8 (got {})", o.diskPasses));
    p.disks.passes = o.diskPasses;
    p.hemicube.resolution = o.hemicubeRes;
    if (cmd.count("--gt-samples")) p.referenceSamples = o.gtSamples;
    p.validate();
    const auto [w, h] = parseSize("--size", o.size);
    if (o.tile < 32 || o.tile > 1024) throw UsageError("--tile must be within 32..1024");
    const fs::path dir = o.output;
    if (fs::exists(dir) && !fs::is_directory(dir))
        throw UsageError(fmt::format("{}: exists and is not a folder", dir.string()));
    TemporaryFolder folder(dir); // removed again if nothing is written
    OutputSet outputs({fs::path(o.scene)}, false);
    std::vector<fs::path> temp;
    for (const char* name : {"results.json", "results.md", "sheet.png"})
        temp.push_back(outputs.add(dir / name));
    if (o.scaling) temp.push_back(outputs.add(dir / "scaling.png"));
    ImportOptions io;
    io.allowExternalFiles = o.allowExternalFiles;
    // The default SCENE, the built-in scene, is the demo mesh here.
    const std::string meshName = o.scene == "builtin" ? "builtin:demo" : o.scene;
    const Mesh mesh = loadMeshArgument(meshName, io, log, outputs);
    ProgressBar bar("ao eval", 0,
                    quiet ? ProgressMode::Never
                          : (o.progress ? ProgressMode::Always : ProgressMode::Auto));
    gpu::EglContext context(gpu::ContextOptions{gpu::Platform::Auto, false}); // the hemicube's
    const render::VertexAoEvaluation e = render::evaluateVertexAo(mesh, p, &bar);
    bar.finish();
    const Camera camera = frameBounds(mesh.bounds(), o.tile, std::max(1, o.tile * h / w), 40.0f);
    const Image sheet = render::vertexAoSheet(mesh, e, camera);
    context.check("vertex AO sheet");
    std::vector<render::ScalingSeries> scaling;
    if (o.scaling) {
        ProgressBar sbar("ao eval --scaling", 0,
                         quiet ? ProgressMode::Never
                               : (o.progress ? ProgressMode::Always : ProgressMode::Auto));
        scaling = render::measureScaling(p.methods, {64, 128, 256, 512, 1024}, p, 20.0, &sbar);
        sbar.finish();
        context.check("vertex AO scaling");
    }

    std::string md = fmt::format(
        "ao eval --vertex {}: {} vertices, oracle {} rays per vertex ({:.2f} s), no max "
        "distance; bias = mean (method − oracle): positive is too open, negative too dark\n\n"
        "| method | RMSE | bias | max | seconds |\n|---|---|---|---|---|\n",
        meshName, e.vertices, p.referenceSamples, e.referenceSeconds);
    json methods = json::object();
    for (const auto& m : e.methods) {
        md += fmt::format("| {} | {:.4f} | {:+.4f} | {:.3f} | {:.3f} |\n", m.name, m.rmse, m.bias,
                          m.maxError, m.seconds);
        methods[m.name] = {
            {"rmse", m.rmse}, {"bias", m.bias}, {"max_error", m.maxError}, {"seconds", m.seconds}};
    }
    json scalingJson = json::object();
    for (const auto& series : scaling) {
        json pts = json::array();
        for (const auto& pt : series.points)
            pts.push_back({{"vertices", pt.vertices}, {"seconds", pt.seconds}});
        scalingJson[series.name] = pts;
    }
    const json results = {{"mesh", meshName},
                          {"scaling", scalingJson},
                          {"vertices", e.vertices},
                          {"samples", p.samples},
                          {"gt_samples", p.referenceSamples},
                          {"reference_seconds", e.referenceSeconds},
                          {"disk_passes", p.disks.passes},
                          {"epsilon", p.hierarchy.epsilon},
                          {"hemicube_resolution", p.hemicube.resolution},
                          {"gpu", context.info().renderer},
                          {"methods", methods}};
    outputs.write(temp[0], [&](const fs::path& f) { writeText(f, results.dump(2) + "\n"); });
    outputs.write(temp[1], [&](const fs::path& f) { writeText(f, md); });
    outputs.write(temp[2], [&](const fs::path& f) { writeImage(f, sheet); });
    if (o.scaling)
        outputs.write(temp[3],
                      [&](const fs::path& f) { writeImage(f, render::scalingPlot(scaling)); });
    outputs.commit();
    folder.keep();
    if (!quiet) std::fputs(md.c_str(), stdout);
    log.info("wrote {}, results.md, results.json{}", (dir / "sheet.png").string(),
             o.scaling ? ", scaling.png" : "");
    return 0;
}

} // namespace

int AoEvalCommand::run(const Logger& log, bool quiet) const {
    const Options& o = *m;
    if (o.vertex) return runVertex(o, *o.cmd, log, quiet);
    const auto [w, h] = parseSize("--size", o.size);
    std::pair<int, int> ts{0, 0};
    if (!o.noTiming) ts = parseSize("--time-size", o.timeSize);
    if (o.ssao.radius)
        throw UsageError("--ao-radius: ao eval gives the methods and the reference one radius, "
                         "--max-distance");
    if (o.tile < 32 || o.tile > 1024) throw UsageError("--tile must be within 32..1024");
    // --guard-band is the width the +guardband methods get: 0 would be no guard band.
    if (o.guardBand < 1 || o.guardBand > 512)
        throw UsageError("--guard-band must be within 1..512");
    render::AoEvalSettings s;
    s.width = w;
    s.height = h;
    s.radius = 1.0f; // a stand-in until the scene gives the default; checked again below
    s.referenceSamples = o.gtSamples;
    s.edge = o.edge;
    s.timeWidth = ts.first;
    s.timeHeight = ts.second;
    s.views = o.views;
    s.validate(); // every option before the scene is read
    if (!o.environment.empty()) {
        env::EnvironmentOptions eo;
        if (o.cmd->count("--environment-nits-per-unit")) eo.nitsPerUnit = o.environmentNits;
        env::EnvironmentReport er;
        s.environment = std::make_shared<Image>(env::loadEnvironment(o.environment, eo, &er));
        log.info("{}: {}x{}, {} cd/m² per unit ({})", o.environment, er.fileWidth, er.fileHeight,
                 er.nitsPerUnit, er.nitsSource);
    }
    const fs::path dir = o.output;
    if (fs::exists(dir) && !fs::is_directory(dir))
        throw UsageError(fmt::format("{}: exists and is not a folder", dir.string()));
    if (!isGeneratedScene(o.scene) && !fs::exists(o.scene)) throw IoError(o.scene, "no such file");
    const bool createDir = !fs::exists(dir);
    { // the folder's own folder must take it, checked before the work
        const fs::path parent = dir.has_parent_path() ? dir.parent_path() : fs::path(".");
        if (createDir && (!fs::is_directory(parent) || ::access(parent.c_str(), W_OK) != 0))
            throw IoError(dir.string(), "cannot create the output folder here");
    }

    LoadOptions lo;
    lo.width = w;
    lo.height = h;
    lo.ground = o.ground;
    lo.allowExternalFiles = o.allowExternalFiles;
    LoadReport loaded;
    const RenderScene scene = loadSceneArgument(o.scene, lo, log, &loaded);
    const Bounds subject = loaded.subject;
    float radius = defaultAoRadius(subject, scene.unitsAreMetres);
    if (o.maxDistance == "local")
        radius = localAoDistance(subject);
    else if (o.maxDistance != "auto")
        radius = float(parseNumber("--max-distance", o.maxDistance));
    std::vector<render::AoEvalVariant> variants;
    std::stringstream ss(o.methods);
    for (std::string name; std::getline(ss, name, ',');)
        variants.push_back(parseVariant(name, o, radius, log));
    if (variants.empty()) throw UsageError("--methods: no methods");

    const std::vector<Camera> views = render::aoEvalViews(scene, o.views, w, h, o.inside, subject);
    s.radius = radius;
    s.validate(); // the radius; evaluateAo checks again, here it fails before the GPU starts
    for (const auto& v : variants) v.validate();
    gpu::EglContext context(gpu::ContextOptions{gpu::Platform::Auto, false});
    log.info("GPU: {} ({}); scene {}: {} object(s), R = {:.4g}", context.info().renderer,
             context.info().version, scene.name, scene.objects.size(), radius);
    ProgressBar bar("ao eval", std::uint64_t(views.size() + variants.size()),
                    quiet ? ProgressMode::Never
                          : (o.progress ? ProgressMode::Always : ProgressMode::Auto));
    const render::AoEvalResult r = render::evaluateAo(scene, views, variants, s, &bar);
    for (const std::string& w : r.warnings) log.warn("{}: {}", o.scene, w);
    bar.finish();
    context.check("AO evaluation");

    fs::create_directories(dir);
    // All the files or none; a folder made for them goes too when they do.
    struct RemoveIfEmpty {
        fs::path dir;
        bool armed;
        ~RemoveIfEmpty() {
            std::error_code ec;
            if (armed) fs::remove(dir, ec); // only an empty folder is removed
        }
    } madeDir{dir, createDir};
    OutputSet outputs({}, false);
    outputs.addInputs(loaded.files);
    if (!o.environment.empty()) outputs.addInputs({fs::path(o.environment)});
    auto writeTo = [&](const std::string& name, auto&& writer) {
        outputs.write(outputs.add(dir / name), writer);
    };
    json meta = {{"scene", o.scene},
                 {"views", views.size()},
                 {"size", fmt::format("{}x{}", w, h)},
                 {"radius", radius},
                 {"reference_open_fraction", r.referenceOpenFraction},
                 {"gt_samples", o.gtSamples},
                 {"time_size", o.noTiming ? "none" : fmt::format("{}x{}", ts.first, ts.second)},
                 {"gpu", context.info().renderer},
                 {"environment", o.environment},
                 {"reference_seconds", r.referenceSeconds},
                 {"reference_mrays_per_s", r.referenceSeconds > 0
                                               ? double(r.referenceRays) / r.referenceSeconds * 1e-6
                                               : 0}};
    json methods = json::object();
    for (std::size_t i = 0; i < variants.size(); ++i) {
        const auto& v = variants[i];
        const auto& mr = r.methods[i];
        json passes = json::object();
        for (const auto& [name, ms] : mr.passMs) passes[name] = ms;
        const glsl::SsaoSettings st = render::shaderSettings(v.params);
        methods[v.name] = {{"rmse", mr.metrics.rmse},
                           {"bias", mr.metrics.bias},
                           {"edge_rmse", mr.metrics.edgeRmse},
                           {"interior_rmse", mr.metrics.interiorRmse},
                           {"edge_excess", mr.metrics.edgeExcess},
                           {"noise", mr.metrics.noise},
                           {"ms", mr.ms},
                           {"passes_ms", passes},
                           {"pixels", mr.metrics.pixels},
                           {"samples", st.samples},
                           {"steps", st.steps},
                           {"guard_band", v.guardBand},
                           {"blur", v.params.blur},
                           {"half_resolution", v.params.halfResolution},
                           {"iterations", v.params.iterations}};
    }
    json results = meta;
    results["methods"] = methods;
    if (!r.lighting.empty()) {
        json lighting = json::object();
        for (const auto& l : r.lighting)
            lighting[l.name] = {{"relative_rmse", l.relativeRmse},
                                {"bias", l.bias},
                                {"local_relative_rmse", l.localRelativeRmse},
                                {"local_bias", l.localBias}};
        results["environment_lighting"] = lighting;
    }
    writeTo("results.json", [&](const fs::path& p) { writeText(p, results.dump(2) + "\n"); });
    const std::string md = markdownTable(r, variants, meta);
    writeTo("results.md", [&](const fs::path& p) { writeText(p, md); });
    writeTo("sheet.png",
            [&](const fs::path& p) { writeImage(p, render::aoEvalSheet(r, variants, o.tile)); });
    if (o.images) { // every AO image as linear 16-bit PNG (1 = open)
        WriteOptions wo;
        wo.encode.transfer = Transfer::Linear;
        wo.encode.bits = 16;
        for (std::size_t k = 0; k < views.size(); ++k) {
            writeTo(fmt::format("view{}_reference.png", k),
                    [&](const fs::path& p) { writeImage(p, r.references[k], wo); });
            for (std::size_t i = 0; i < variants.size(); ++i)
                writeTo(fmt::format("view{}_{}.png", k, variants[i].name),
                        [&](const fs::path& p) { writeImage(p, r.methods[i].images[k], wo); });
        }
    }
    outputs.commit();
    madeDir.armed = false;
    if (!quiet) std::fputs(md.c_str(), stdout);
    log.info("wrote {}, results.md, results.json (reference: {:.1f} s, {:.2f} Mrays/s)",
             (dir / "sheet.png").string(), r.referenceSeconds,
             meta["reference_mrays_per_s"].get<double>());
    return 0;
}

} // namespace chiaro::cli
