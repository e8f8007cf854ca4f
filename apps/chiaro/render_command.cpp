#include "render_command.h"

#include "chiaro/ao/raytraced.h"
#include "chiaro/core/error.h"
#include "chiaro/core/progress.h"
#include "chiaro/env/environment.h"
#include "chiaro/env/sky.h"
#include "chiaro/gpu/context.h"
#include "chiaro/io/image_io.h"
#include "chiaro/render/pipeline_views.h"
#include "chiaro/render/renderer.h"
#include "chiaro/scene/camera_path.h"
#include "chiaro/scene/gltf_import.h"
#include "chiaro/scene/mesh_import.h"
#include "chiaro/scene/scene_loader.h"
#include "cli_util.h"
#include "render_setup.h"

#include <cmath>
#include <fmt/format.h>
#include <fstream>
#include <glm/trigonometric.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <tuple>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace chiaro::cli {

struct RenderCommand::Options {
    CLI::App* cmd = nullptr;
    RenderSetupOptions setup;
    std::string output, hdrOut, statsJson, graph;
    int frames = 1;
    double fps = 30;
    bool profile = false, progress = false, force = false;
    float sunElevationEnd = 0;
    std::string aoOut, dump, dumpSheet;
};

RenderCommand::RenderCommand(CLI::App& app) : m(std::make_unique<Options>()) {
    Options& o = *m;
    o.cmd = app.add_subcommand(
        "render", "Render a scene on the GPU (headless OpenGL 4.5): deferred shading in cd/m², "
                  "auto exposure with eye adaptation, tone mapping");
    addRenderSetupOptions(o.cmd, o.setup);
    o.cmd->add_option("--sun-elevation-end", o.sunElevationEnd,
                      "--sky with --frames: a time of day, the sun rising or setting from "
                      "--sun-elevation to this elevation over the sequence (the sky, its "
                      "prefiltered cube and the shadow map follow every frame)");
    o.cmd
        ->add_option("-o,--output", o.output,
                     "Display image (.png); sequences get _0000 … suffixes")
        ->required();
    o.cmd->add_option("--hdr-out", o.hdrOut, "Also write the last frame's HDR (cd/m², .exr)");
    o.cmd->add_option("--frames", o.frames, "Frames along the scene's camera path (1..10000)")
        ->capture_default_str();
    o.cmd->add_option("--fps", o.fps, "Frames per second of a sequence (adaptation time)")
        ->capture_default_str();
    o.cmd->add_option("--ao-out", o.aoOut, "Also write the last frame's AO buffer (grey .png)");
    o.cmd->add_flag("--profile", o.profile, "Print the GPU time of every pass");
    o.cmd->add_option("--graph", o.graph,
                      "Write the frame graph (passes, resources, formats, sizes) as a diagram: "
                      ".dot (Graphviz text), .png or .svg (drawn by Graphviz's dot)");
    o.cmd->add_option("--stats-json", o.statsJson,
                      "Write exposure, luminance and pass times as JSON");
    o.cmd->add_option("--dump", o.dump,
                      "Write every stage of the last frame into this folder, as EXR (values) and "
                      "labelled PNG (HDRPipeline): scene luminance in false colour with an EV "
                      "legend, the HDR frame, each shadowed light's shadow mask, the glare's "
                      "bright pass, star and ghosts, each bloom "
                      "level, the histogram with the tone curve, the adaptation over time, the "
                      "display frame");
    o.cmd->add_option("--dump-sheet", o.dumpSheet, "The same stages on one contact sheet (.png)");
    o.cmd->add_flag("--progress", o.progress, "Show progress even when stderr is not a terminal");
    o.cmd->add_flag("--force", o.force, "Overwrite outputs named like inputs");
    o.cmd->footer("\nExamples:\n  chiaro render -o room.png --size 1920x1080 --profile\n"
                  "  chiaro render -o walk.png --frames 120 --fps 30 --hdr-out last.exr   # eye "
                  "adaptation, dim room to sunlit yard\n"
                  "Units: lights in candela / lux, the HDR frame in cd/m².");
}

RenderCommand::~RenderCommand() = default;

std::string RenderCommand::option(const std::string& parameter) const {
    return renderSetupOption(parameter);
}

bool RenderCommand::selected() const {
    return bool(*m->cmd);
}

int RenderCommand::run(const Logger& log, bool quiet) const {
    const Options& o = *m;
    const RenderSetupOptions& so = o.setup;
    render::RenderOptions ro = checkRenderSetup(so);
    WriteOptions displayWrite; // marks an HDR display's PNG with its cICP chunk
    displayWrite.encode.transfer = ro.display.transfer;
    displayWrite.encode.peakNits = ro.display.peakNits;
    displayWrite.encode.bits = ro.display.hdr() ? 16 : 8;
    if (so.ao == "none" && !o.aoOut.empty()) throw UsageError("--ao-out needs --ao METHOD");
    if (!o.aoOut.empty() && extensionOf(o.aoOut) != ".png")
        throw UsageError(fmt::format("{}: --ao-out must be .png", o.aoOut));
    if (o.frames < 1 || o.frames > 10000) throw UsageError("--frames must be within 1..10000");
    if (!(o.fps > 0 && o.fps <= 1000)) throw UsageError("--fps must be within (0, 1000]");
    if (extensionOf(o.output) != ".png")
        throw UsageError(fmt::format("{}: the display image must be .png", o.output));
    if (!o.hdrOut.empty() && extensionOf(o.hdrOut) != ".exr")
        throw UsageError(fmt::format("{}: --hdr-out must be .exr", o.hdrOut));
    const bool timeOfDay = o.cmd->count("--sun-elevation-end") > 0;
    if (timeOfDay && so.sky != "preetham")
        throw UsageError(
            "--sun-elevation-end moves the sun of --sky preetham: give --sky preetham");
    if (timeOfDay && o.frames < 2)
        throw UsageError("--sun-elevation-end moves the sun over a sequence: give --frames N");
    if (timeOfDay && !(o.sunElevationEnd >= 0 && o.sunElevationEnd <= 90))
        throw UsageError("--sun-elevation-end must be within 0..90 degrees");
    const std::vector<fs::path> inputs = renderSetupInputs(so, so.scene);
    // Every output is declared (and checked) now; all are put in place together at the end,
    // or none: a failed frame or a failed --stats-json leaves nothing of this run behind.
    // Declared before the outputs, so destroyed after them: their temporaries are gone by
    // the time a failed run removes the folder it made.
    std::optional<TemporaryFolder> dumpFolder;
    OutputSet outputs(inputs, o.force);
    std::vector<fs::path> frameFiles;
    for (int f = 0; f < o.frames; ++f)
        frameFiles.push_back(outputs.add(frameFileName(o.output, f, o.frames)));
    const fs::path hdrFile = o.hdrOut.empty() ? fs::path() : outputs.add(o.hdrOut);
    const fs::path aoFile = o.aoOut.empty() ? fs::path() : outputs.add(o.aoOut);
    const fs::path statsFile = o.statsJson.empty() ? fs::path() : outputs.add(o.statsJson);
    fs::path graphFile;
    if (!o.graph.empty()) {
        const std::string ext = extensionOf(o.graph);
        if (ext != ".dot" && ext != ".png" && ext != ".svg")
            throw UsageError(fmt::format("{}: --graph must be .dot, .png or .svg", o.graph));
        if (ext != ".dot" && !haveExecutable("dot"))
            throw IoError(o.graph, "drawing the graph needs Graphviz's dot (apt install graphviz); "
                                   "write .dot instead");
        graphFile = outputs.add(o.graph);
    }

    if (!o.dumpSheet.empty() && extensionOf(o.dumpSheet) != ".png")
        throw UsageError(fmt::format("{}: --dump-sheet must be .png", o.dumpSheet));
    const fs::path sheetFile = o.dumpSheet.empty() ? fs::path() : outputs.add(o.dumpSheet);
    // The dump folder is made now (and removed again if this run fails before filling it).
    if (!o.dump.empty()) dumpFolder.emplace(o.dump);
    const bool dumping = !o.dump.empty() || !o.dumpSheet.empty();

    RenderSetup setup = loadRenderSetup(so, so.scene, log);
    outputs.addInputs(setup.files); // a scene's .bin and textures are inputs too
    RenderScene& scene = setup.scene;
    ro = setup.options;
    ro.keepAllResources = ro.keepAllResources || dumping; // the stages are read after the frame
    const std::optional<Camera> fixed = setup.camera;
    const env::SkyParams& skyParams = setup.skyParams;
    // Every frame's camera is checked before the first is rendered: a path whose eye passes
    // through its target fails now, naming the file and the frame, not after some frames.
    auto frameCamera = [&](int f) {
        const float t = o.frames == 1 ? 0.0f : float(f) / float(o.frames - 1);
        Camera cam = fixed ? *fixed : cameraOnPath(scene, t, ro.width, ro.height);
        cam.width = ro.width;
        cam.height = ro.height;
        return cam;
    };
    for (int f = 0; f < o.frames && !fixed; ++f) {
        try {
            frameCamera(f).validate();
        } catch (const UsageError& e) {
            const std::string source = so.cameraPath.empty() ? so.scene : so.cameraPath;
            throw IoError(source, fmt::format("frame {}: {}", f, e.what()));
        }
    }
    gpu::EglContext context(gpu::ContextOptions{gpu::Platform::Auto, false});
    log.info("GPU: {} ({}), EGL {}", context.info().renderer, context.info().version,
             context.info().platform);
    render::Renderer renderer(scene, ro);
    for (const std::string& w : renderer.shadowWarnings()) log.warn("{}: {}", scene.name, w);
    ProgressBar bar("render", std::uint64_t(o.frames),
                    quiet ? ProgressMode::Never
                          : (o.progress ? ProgressMode::Always : ProgressMode::Auto));
    json frames = json::array();
    std::vector<render::AdaptationSample> history;
    const float dt = float(1.0 / o.fps);
    double vertexAoMs = 0; // the object-space AO's CPU time over the sequence
    for (int f = 0; f < o.frames; ++f) {
        if (timeOfDay && f > 0) { // the sun moves: the sky, its cube and the shadows follow
            env::SkyParams p = skyParams;
            const float t = float(f) / float(std::max(o.frames - 1, 1));
            p.sunElevationDegrees = so.sunElevation + (o.sunElevationEnd - so.sunElevation) * t;
            env::SkyLighting sky = env::skyLighting(p, so.environmentRotation);
            sky.environment.backgroundRoughness = scene.environment->backgroundRoughness;
            renderer.updateSky(sky.environment, sky.sun);
        }
        if (o.frames > 1) // a deforming mesh's pose at this frame (flat → arch: builtin:deforming)
            for (const ObjectAnimation& anim : scene.animations)
                renderer.updateMesh(anim.object, anim.pose(float(f) / float(o.frames - 1)));
        renderer.render(frameCamera(f), dt, f == 0);
        context.check("rendering a frame");
        outputs.write(frameFiles[std::size_t(f)], [&](const fs::path& p) {
            writeEncoded(p, renderer.readDisplay(), displayWrite);
        });
        const render::AdaptationState a = renderer.adaptation();
        history.push_back({float(f) * dt, a.adaptedLuminance, a.targetLuminance});
        frames.push_back({{"frame", f},
                          {"adapted_cd_m2", a.adaptedLuminance},
                          {"target_cd_m2", a.targetLuminance},
                          {"ev100", a.ev100}});
        if (const render::VertexAoPass* v = renderer.vertexAo()) {
            frames.back()["vertex_ao_ms"] = v->lastMs();
            vertexAoMs += v->lastMs();
        }
        bar.add();
    }
    bar.finish();
    if (!o.hdrOut.empty())
        outputs.write(hdrFile, [&](const fs::path& p) {
            WriteOptions wo;
            wo.whiteLuminance = 1.0f; // the values are cd/m²: tonemap and --environment read it
            writeImage(p, renderer.readHdr(), wo);
        });
    if (!o.aoOut.empty()) {
        WriteOptions wo;
        wo.encode.transfer = Transfer::Linear; // AO is data, not colour
        outputs.write(aoFile, [&](const fs::path& p) { writeImage(p, renderer.readAo(), wo); });
    }
    if (dumping) {
        const auto views = render::pipelineViews(renderer, history);
        for (std::size_t i = 0; i < views.size() && !o.dump.empty(); ++i) {
            const std::string stem = fmt::format("{:02d}-{}", i, views[i].name);
            const fs::path exr = outputs.add(fs::path(o.dump) / (stem + ".exr"));
            const fs::path png = outputs.add(fs::path(o.dump) / (stem + ".png"));
            outputs.write(exr, [&](const fs::path& p) { writeImage(p, views[i].data); });
            outputs.write(png, [&](const fs::path& p) { writeImage(p, views[i].picture); });
        }
        if (!o.dumpSheet.empty())
            outputs.write(sheetFile, [&](const fs::path& p) {
                writeImage(p, render::pipelineSheet(views, fmt::format("{}: the frame's stages "
                                                                       "(HDRPipeline)",
                                                                       so.scene)));
            });
    }
    if (!o.graph.empty())
        outputs.write(graphFile, [&](const fs::path& p) { writeGraph(p, renderer.graph().dot()); });
    const auto times = renderer.passTimes();
    double total = 0; // the passes; their stages are inside them
    for (const auto& t : times)
        if (t.depth == 0) total += t.ms;
    if (o.profile) {
        std::printf("%-14s %10s %8s\n", "pass", "GPU ms", "share");
        for (const auto& t : times)
            std::printf("%*s%-*s %10.3f %7.1f%%\n", 2 * t.depth, "", 14 - 2 * t.depth,
                        t.name.c_str(), t.ms, total > 0 ? 100 * t.ms / total : 0.0);
        std::printf("%-14s %10.3f\n", "frame", total);
        if (const render::VertexAoPass* v = renderer.vertexAo())
            std::printf("per-vertex %s%s%s over %zu vertices: %.2f ms of CPU a frame (%d "
                        "computation(s); the vertexAo pass's time above is that CPU work)\n",
                        v->params() ? so.ao.c_str() : "",
                        v->params() && v->params()->triangleLeaves ? " with triangle leaves" : "",
                        v->indirect() ? (v->params() ? " and indirect light" : "indirect light")
                                      : " AO",
                        v->vertexCount(), vertexAoMs / o.frames, v->updates());
        if (const render::DiskPixelAoPass* d = renderer.diskPixelAo())
            std::printf("disks-pixel over %zu triangles, per pixel on the %s: %.2f ms of CPU for "
                        "the last tree (%d built)%s\n",
                        d->leaves(), d->onCpu() ? "CPU (a software GL driver)" : "GPU",
                        d->lastTreeMs(), d->treeUpdates(),
                        d->onCpu() ? "; the diskPixelAo pass's time above is the CPU's work" : "");
        const render::HdrTraffic traffic = renderer.hdrTraffic();
        const render::HdrTarget& target = renderer.hdrTarget();
        std::string readers;
        for (const auto& r : traffic.readers)
            readers += fmt::format("{}{}{}", readers.empty() ? "" : ", ", r.pass,
                                   r.reads > 1 ? fmt::format(" ×{}", r.reads) : "");
        std::printf("hdr target: %s, %d bits a pixel%s\n", std::string(target.name()).c_str(),
                    target.bitsPerPixel(),
                    target.preExposed
                        ? fmt::format(", pre-exposed ×{:.4g}", renderer.preExposure()).c_str()
                        : "");
        std::printf("hdr traffic: 1 write + %d reads (%s) = %.1f MB a frame; as rgba16f %.1f "
                    "MB (%+.0f%%)\n",
                    traffic.reads, readers.c_str(), traffic.bytesPerFrame / 1e6,
                    traffic.rgba16fBytesPerFrame / 1e6,
                    100 * (traffic.bytesPerFrame / traffic.rgba16fBytesPerFrame - 1));
    }
    const render::LuminanceResult lum = renderer.luminance();
    const render::AdaptationState a = renderer.adaptation();
    if (!o.statsJson.empty()) {
        json passes = json::object();
        for (const auto& t : times) passes[t.name] = t.ms;
        json j = {{"gpu", context.info().renderer},
                  {"width", ro.width},
                  {"height", ro.height},
                  {"operator", so.op},
                  {"pass_ms", passes},
                  {"frame_ms", total},
                  {"hdr_target",
                   {{"storage", renderer.hdrTarget().name()},
                    {"bits_per_pixel", renderer.hdrTarget().bitsPerPixel()},
                    {"pre_exposure", renderer.preExposure()},
                    {"reads", renderer.hdrTraffic().reads},
                    {"bytes_per_frame", renderer.hdrTraffic().bytesPerFrame},
                    {"rgba16f_bytes_per_frame", renderer.hdrTraffic().rgba16fBytesPerFrame}}},
                  {"log_average_cd_m2", lum.logAverage},
                  {"min_cd_m2", lum.minLuminance},
                  {"max_cd_m2", lum.maxLuminance},
                  {"frames", frames}};
        if (const render::VertexAoPass* v = renderer.vertexAo())
            j["vertex_ao"] = {
                {"method", v->params() ? so.ao : "none"},
                {"vertices", v->vertexCount()},
                {"passes", v->params() ? json(v->params()->disks.passes) : json()},
                {"triangle_leaves", v->params() && v->params()->triangleLeaves},
                {"indirect", v->indirect()
                                 ? json(std::string(enumName<render::IndirectMethod>(
                                       render::kIndirectMethodNames, v->indirect()->method)))
                                 : json()},
                {"indirect_bounces", v->indirect() ? json(v->indirect()->light.bounces) : json()},
                {"computations", v->updates()},
                {"cpu_ms_per_frame", vertexAoMs / o.frames}};
        if (const render::DiskPixelAoPass* d = renderer.diskPixelAo())
            j["pixel_ao"] = {{"method", "disks-pixel"},
                             {"triangles", d->leaves()},
                             {"passes", d->params().passes},
                             {"max_distance", std::isinf(d->params().maxDistance)
                                                  ? json()
                                                  : json(d->params().maxDistance)},
                             {"on", d->onCpu() ? "cpu" : "gpu"},
                             {"trees", d->treeUpdates()},
                             {"last_tree_cpu_ms", d->lastTreeMs()}};
        outputs.write(statsFile, [&](const fs::path& p) { writeText(p, j.dump(2) + "\n"); });
    }
    outputs.commit();
    if (dumpFolder) dumpFolder->keep();
    log.info("rendered {} frame(s) {}x{}: adapted {:.3g} cd/m² (EV100 {:.1f}), scene "
             "{:.3g}..{:.3g} cd/m², GPU {:.2f} ms/frame",
             o.frames, ro.width, ro.height, a.adaptedLuminance, a.ev100, lum.minLuminance,
             lum.maxLuminance, total);
    return 0;
}

} // namespace chiaro::cli
