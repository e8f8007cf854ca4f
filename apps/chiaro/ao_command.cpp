#include "ao_command.h"

#include "ao_animate_command.h"
#include "ao_eval_command.h"
#include "batch_cli.h"
#include "chiaro/ao/disks.h"
#include "chiaro/ao/screen_ao.h"
#include "chiaro/ao/texel_bake.h"
#include "chiaro/core/error.h"
#include "chiaro/core/progress.h"
#include "chiaro/gpu/context.h"
#include "chiaro/io/image_io.h"
#include "chiaro/io/mesh_export.h"
#include "chiaro/render/hemicube_ao.h"
#include "chiaro/scene/mesh_import.h"
#include "chiaro/scene/procedural.h"
#include "cli_util.h"
#include "mesh_argument.h"

#include <chrono>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <sstream>
#include <tbb/global_control.h>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace chiaro::cli {

struct AoCommand::Options {
    CLI::App* ao = nullptr;
    CLI::App* bake = nullptr;
    CLI::App* render = nullptr;
    std::unique_ptr<AoEvalCommand> eval;
    std::unique_ptr<AoAnimateCommand> animate;
    // shared
    std::vector<std::string> meshes; ///< bake: one, or a batch's with -o DIR/; render: one
    std::string mesh, output, maxDistance = "inf", statsJson;
    AoFalloff falloff = AoFalloff::None;
    AoSampler sampler = AoSampler::Sobol;
    int samples = 64;
    std::uint32_t seed = 0;
    float crease = 180.0f;
    bool recomputeNormals = false, bentNormals = false, progress = false, force = false,
         allowExternalFiles = false;
    int bits = 8;
    int threads = 0;
    // bake
    std::string mode, gltf;
    int resolution = 1024, padding = 4;
    bool ascii = false;
    std::string method = "raytraced"; ///< or "disks", "hemicube"
    HemicubeParams hemicube;
    CLI::Option* hemicubeOnly = nullptr;
    CLI::Option* hemicubeJitter = nullptr;
    DiskAoParams disks;
    DiskHierarchyParams hierarchy;
    bool bruteForce = false, triangleLeaves = false;
    CLI::Option *methodOption = nullptr, *diskOnly[5] = {};
    // bake batch
    std::string suffix, format = "ply";
    bool skipExisting = false;
    CLI::Option *suffixOption = nullptr, *formatOption = nullptr, *skipOption = nullptr;
    // render
    std::string eye, target, up = "0,1,0", size = "1280x720";
    float fov = 40.0f;
    bool exr = false;
    mutable bool needUvs = false; ///< set by bake in texel mode
};

namespace {

void addShared(CLI::App* c, AoCommand::Options& o) {
    c->add_option("MESH", o.meshes,
                  "Mesh: .obj .ply .gltf .glb .fbx (anything assimp reads), or a generated "
                  "one: builtin:demo, builtin:bumpy-sphere, builtin:sphere-on-plane, "
                  "builtin:deforming")
        ->required();
    c->add_option("--samples", o.samples, "Rays per point (1..65536)")->capture_default_str();
    c->add_option("--max-distance", o.maxDistance,
                  "Ray length in scene units: 'inf' (true AO), 'local' (10% of the bounding "
                  "radius, as real-time AO) or a number; for --method disks and hemicube the "
                  "distance beyond which nothing occludes")
        ->capture_default_str();
    addChoice<AoFalloff>(c, "--falloff", o.falloff, kAoFalloffNames,
                         "Occlusion by hit distance t: none (binary), linear (1 - t/R), smooth "
                         "(1 - (t/R)^2); needs a finite --max-distance")
        ->capture_default_str();
    addChoice<AoSampler>(c, "--sampler", o.sampler, kAoSamplerNames,
                         "Directions: sobol (Owen-scrambled) or random")
        ->capture_default_str();
    c->add_option("--seed", o.seed, "Seed of the per-point scrambles")->capture_default_str();
    c->add_option("--crease", o.crease,
                  "Crease angle in degrees for computed normals (180 = smooth)")
        ->capture_default_str();
    c->add_flag("--recompute-normals", o.recomputeNormals,
                "Compute normals even when the file has them");
    c->add_flag("--bent-normals", o.bentNormals, "Also write bent normals");
    c->add_option("--bits", o.bits, "Bits per channel of PNG/TIFF output: 8 or 16")
        ->capture_default_str();
    c->add_option("--stats-json", o.statsJson,
                  "Write {rays, seconds, mrays_per_s, bvh_build_seconds, ...} as JSON");
    c->add_flag("--progress", o.progress, "Show progress even when stderr is not a terminal");
    c->add_option("--threads", o.threads,
                  "Worker threads (0 = all cores); results are identical for any count")
        ->capture_default_str();
    c->add_flag("--force", o.force, "Allow an output to overwrite the input");
    addAllowExternalFiles(c, o.allowExternalFiles);
}

TexelBakeParams texelParams(const AoCommand::Options& o) {
    TexelBakeParams tp;
    tp.resolution = o.resolution;
    tp.padding = o.padding;
    tp.bentNormals = o.bentNormals;
    return tp;
}

// `bounds` is null when checking the options before the mesh is read.
AoParams toParams(const AoCommand::Options& o, const Bounds* bounds) {
    AoParams p;
    p.samples = o.samples;
    p.seed = o.seed;
    if (o.maxDistance == "inf")
        p.maxDistance = std::numeric_limits<float>::infinity();
    else if (o.maxDistance == "local")
        p.maxDistance = bounds ? localAoDistance(*bounds) : 1.0f;
    else
        p.maxDistance = float(parseNumber("--max-distance", o.maxDistance));
    p.falloff = o.falloff;
    p.sampler = o.sampler;
    p.validate();
    return p;
}

glm::vec3 toVec3(const std::array<float, 3>& v) {
    return {v[0], v[1], v[2]};
}

// `dir/stem_suffix.ext` beside `path`.
fs::path sibling(const fs::path& path, const std::string& suffix, const std::string& ext) {
    return path.parent_path() / (path.stem().string() + suffix + ext);
}

// Bent normals (unit vectors) as colours: 0.5 n + 0.5 for 8/16-bit files, raw for float.
Image encodeNormals(const Image& n, bool integerFile) {
    Image out = n.clone();
    if (integerFile)
        for (std::size_t i = 0; i < out.pixelCount() * 3; ++i)
            out.data()[i] = 0.5f * out.data()[i] + 0.5f;
    return out;
}

WriteOptions dataWriteOptions(int bits) {
    WriteOptions wo;
    wo.encode.transfer = Transfer::Linear; // AO and normals are data, not colour
    wo.encode.bits = bits;
    return wo;
}

// `outputs` learns the files the mesh was read from (a glTF's buffers are inputs too).
Mesh loadMesh(const AoCommand::Options& o, const std::string& path, const Logger& log,
              OutputSet& outputs) {
    ImportOptions io;
    io.creaseDegrees = o.crease;
    io.recomputeNormals = o.recomputeNormals;
    io.allowExternalFiles = o.allowExternalFiles;
    return loadMeshArgument(path, io, log, outputs, [&](const Mesh& mesh) {
        if (o.needUvs && !mesh.hasUvs())
            throw UsageError(fmt::format("{}: the mesh has no texture coordinates (UVs): texel "
                                         "mode needs them (use --mode vertex)",
                                         o.mesh));
    });
}

json statsJson(const AoStats& stats, double bvhSeconds, const AoParams& p) {
    return {{"rays", stats.rays},
            {"seconds", stats.seconds},
            {"mrays_per_s", stats.mraysPerSecond()},
            {"bvh_build_seconds", bvhSeconds},
            {"samples", p.samples},
            {"max_distance", std::isfinite(p.maxDistance) ? json(p.maxDistance) : json("inf")}};
}

void report(const Logger& log, const char* what, const AoStats& stats, double bvhSeconds) {
    log.info("{}: {:.3g} M rays in {:.2f} s ({:.2f} Mrays/s); BVH build {:.0f} ms", what,
             double(stats.rays) * 1e-6, stats.seconds, stats.mraysPerSecond(), bvhSeconds * 1e3);
}

ProgressMode progressMode(const AoCommand::Options& o, bool quiet) {
    return quiet ? ProgressMode::Never : (o.progress ? ProgressMode::Always : ProgressMode::Auto);
}

/// What bake writes for one mesh: where (the OutputSet's temporaries, in the order of
/// bakeOutputs()) and how.
struct BakePlan {
    std::string mode; ///< "vertex" or "texel"
    std::string ext;  ///< of the main output
    WriteOptions wo;
};

/// The mode and checks for an output named `output`; UsageError before anything is read.
BakePlan planBake(const AoCommand::Options& o, const fs::path& output) {
    BakePlan plan;
    plan.ext = extensionOf(output);
    const bool meshOut = plan.ext == ".ply" || plan.ext == ".gltf" || plan.ext == ".glb";
    if (o.method == "disks" && !meshOut) // the hemicube bakes maps too
        throw UsageError(fmt::format("{}: --method {} bakes per vertex (.ply, .gltf, .glb)",
                                     output.string(), o.method));
    plan.mode = o.mode.empty() ? (meshOut ? "vertex" : "texel") : o.mode;
    if (plan.mode == "vertex" && !meshOut)
        throw UsageError(
            fmt::format("{}: vertex mode writes .ply, .gltf or .glb", output.string()));
    if (plan.mode == "texel" && meshOut)
        throw UsageError(fmt::format("{}: texel mode writes an AO map (.png .exr .tif); add "
                                     "--gltf FILE for the mesh with it",
                                     output.string()));
    plan.wo = dataWriteOptions(o.bits);
    plan.wo.encode.validate();
    if (plan.mode == "texel") {
        texelParams(o).validate();
        checkOutputFormat(output, plan.wo);
    } else if (!o.gltf.empty()) {
        throw UsageError("--gltf is for texel mode; in vertex mode give -o FILE.glb");
    }
    toParams(o, nullptr); // every option is checked before the mesh is read
    if (o.method == "disks") {
        if (plan.mode != "vertex")
            throw UsageError(fmt::format("{}: --method disks bakes per vertex (.ply, .gltf, .glb)",
                                         output.string()));
        if (o.falloff != AoFalloff::None)
            throw UsageError("--method disks has no --falloff (a disk occludes or not)");
        if (o.bruteForce && o.triangleLeaves)
            throw UsageError("--triangle-leaves is a tree's: drop --brute-force");
        if (o.disks.passes < 1 || o.disks.passes > 8)
            throw UsageError(fmt::format("--passes must be within 1..8 (got {})", o.disks.passes));
        o.disks.validate();
        o.hierarchy.validate();
    } else {
        for (const CLI::Option* d : o.diskOnly)
            if (d->count() > 0) throw UsageError(d->get_name() + " is for --method disks");
    }
    if (o.method == "hemicube") {
        if (plan.mode == "texel" && o.resolution > 256)
            throw UsageError(fmt::format("--resolution {}: the hemicube draws the mesh five "
                                         "times a texel; at most 256 (or bake per vertex)",
                                         o.resolution));
        if (o.falloff != AoFalloff::None)
            throw UsageError("--method hemicube has no --falloff (a texel sees a surface or not)");
        for (const char* rays : {"--samples", "--sampler", "--seed"})
            if (o.bake->count(rays) > 0)
                throw UsageError(fmt::format("{} is for ray tracing; --method hemicube "
                                             "rasterises (--hemicube-resolution)",
                                             rays));
        o.hemicube.validate();
    } else if (o.hemicubeOnly->count() > 0 || o.hemicubeJitter->count() > 0) {
        throw UsageError(fmt::format("{} is for --method hemicube", o.hemicubeOnly->count() > 0
                                                                        ? "--hemicube-resolution"
                                                                        : "--hemicube-jitter"));
    }
    return plan;
}

/// Disk AO of `mesh` per vertex (the brute force or the tree), timed.
struct DiskBake {
    std::vector<float> ao;
    std::vector<glm::vec3> bent;
    double seconds = 0, treeSeconds = 0;
    float maxDistance = 0;
};
DiskBake bakeDisks(const AoCommand::Options& o, const Mesh& mesh, ProgressBar* bar) {
    using Clock = std::chrono::steady_clock;
    DiskBake b;
    DiskAoParams disks = o.disks; // with the bake's --max-distance (inf, local or a number)
    const Bounds bounds = mesh.bounds();
    disks.maxDistance = b.maxDistance = toParams(o, &bounds).maxDistance;
    const auto start = Clock::now();
    const DiskElements elements = diskElements(mesh);
    // O(n²): 114 s for 88k vertices on 2 cores, hours beyond a few hundred thousand.
    constexpr std::size_t kMaxBruteForce = 200000;
    if (o.bruteForce && elements.size() > kMaxBruteForce)
        throw UsageError(fmt::format("--brute-force: {} vertices is more than {} (O(n^2): hours); "
                                     "drop it for the tree",
                                     elements.size(), kMaxBruteForce));
    if (o.bruteForce) {
        b.ao = diskAoBruteForce(elements, disks, nullptr, &b.bent, bar);
    } else if (o.triangleLeaves) {
        b.ao = diskAoTriangles(mesh, disks, o.hierarchy, nullptr, &b.bent, bar);
    } else {
        const DiskTree tree = buildDiskTree(elements);
        b.treeSeconds = std::chrono::duration<double>(Clock::now() - start).count();
        b.ao = diskAoHierarchy(elements, tree, disks, o.hierarchy, nullptr, &b.bent, bar);
    }
    b.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return b;
}

/// The files one bake writes: the output, its bent normals (texel mode), --gltf.
std::vector<fs::path> bakeOutputs(const AoCommand::Options& o, const BakePlan& plan,
                                  const fs::path& output) {
    std::vector<fs::path> outputs = {output};
    if (plan.mode == "texel") {
        if (o.bentNormals) outputs.push_back(sibling(output, "_bent", plan.ext));
        if (!o.gltf.empty()) {
            const std::string g = extensionOf(o.gltf);
            if (g != ".gltf" && g != ".glb")
                throw UsageError(fmt::format("{}: --gltf must end in .gltf or .glb", o.gltf));
            outputs.push_back(o.gltf);
        }
    }
    return outputs;
}

/// A vertex bake's file at `temp`: PLY (bent normals always: `x y z nx ny nz ao bnx bny bnz`)
/// or glTF (bent normals with --bent-normals).
void writeVertexBake(const AoCommand::Options& o, const BakePlan& plan, const Mesh& mesh,
                     std::span<const float> ao, std::span<const glm::vec3> bent, OutputSet& files,
                     const fs::path& temp) {
    const bool withBent = o.bentNormals || plan.ext == ".ply";
    const MeshExport view{
        mesh.positions, mesh.normals, mesh.uvs,
        mesh.triangles, ao,           withBent ? bent : std::span<const glm::vec3>(),
        nullptr,        {},           {}};
    if (plan.ext == ".ply")
        files.write(temp, [&](const fs::path& p) {
            writePly(p, view, o.ascii ? PlyFormat::Ascii : PlyFormat::Binary);
        });
    else
        files.write(temp, [&](const fs::path& p) { writeGltf(p, view); });
}

/// A texel bake's files at `temp` (bakeOutputs()' order): the AO map, its bent normals
/// (--bent-normals), the glTF with the map (--gltf).
void writeTexelBake(const AoCommand::Options& o, const BakePlan& plan, const Mesh& mesh,
                    const AoMaps& maps, OutputSet& files, const std::vector<fs::path>& temp) {
    std::size_t k = 0;
    files.write(temp[k++], [&](const fs::path& p) { writeImage(p, maps.ao, plan.wo); });
    if (o.bentNormals)
        files.write(temp[k++], [&](const fs::path& p) {
            writeImage(p, encodeNormals(maps.bent, fileKindOf("x" + plan.ext) == FileKind::Integer),
                       plan.wo);
        });
    if (!o.gltf.empty()) {
        const MeshExport view{mesh.positions, mesh.normals, mesh.uvs, mesh.triangles, {}, {},
                              &maps.ao,       {},           {}};
        files.write(temp[k++], [&](const fs::path& p) { writeGltf(p, view); });
    }
}

/// Bakes `mesh` and writes the outputs' temporaries `temp` (bakeOutputs()' order); returns
/// the statistics JSON.
json bakeAndWrite(const AoCommand::Options& o, const BakePlan& plan, const Mesh& mesh,
                  const std::string& meshName, OutputSet& files, const std::vector<fs::path>& temp,
                  const Logger& log, ProgressBar* bar) {
    if (o.method == "disks") {
        const DiskBake d = bakeDisks(o, mesh, bar);
        writeVertexBake(o, plan, mesh, d.ao, d.bent, files, temp[0]);
        log.info("ao bake {}: disks, {} vertices, {} pass{}{}, {:.3f} s", meshName,
                 mesh.vertexCount(), o.disks.passes, o.disks.passes == 1 ? "" : "es",
                 o.bruteForce       ? ", brute force"
                 : o.triangleLeaves ? ", triangle leaves"
                                    : "",
                 d.seconds);
        return {{"mesh", meshName},
                {"method", "disks"},
                {"mode", "vertex"},
                {"points", mesh.vertexCount()},
                {"triangles", mesh.triangleCount()},
                {"passes", o.disks.passes},
                {"term", std::string(enumName(std::span<const EnumName<DiskTerm>>(kDiskTermNames),
                                              o.disks.term))},
                {"hierarchy", !o.bruteForce},
                {"triangle_leaves", o.triangleLeaves},
                {"max_distance", std::isfinite(d.maxDistance) ? json(d.maxDistance) : json("inf")},
                {"epsilon", o.bruteForce ? json() : json(o.hierarchy.epsilon)},
                {"seconds", d.seconds},
                // The triangle tree is built inside its pass: no separate time.
                {"tree_seconds", o.triangleLeaves || o.bruteForce ? json() : json(d.treeSeconds)}};
    }
    if (o.method == "hemicube") {
        const auto start = std::chrono::steady_clock::now();
        HemicubeParams hp = o.hemicube;
        const Bounds bounds = mesh.bounds();
        hp.maxDistance = toParams(o, &bounds).maxDistance;
        gpu::EglContext context(gpu::ContextOptions{gpu::Platform::Auto, false});
        json mode;
        if (plan.mode == "texel") {
            const TexelBakeParams tp = texelParams(o);
            const AoMaps maps = render::bakeHemicubeMaps(mesh, hp, tp, 0.9f, bar);
            context.check("hemicube AO");
            writeTexelBake(o, plan, mesh, maps, files, temp);
            log.info("ao bake {}: hemicube {}², {} texels of {}² ({} inside geometry, filled from "
                     "their neighbours) on {}",
                     meshName, hp.resolution, maps.coveredTexels, o.resolution, maps.invalidTexels,
                     context.info().renderer);
            mode = {{"mode", "texel"},
                    {"points", maps.coveredTexels},
                    {"invalid_texels", maps.invalidTexels},
                    {"map_resolution", o.resolution},
                    {"padding", o.padding}};
        } else {
            const VertexAo v = render::bakeHemicubeAo(mesh, hp, bar);
            context.check("hemicube AO");
            writeVertexBake(o, plan, mesh, v.ao, v.bent, files, temp[0]);
            log.info("ao bake {}: hemicube {}², {} vertices on {}", meshName, hp.resolution,
                     mesh.vertexCount(), context.info().renderer);
            mode = {{"mode", "vertex"}, {"points", mesh.vertexCount()}};
        }
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        json j = {
            {"mesh", meshName},
            {"method", "hemicube"},
            {"triangles", mesh.triangleCount()},
            {"resolution", hp.resolution},
            {"jitter", hp.jitter},
            {"max_distance", std::isfinite(hp.maxDistance) ? json(hp.maxDistance) : json("inf")},
            {"gpu", context.info().renderer},
            {"seconds", seconds}};
        j.update(mode);
        return j;
    }
    const Bounds bounds = mesh.bounds();
    const AoParams params = toParams(o, &bounds);
    EmbreeDevice device;
    const EmbreeScene scene(device, mesh);
    AoStats stats;
    json extra;
    if (plan.mode == "vertex") {
        const VertexAo v = bakeVertexAo(scene, mesh, params, /*bentNormals=*/true, bar);
        stats = v.stats;
        writeVertexBake(o, plan, mesh, v.ao, v.bent, files, temp[0]);
        extra = {{"mode", "vertex"}, {"points", mesh.vertexCount()}};
    } else {
        const AoMaps maps = bakeAoMaps(scene, mesh, params, texelParams(o), bar);
        stats = maps.stats;
        writeTexelBake(o, plan, mesh, maps, files, temp);
        extra = {{"mode", "texel"},
                 {"points", maps.coveredTexels},
                 {"resolution", o.resolution},
                 {"padding", o.padding}};
    }
    report(log, fmt::format("ao bake {}", meshName).c_str(), stats, scene.buildSeconds());
    json j = statsJson(stats, scene.buildSeconds(), params);
    j.update(extra);
    j["mesh"] = meshName;
    j["triangles"] = mesh.triangleCount();
    return j;
}

int runBake(const AoCommand::Options& o, const Logger& log, bool quiet) {
    const BakePlan plan = planBake(o, o.output);
    std::vector<fs::path> outputs = bakeOutputs(o, plan, o.output);
    if (!o.statsJson.empty()) outputs.push_back(o.statsJson);
    OutputSet files({o.mesh}, o.force);
    std::vector<fs::path> temp;
    for (const auto& out : outputs) temp.push_back(files.add(out));

    o.needUvs = plan.mode == "texel";
    const Mesh mesh = loadMesh(o, o.mesh, log, files);
    ProgressBar bar("ao bake", 0, progressMode(o, quiet));
    const json j = bakeAndWrite(o, plan, mesh, o.mesh, files, temp, log, &bar);
    bar.finish();
    if (!o.statsJson.empty())
        files.write(temp.back(), [&](const fs::path& p) { writeText(p, j.dump(2) + "\n"); });
    files.commit();
    for (const auto& out : outputs) log.info("wrote {}", out.string());
    return 0;
}

/// `ao bake MESH... -o DIR/`: every mesh into DIR/<stem><suffix>.<format>, the next mesh
/// read while this one bakes (chiaro/core/batch.h).
int runBakeBatch(const AoCommand::Options& o, const Logger& log, bool quiet) {
    if (!o.gltf.empty()) throw UsageError("--gltf is for one mesh, not a batch (-o DIR/)");
    const fs::path dir = o.output;
    const BatchPlan batch =
        planBatch(o.meshes, dir, o.suffix, o.format, o.skipExisting, [](const std::string& mesh) {
            std::string_view builtin;
            return isBuiltinMesh(mesh, &builtin) ? std::string(builtin)
                                                 : fs::path(mesh).stem().string();
        });
    const std::vector<BatchItem>& items = batch.items;
    const std::vector<std::string>& skipped = batch.skipped;
    const BakePlan plan = planBake(o, dir / ("x." + o.format));
    o.needUvs = plan.mode == "texel";
    std::vector<fs::path> declared;
    for (const BatchItem& item : items)
        for (const auto& out : bakeOutputs(o, plan, item.output)) declared.push_back(out);
    if (!o.statsJson.empty()) declared.push_back(o.statsJson);
    checkBatchOutputs(o.meshes, declared, o.force);
    TemporaryFolder folder(dir);

    struct Loaded {
        Mesh mesh;
        std::unique_ptr<OutputSet> files;
        std::vector<fs::path> temp;
    };
    json meshes = json::array(), failures = json::array();
    std::uint64_t rays = 0;
    ProgressBar progress("ao bake", items.size(), progressMode(o, quiet));
    BatchHooks hooks;
    hooks.describe = [&](std::size_t i, std::exception_ptr e) {
        return batchFailureMessage(items[i].input, e,
                                   [](const std::string& p) { return optionFor(p); });
    };
    hooks.onFailure = [&](const BatchFailure& f) {
        progress.print("chiaro: " + f.message);
        failures.push_back({{"mesh", items[f.index].input}, {"error", f.message}});
    };
    hooks.onItem = [&](std::size_t, bool) { progress.add(1); };
    // The log is quiet inside the batch but for warnings: the summary says what was done.
    const Logger itemLog(quiet ? LogLevel::Quiet : LogLevel::Warning);
    const BatchReport report = chiaro::runBatch(
        items.size(),
        [&](std::size_t i) {
            Loaded l;
            l.files = std::make_unique<OutputSet>(std::vector<fs::path>{items[i].input}, o.force);
            for (const auto& out : bakeOutputs(o, plan, items[i].output))
                l.temp.push_back(l.files->add(out));
            l.mesh = loadMesh(o, items[i].input, itemLog, *l.files);
            return l;
        },
        [&](std::size_t i, Loaded l) {
            json j =
                bakeAndWrite(o, plan, l.mesh, items[i].input, *l.files, l.temp, itemLog, nullptr);
            l.files->commit();
            folder.keep();
            rays += j["rays"].get<std::uint64_t>();
            j["output"] = items[i].output.string();
            meshes.push_back(std::move(j));
            return 0;
        },
        [](std::size_t, int) {}, BatchOverlap::Process, hooks);
    progress.finish();
    if (!skipped.empty()) folder.keep();
    log.info("{} meshes -> {}: {} written, {} skipped, {} failed; {:.3g} M rays in {:.2f} s",
             o.meshes.size(), dir.string(), report.done, skipped.size(), report.failures.size(),
             double(rays) * 1e-6, report.seconds);
    if (!o.statsJson.empty()) {
        const json j = {{"output_dir", dir.string()},
                        {"count", o.meshes.size()},
                        {"written", report.done},
                        {"skipped", skipped},
                        {"failures", failures},
                        {"meshes", meshes},
                        {"rays", rays},
                        {"seconds", report.seconds}};
        writeText(o.statsJson, j.dump(2) + "\n");
    }
    throwIfBatchFailed(report, items, o.meshes.size(), "meshes");
    return 0;
}

int runRender(const AoCommand::Options& o, const Logger& log, bool quiet) {
    const std::string ext = extensionOf(o.output);
    const WriteOptions wo = dataWriteOptions(o.bits);
    checkOutputFormat(o.output, wo);
    const auto [width, height] = parseSize("--size", o.size);
    const bool exr = o.exr || ext == ".exr";
    std::vector<fs::path> outputs = {o.output};
    if (exr) {
        if (ext != ".exr") outputs.push_back(sibling(o.output, "", ".exr"));
        outputs.push_back(sibling(o.output, "_normal", ".exr"));
        outputs.push_back(sibling(o.output, "_depth", ".exr"));
    }
    if (o.bentNormals) outputs.push_back(sibling(o.output, "_bent", exr ? ".exr" : ext));
    if (!o.statsJson.empty()) outputs.push_back(o.statsJson);
    OutputSet files({o.mesh}, o.force);
    std::vector<fs::path> temp;
    for (const auto& out : outputs) temp.push_back(files.add(out));
    toParams(o, nullptr);
    const glm::vec3 up = toVec3(parseVec3("--up", o.up));
    std::optional<glm::vec3> eye, target;
    if (!o.eye.empty()) eye = toVec3(parseVec3("--eye", o.eye));
    if (!o.target.empty()) target = toVec3(parseVec3("--target", o.target));
    if (eye && target) { // checkable before reading the mesh
        Camera c;
        c.eye = *eye;
        c.target = *target;
        c.up = up;
        c.fovYDegrees = o.fov;
        c.width = width;
        c.height = height;
        c.validate();
    }

    const Mesh mesh = loadMesh(o, o.mesh, log, files);
    const Bounds bounds = mesh.bounds();
    Camera camera = frameBounds(bounds, width, height, o.fov);
    if (eye) camera.eye = *eye;
    if (target) camera.target = *target;
    camera.up = up;
    camera.validate();
    const AoParams params = toParams(o, &bounds);
    EmbreeDevice device;
    const EmbreeScene scene(device, mesh);
    ProgressBar bar("ao render", 0, progressMode(o, quiet));
    const ScreenAo s = renderScreenAo(scene, mesh, camera, params, o.bentNormals, &bar);
    bar.finish();
    std::size_t k = 0;
    files.write(temp[k++], [&](const fs::path& p) { writeImage(p, s.ao, wo); });
    if (exr) {
        const WriteOptions f = dataWriteOptions(8);
        if (ext != ".exr")
            files.write(temp[k++], [&](const fs::path& p) { writeImage(p, s.ao, f); });
        files.write(temp[k++], [&](const fs::path& p) { writeImage(p, s.normal, f); });
        files.write(temp[k++], [&](const fs::path& p) { writeImage(p, s.depth, f); });
    }
    if (o.bentNormals)
        files.write(temp[k++],
                    [&](const fs::path& p) { writeImage(p, encodeNormals(s.bent, !exr), wo); });
    report(log, "ao render", s.stats, scene.buildSeconds());
    if (!o.statsJson.empty()) {
        json j = statsJson(s.stats, scene.buildSeconds(), params);
        j["mesh"] = o.mesh;
        j["width"] = width;
        j["height"] = height;
        j["covered_pixels"] = s.coveredPixels;
        j["camera"] = {{"eye", {camera.eye.x, camera.eye.y, camera.eye.z}},
                       {"target", {camera.target.x, camera.target.y, camera.target.z}},
                       {"up", {camera.up.x, camera.up.y, camera.up.z}},
                       {"fov_y_degrees", camera.fovYDegrees}};
        files.write(temp.back(), [&](const fs::path& p) { writeText(p, j.dump(2) + "\n"); });
    }
    files.commit();
    for (const auto& out : outputs) log.info("wrote {}", out.string());
    return 0;
}

} // namespace

AoCommand::AoCommand(CLI::App& app) : m(std::make_unique<Options>()) {
    Options& o = *m;
    o.ao = app.add_subcommand(
        "ao", "Ambient occlusion: bake ray-traced (Embree) AO maps and per-vertex AO (per "
              "vertex also by disks or the hemicube), render per-pixel ground truth, evaluate "
              "screen-space and object-space AO, animate disk AO");
    o.ao->require_subcommand(1);

    o.bake = o.ao->add_subcommand("bake", "Bake AO (and bent normals) per vertex or per texel "
                                          "(--method raytraced, disks or hemicube)");
    addShared(o.bake, o);
    o.bake
        ->add_option("-o,--output", o.output,
                     "Vertex mode: .ply or .gltf/.glb; texel mode: the AO map .png .exr .tif; a "
                     "folder (DIR/) for a batch of meshes, each written as "
                     "DIR/<stem><suffix>.<format>")
        ->required();
    o.suffixOption = o.bake->add_option("--suffix", o.suffix, "Batch: added to each output's stem");
    o.formatOption =
        o.bake->add_option("--format", o.format, "Batch: the outputs' format (and so the mode)")
            ->check(CLI::IsMember({"ply", "glb", "gltf", "png", "exr", "tif"}))
            ->capture_default_str();
    o.skipOption = o.bake->add_flag("--skip-existing", o.skipExisting,
                                    "Batch: leave meshes whose output exists alone (resume)");
    o.bake->add_option("--mode", o.mode, "vertex or texel (default: from the output's extension)")
        ->check(CLI::IsMember({"vertex", "texel"}));
    o.bake
        ->add_option("--resolution", o.resolution,
                     fmt::format("Texel mode: AO map size (1..{})", kMaxAoMapResolution))
        ->capture_default_str();
    o.bake
        ->add_option("--padding", o.padding,
                     "Texel mode: texels of dilation around UV islands (0..256)")
        ->capture_default_str();
    o.bake->add_option("--gltf", o.gltf,
                       "Texel mode: also write the mesh as .gltf/.glb with the map as its "
                       "occlusionTexture");
    o.bake->add_flag("--ascii", o.ascii, "Write ASCII PLY instead of binary");
    o.methodOption =
        o.bake
            ->add_option("--method", o.method,
                         "raytraced (Embree: the reference), disks (Bunnell's disk AO, GPU "
                         "Gems 2: one disk per vertex, no rays; vertex mode; no max distance) or "
                         "hemicube (GPU gathering: the mesh drawn into 5 faces per point; per "
                         "vertex, or per texel up to 256² with the lightmappers' validity mask; "
                         "slow on llvmpipe, ~15 ms a point for 19k triangles)")
            ->check(CLI::IsMember({"raytraced", "disks", "hemicube"}))
            ->capture_default_str();
    o.hemicubeOnly = o.bake
                         ->add_option("--hemicube-resolution", o.hemicube.resolution,
                                      "Hemicube: the top face's side, texels (a power of two, "
                                      "16..512)")
                         ->capture_default_str();
    o.hemicubeJitter =
        o.bake->add_flag("--hemicube-jitter", o.hemicube.jitter,
                         "Hemicube: turn each point's hemicube about its normal by its own angle "
                         "(golden-ratio sequence), so that the texel grid's aliasing, the same at "
                         "neighbouring points (banding), becomes noise");
    o.diskOnly[0] = o.bake
                        ->add_option("--passes", o.disks.passes,
                                     "Disks: passes, each emitter weighted by its own previous "
                                     "accessibility (1..8)")
                        ->capture_default_str();
    o.diskOnly[1] = addChoice<DiskTerm>(o.bake, "--disk-term", o.disks.term, kDiskTermNames,
                                        "Disks: shadow (GPU Gems 2's solid-angle term) or "
                                        "form-factor (cosine-weighted, as the ray tracer)")
                        ->capture_default_str();
    o.diskOnly[2] =
        o.bake->add_flag("--brute-force", o.bruteForce,
                         "Disks: every disk against every vertex, O(n^2), instead of the tree");
    o.diskOnly[4] = o.bake->add_flag(
        "--triangle-leaves", o.triangleLeaves,
        "Disks, the high-quality preset (Hoberock & Jia): the tree over the triangles, each leaf "
        "a triangle with its exact form factor; exact near contact and on coarse meshes, ~3x "
        "the time");
    o.diskOnly[3] = o.bake
                        ->add_option("--epsilon", o.hierarchy.epsilon,
                                     "Disks: a tree node stands for its disks beyond this many "
                                     "of its radii")
                        ->capture_default_str();
    o.bake->footer("\nOutputs:\n"
                   "  vertex .ply   properties x y z nx ny nz ao bnx bny bnz (float)\n"
                   "  vertex .glb   COLOR_0 = AO (grey), _BENT_NORMAL with --bent-normals\n"
                   "  texel  .png   AO map (linear, 1 = open); --bent-normals adds NAME_bent.png "
                   "(object space, 0.5n+0.5)\n"
                   "Examples:\n"
                   "  chiaro ao bake bunny.obj -o bunny_ao.ply --samples 256\n"
                   "  chiaro ao bake spot.obj -o spot_ao.png --resolution 2048 --gltf spot_ao.glb\n"
                   "  chiaro ao bake scene.glb -o ao.exr --max-distance local --falloff smooth\n"
                   "  chiaro ao bake assets/*.obj -o baked/ --format glb --skip-existing   a "
                   "batch");

    o.eval = std::make_unique<AoEvalCommand>(*o.ao);
    o.animate = std::make_unique<AoAnimateCommand>(*o.ao);

    o.render = o.ao->add_subcommand(
        "render", "Per-pixel AO for a camera (the screen-space ground truth), with view-space "
                  "normal and linear depth");
    addShared(o.render, o);
    o.render->add_option("-o,--output", o.output, "AO image: .png .tif (8/16-bit) or .exr")
        ->required();
    o.render->add_option("--eye", o.eye, "Camera position x,y,z (default: framing the mesh)");
    o.render->add_option("--target", o.target, "Point looked at x,y,z (default: mesh centre)");
    o.render->add_option("--up", o.up, "Up vector x,y,z")->capture_default_str();
    o.render->add_option("--fov", o.fov, "Vertical field of view, degrees")->capture_default_str();
    o.render->add_option("--size", o.size, "Image size WxH")->capture_default_str();
    o.render->add_flag("--exr", o.exr,
                       "Also write NAME.exr (AO), NAME_normal.exr (view space) and "
                       "NAME_depth.exr (linear depth, 0 = background)");
    o.render->footer("\nCamera: right-handed, looks down -Z, OpenGL clip space; row 0 of the "
                     "image is the top.\nExample:\n  chiaro ao render scene.glb -o ao.png --eye "
                     "4,3,6 --target 0,0.5,0 --max-distance local --exr");
}

AoCommand::~AoCommand() = default;

std::string AoCommand::option(const std::string& parameter) const {
    if (m->eval->selected()) return m->eval->option(parameter);
    if (parameter == "resolution" && m->method == "hemicube") return "--hemicube-resolution";
    return optionFor(parameter);
}

bool AoCommand::selected() const {
    return bool(*m->ao);
}

int AoCommand::run(const Logger& log, bool quiet) const {
    if (m->threads < 0 || m->threads > 1024) throw UsageError("--threads must be within 0..1024");
    std::optional<tbb::global_control> limit;
    if (m->threads > 0)
        limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(m->threads));
    if (m->eval->selected()) return m->eval->run(log, quiet);
    if (m->animate->selected()) return m->animate->run(log, quiet);
    Options& o = *m;
    if (*o.bake) {
        // A batch: -o names a folder (an existing one, or with a trailing /), or many meshes.
        std::error_code ec;
        const bool toFolder =
            !o.output.empty() && (o.output.back() == '/' || fs::is_directory(o.output, ec));
        if (toFolder) return runBakeBatch(o, log, quiet);
        for (const CLI::Option* batchOnly : {o.suffixOption, o.formatOption, o.skipOption})
            if (batchOnly->count() > 0)
                throw UsageError(batchOnly->get_name() + " is for batches: -o DIR/");
        if (o.meshes.size() != 1)
            throw UsageError(fmt::format("{} meshes given: a batch writes into a folder, -o DIR/",
                                         o.meshes.size()));
        o.mesh = o.meshes[0];
        return runBake(o, log, quiet);
    }
    if (o.meshes.size() != 1)
        throw UsageError(fmt::format("ao render takes one MESH ({} given)", o.meshes.size()));
    o.mesh = o.meshes[0];
    return runRender(o, log, quiet);
}

} // namespace chiaro::cli
