#include "ao_animate_command.h"

#include "chiaro/ao/disks.h"
#include "chiaro/core/error.h"
#include "chiaro/core/progress.h"
#include "chiaro/gpu/context.h"
#include "chiaro/io/image_io.h"
#include "chiaro/render/disk_ao_pass.h"
#include "chiaro/render/vertex_ao_eval.h"
#include "chiaro/scene/procedural.h"
#include "cli_util.h"

#include <chrono>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <optional>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace chiaro::cli {

struct AoAnimateCommand::Options {
    CLI::App* cmd = nullptr;
    std::string mesh = "builtin:deforming", output, size = "480x270", method = "disks-hier",
                statsJson;
    int frames = 8;
    DiskAoParams disks;
    DiskHierarchyParams hierarchy;
    bool progress = false;
};

AoAnimateCommand::AoAnimateCommand(CLI::App& ao) : m(std::make_unique<Options>()) {
    Options& o = *m;
    o.cmd = ao.add_subcommand(
        "animate", "Disk AO of a deforming mesh, recomputed every frame (elements, tree, "
                   "passes) and drawn: the per-frame use of Bunnell's method");
    o.cmd->add_option("MESH", o.mesh, "builtin:deforming (a tube bending from flat to an arch)")
        ->capture_default_str();
    o.cmd->add_option("-o,--output", o.output, "Frames: NAME.png gives NAME_0000.png ...")
        ->required();
    o.cmd->add_option("--frames", o.frames, "Frames over the deformation (2..1000)")
        ->capture_default_str();
    o.cmd
        ->add_option("--method", o.method,
                     "disks-hier (the tree, CPU), disks (brute force, "
                     "CPU), disks-gpu (brute force, GPU) or disks-gpu-hier (the tree built on "
                     "the CPU, walked on the GPU)")
        ->check(CLI::IsMember({"disks-hier", "disks", "disks-gpu", "disks-gpu-hier"}))
        ->capture_default_str();
    o.cmd->add_option("--passes", o.disks.passes, "Passes (1..8)")->capture_default_str();
    o.cmd->add_option("--epsilon", o.hierarchy.epsilon, "The tree's opening distance, radii")
        ->capture_default_str();
    o.cmd->add_option("--size", o.size, "Frame size WxH")->capture_default_str();
    o.cmd->add_option("--stats-json", o.statsJson,
                      "Per frame: elements, tree and AO times (ms), mean AO");
    o.cmd->add_flag("--progress", o.progress, "Show progress even when stderr is not a terminal");
    o.cmd->footer("\nExample:\n  chiaro ao animate -o bend.png --frames 8 --method disks-gpu");
}

AoAnimateCommand::~AoAnimateCommand() = default;

bool AoAnimateCommand::selected() const {
    return bool(*m->cmd);
}

int AoAnimateCommand::run(const Logger& log, bool quiet) const {
    const Options& o = *m;
    if (o.mesh != "builtin:deforming")
        throw UsageError(fmt::format("{}: ao animate takes builtin:deforming (animated files "
                                     "are not read yet)",
                                     o.mesh));
    if (o.frames < 2 || o.frames > 1000) throw UsageError("--frames must be within 2..1000");
    o.disks.validate();
    o.hierarchy.validate();
    const auto [width, height] = parseSize("--size", o.size);
    const WriteOptions wo;
    checkOutputFormat(o.output, wo);
    std::vector<fs::path> outputs;
    const fs::path out = o.output;
    for (int f = 0; f < o.frames; ++f) outputs.push_back(frameFileName(out, f, o.frames));
    if (!o.statsJson.empty()) outputs.push_back(o.statsJson);
    OutputSet files({}, false);
    std::vector<fs::path> temp;
    for (const auto& p : outputs) temp.push_back(files.add(p));

    gpu::EglContext context(gpu::ContextOptions{gpu::Platform::Auto, false});
    std::optional<render::DiskAoPass> gpuPass;
    if (o.method == "disks-gpu" || o.method == "disks-gpu-hier") gpuPass.emplace();
    // One camera for all frames, framing the mesh's widest pose.
    Bounds bounds = makeDeformingBar(0.0f).bounds();
    const Bounds arch = makeDeformingBar(1.0f).bounds();
    bounds.lo = glm::min(bounds.lo, arch.lo);
    bounds.hi = glm::max(bounds.hi, arch.hi);
    const Camera camera = frameBounds(bounds, width, height, 40.0f);
    using Clock = std::chrono::steady_clock;
    auto ms = [](Clock::time_point a, Clock::time_point b) {
        return std::chrono::duration<double, std::milli>(b - a).count();
    };
    ProgressBar bar("ao animate", std::uint64_t(o.frames),
                    quiet ? ProgressMode::Never
                          : (o.progress ? ProgressMode::Always : ProgressMode::Auto));
    json frames = json::array();
    double totalAo = 0;
    for (int f = 0; f < o.frames; ++f) {
        const Mesh mesh = makeDeformingBar(float(f) / float(o.frames - 1));
        const auto t0 = Clock::now();
        const DiskElements e = diskElements(mesh);
        const auto t1 = Clock::now();
        std::vector<float> ao;
        auto t2 = t1;
        if (o.method == "disks-hier" || o.method == "disks-gpu-hier") {
            const DiskTree tree = buildDiskTree(e);
            t2 = Clock::now();
            ao = gpuPass ? gpuPass->runTree(e, tree, o.disks, o.hierarchy)
                         : diskAoHierarchy(e, tree, o.disks, o.hierarchy);
        } else if (o.method == "disks") {
            ao = diskAoBruteForce(e, o.disks);
        } else {
            ao = gpuPass->run(e, o.disks);
        }
        const auto t3 = Clock::now();
        double mean = 0;
        for (float a : ao) mean += a / double(ao.size());
        totalAo += ms(t0, t3);
        const Image picture = render::vertexAoPicture(render::drawVertexValues(mesh, ao, camera));
        context.check("ao animate");
        files.write(temp[std::size_t(f)], [&](const fs::path& p) { writeImage(p, picture, wo); });
        frames.push_back({{"frame", f},
                          {"elements_ms", ms(t0, t1)},
                          {"tree_ms", ms(t1, t2)},
                          {"ao_ms", ms(t2, t3)},
                          {"mean_ao", mean}});
        bar.add(1);
    }
    bar.finish();
    if (!o.statsJson.empty()) {
        const json j = {{"mesh", o.mesh},
                        {"method", o.method},
                        {"passes", o.disks.passes},
                        {"vertices", makeDeformingBar(0.0f).vertexCount()},
                        {"gpu", context.info().renderer},
                        {"frames", frames}};
        files.write(temp.back(), [&](const fs::path& p) { writeText(p, j.dump(2) + "\n"); });
    }
    files.commit();
    log.info("ao animate: {} frames of {} ({} vertices), {}: {:.2f} ms a frame for the AO "
             "(elements{} and passes); wrote {} .. {}",
             o.frames, o.mesh, makeDeformingBar(0.0f).vertexCount(), o.method, totalAo / o.frames,
             o.method.ends_with("-hier") ? ", tree" : "", outputs.front().string(),
             outputs[std::size_t(o.frames - 1)].string());
    return 0;
}

} // namespace chiaro::cli
