#include "volume_command.h"

#include "chiaro/ao/embree.h"
#include "chiaro/ao/raytraced.h"
#include "chiaro/core/error.h"
#include "chiaro/core/progress.h"
#include "chiaro/io/mesh_export.h"
#include "chiaro/volume/isosurface.h"
#include "chiaro/volume/phantom.h"
#include "chiaro/volume/volume_io.h"
#include "cli_util.h"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <tbb/global_control.h>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace chiaro::cli {

struct VolumeCommand::Options {
    CLI::App* volume = nullptr;
    CLI::App* info = nullptr;
    CLI::App* iso = nullptr;
    CLI::App* phantom = nullptr;
    PhantomParams phantomParams;
    bool raw = false;
    std::string input, output, statsJson, value, aoDistance = "local";
    bool json = false, force = false, ascii = false, noNormals = false, progress = false;
    int threads = 0, aoSamples = 0;
    IsoTopology topology = IsoTopology::Classic;
};

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

json transformJson(const VoxelToWorld& t) {
    json axes = json::array();
    for (int a = 0; a < 3; ++a) axes.push_back({t.axes[a].x, t.axes[a].y, t.axes[a].z});
    const glm::dvec3 s = t.spacing();
    return {{"space directions", axes},
            {"origin", {t.origin.x, t.origin.y, t.origin.z}},
            {"spacing", {s.x, s.y, s.z}}};
}

json statsJson(const VolumeStats& s) {
    json p = json::object();
    for (const auto& q : s.percentiles) p[fmt::format("{:g}", q.p)] = q.value;
    return {{"min", s.min},
            {"max", s.max},
            {"mean", s.mean},
            {"non_finite", s.nonFinite},
            {"percentiles", p}};
}

int runInfo(const VolumeCommand::Options& o) {
    const auto t0 = Clock::now();
    const Volume v = readVolume(o.input);
    const double readSeconds = seconds(t0);
    const VolumeStats s = volumeStats(v);
    const glm::dvec3 sp = v.toWorld.spacing();
    const glm::dvec3 extent = sp * glm::dvec3(v.size);
    if (o.json) {
        json j = {{"file", o.input},
                  {"sizes", {v.size.x, v.size.y, v.size.z}},
                  {"type", voxelTypeName(v.storedType)},
                  {"space", v.space},
                  {"units", v.units},
                  {"transform", transformJson(v.toWorld)},
                  {"extent", {extent.x, extent.y, extent.z}},
                  {"values", statsJson(s)},
                  {"read_seconds", readSeconds}};
        std::cout << j.dump(2) << '\n';
        return 0;
    }
    const std::string units = v.units.empty() ? "" : " " + v.units;
    std::cout << fmt::format("{}: {} × {} × {} samples of {} ({:.1f} MiB as float)\n", o.input,
                             v.size.x, v.size.y, v.size.z, voxelTypeName(v.storedType),
                             double(v.voxelCount()) * 4 / (1 << 20));
    std::cout << fmt::format("  spacing {:.4g} × {:.4g} × {:.4g}{}, extent {:.4g} × {:.4g} × "
                             "{:.4g}{}{}\n",
                             sp.x, sp.y, sp.z, units, extent.x, extent.y, extent.z, units,
                             v.space.empty() ? "" : ", space " + v.space);
    const auto& a = v.toWorld.axes;
    const auto& og = v.toWorld.origin;
    std::cout << fmt::format("  voxel to world: origin ({:.4g}, {:.4g}, {:.4g}), axes ({:.4g}, "
                             "{:.4g}, {:.4g}) ({:.4g}, {:.4g}, {:.4g}) ({:.4g}, {:.4g}, {:.4g})\n",
                             og.x, og.y, og.z, a[0].x, a[0].y, a[0].z, a[1].x, a[1].y, a[1].z,
                             a[2].x, a[2].y, a[2].z);
    std::cout << fmt::format("  values: min {:.6g}  max {:.6g}  mean {:.6g}{}\n", s.min, s.max,
                             s.mean,
                             s.nonFinite ? fmt::format("  ({} NaN or infinite)", s.nonFinite) : "");
    std::string pct;
    for (const auto& q : s.percentiles) pct += fmt::format("  {:g}% {:.6g}", q.p, q.value);
    std::cout << "  percentiles:" << pct << '\n';
    return 0;
}

/// The iso value: a number, or "pN" for the N-th percentile of the samples.
float isoValue(const std::string& text, const Volume& v, const Logger& log) {
    if (!text.empty() && (text[0] == 'p' || text[0] == 'P')) {
        const double p = parseNumber("--value", text.substr(1));
        if (!(p >= 0 && p <= 100)) throw UsageError("--value pN needs a percentile within 0..100");
        const VolumeStats s = volumeStats(v);
        // Between the listed percentiles, a histogram's order statistic is the same
        // machinery: compute it from the samples' range directly.
        const auto& q = s.percentiles;
        for (const auto& e : q)
            if (std::abs(e.p - p) < 1e-9) {
                log.info("volume iso: --value {} is {:.6g}", text, e.value);
                return e.value;
            }
        throw UsageError(
            fmt::format("--value pN: N must be one of 1 5 25 50 75 95 99 (got {})", p));
    }
    return float(parseNumber("--value", text));
}

int runIso(const VolumeCommand::Options& o, const Logger& log, bool quiet) {
    const std::string ext = extensionOf(o.output);
    if (ext != ".ply" && ext != ".gltf" && ext != ".glb")
        throw UsageError(fmt::format("{}: volume iso writes .ply, .gltf or .glb", o.output));
    if (o.aoSamples < 0 || o.aoSamples > 65536)
        throw UsageError("--ao must be within 0..65536 rays per vertex");
    std::optional<float> aoDistance;
    if (o.aoDistance != "local" && o.aoDistance != "inf") {
        aoDistance = float(parseNumber("--ao-distance", o.aoDistance));
        if (!(*aoDistance > 0)) throw UsageError("--ao-distance must be positive, local or inf");
    }
    if (o.aoSamples > 0 && o.noNormals)
        throw UsageError("--ao needs the normals (drop --no-normals)");
    std::vector<fs::path> outputs = {o.output};
    if (!o.statsJson.empty()) outputs.push_back(o.statsJson);
    OutputSet files({o.input}, o.force);
    std::vector<fs::path> temp;
    for (const auto& out : outputs) temp.push_back(files.add(out));

    auto t0 = Clock::now();
    const Volume v = readVolume(o.input);
    const double readSeconds = seconds(t0);
    IsosurfaceParams p;
    p.value = isoValue(o.value, v, log);
    p.topology = o.topology;
    p.normals = !o.noNormals;
    IsosurfaceStats stats;
    Mesh mesh = extractIsosurface(v, p, &stats);
    if (mesh.triangles.empty()) {
        const VolumeStats s = volumeStats(v);
        throw UsageError(fmt::format("--value {}: no isosurface (the samples lie within {:.6g} .. "
                                     "{:.6g})",
                                     p.value, s.min, s.max));
    }
    log.info("volume iso: {} triangles, {} vertices, area {:.6g}{} in {:.0f} ms (read {:.0f} ms)",
             stats.triangles, stats.vertices, stats.area,
             v.units.empty() ? "" : " " + v.units + "²", stats.seconds * 1e3, readSeconds * 1e3);

    VertexAo ao;
    double aoSeconds = 0;
    float maxDistance = 0;
    if (o.aoSamples > 0) {
        t0 = Clock::now();
        AoParams ap;
        ap.samples = o.aoSamples;
        maxDistance = aoDistance                ? *aoDistance
                      : o.aoDistance == "local" ? localAoDistance(mesh.bounds())
                                                : std::numeric_limits<float>::infinity();
        ap.maxDistance = maxDistance;
        ap.validate();
        EmbreeDevice device;
        EmbreeScene scene(device, mesh);
        ProgressBar bar("volume iso: ao", 0,
                        quiet ? ProgressMode::Never
                              : (o.progress ? ProgressMode::Always : ProgressMode::Auto));
        ao = bakeVertexAo(scene, mesh, ap, /*bentNormals=*/true, &bar);
        bar.finish();
        aoSeconds = seconds(t0);
        log.info("volume iso: AO of {} rays a vertex within {:.4g} in {:.1f} s", o.aoSamples,
                 maxDistance, aoSeconds);
    }
    const std::vector<std::string> comments = {
        fmt::format("chiaro volume iso value={} topology={} source={}", p.value,
                    isoTopologyName(p.topology), fs::path(o.input).filename().string()),
        o.aoSamples > 0
            ? fmt::format("ao: accessibility of {} cosine-weighted rays within {}", o.aoSamples,
                          maxDistance)
            : "normals point down the gradient (out of the values above the iso value)"};
    MeshExport ex;
    ex.positions = mesh.positions;
    ex.normals = mesh.normals;
    ex.triangles = mesh.triangles;
    ex.ao = ao.ao;
    ex.bent = ao.bent;
    ex.comments = comments;
    files.write(temp[0], [&](const fs::path& t) {
        if (ext == ".ply")
            writePly(t, ex, o.ascii ? PlyFormat::Ascii : PlyFormat::Binary);
        else
            writeGltf(t, ex);
    });
    if (!o.statsJson.empty()) {
        json j = {{"file", o.input},
                  {"value", p.value},
                  {"topology", isoTopologyName(p.topology)},
                  {"triangles", stats.triangles},
                  {"vertices", stats.vertices},
                  {"area", stats.area},
                  {"units", v.units},
                  {"ambiguous_faces", stats.ambiguousFaces},
                  {"sizes", {v.size.x, v.size.y, v.size.z}},
                  {"read_seconds", readSeconds},
                  {"extract_seconds", stats.seconds}};
        if (o.aoSamples > 0) {
            double mean = 0;
            for (const float a : ao.ao) mean += a;
            j["ao"] = {{"samples", o.aoSamples},
                       {"max_distance", maxDistance},
                       {"mean", ao.ao.empty() ? 0.0 : mean / double(ao.ao.size())},
                       {"seconds", aoSeconds}};
        }
        files.write(temp[1], [&](const fs::path& t) { writeText(t, j.dump(2) + "\n"); });
    }
    files.commit();
    return 0;
}

int runPhantom(const VolumeCommand::Options& o, const Logger& log) {
    const std::string ext = extensionOf(o.output);
    if (ext != ".nrrd") throw UsageError(fmt::format("{}: volume phantom writes .nrrd", o.output));
    OutputSet files({}, o.force);
    const fs::path temp = files.add(o.output);
    const auto t0 = Clock::now();
    const Volume v = makeHeadPhantom(o.phantomParams);
    files.write(temp, [&](const fs::path& t) { writeNrrd(t, v, !o.raw); });
    files.commit();
    log.info("volume phantom: {}³ samples of a {} (HU, {:.3g} mm voxels) in {:.1f} s", v.size.x,
             o.phantomParams.kind == PhantomKind::Head ? "CT head" : "gyroid",
             v.toWorld.spacing().x, seconds(t0));
    return 0;
}

} // namespace

VolumeCommand::VolumeCommand(CLI::App& app) : m(std::make_unique<Options>()) {
    Options& o = *m;
    o.volume = app.add_subcommand(
        "volume", "Scan and simulation volumes: NRRD or raw + JSON sidecar; statistics and "
                  "isosurfaces");
    o.volume->require_subcommand(1);
    o.volume->footer("Volumes: NRRD (.nrrd with the data attached, .nhdr with a data file; raw, "
                     "gzip, ascii or hex encodings; int8 … float64), or raw samples with a JSON "
                     "sidecar FILE.json: {\"sizes\": [X, Y, Z], \"type\": \"uint16\", "
                     "\"endian\": \"little\", \"spacing\": [SX, SY, SZ]}.");

    o.info = o.volume->add_subcommand(
        "info", "Sizes, spacing, voxel-to-world transform, sample type, value range and "
                "percentiles of a volume");
    o.info->add_option("VOLUME", o.input, "Volume file")->required();
    o.info->add_flag("--json", o.json, "Print JSON instead of text");

    o.iso = o.volume->add_subcommand(
        "iso", "Isosurface by Flying Edges (marching cubes' surface, parallel over rows), in "
               "world coordinates, to PLY or glTF; optionally with per-vertex ambient occlusion");
    o.iso->add_option("VOLUME", o.input, "Volume file")->required();
    o.iso
        ->add_option("--value", o.value,
                     "Iso value in the volume's units (inside is value ≥ it: bone in a CT), or "
                     "pN for the N-th percentile (1 5 25 50 75 95 99)")
        ->required();
    o.iso->add_option("-o,--output", o.output, "Mesh file: .ply, .gltf or .glb")->required();
    addChoice<IsoTopology>(o.iso, "--topology", o.topology, kIsoTopologyNames,
                           "Ambiguous faces: classic (marching cubes' separated corners) or "
                           "asymptotic (the asymptotic decider, MC33's face test)");
    o.iso->add_flag("--no-normals", o.noNormals, "Leave out the gradient normals");
    o.iso->add_option("--ao", o.aoSamples,
                      "Bake ambient occlusion into the vertices: this many rays each (0 = none; "
                      "64 is a good start)");
    o.iso
        ->add_option("--ao-distance", o.aoDistance,
                     "AO rays' length: a distance in world units, local (10% of the surface's "
                     "bounding radius) or inf")
        ->capture_default_str();
    o.iso->add_option("--stats-json", o.statsJson, "Write counts, area and timings as JSON");
    o.iso->add_option("--threads", o.threads,
                      "Worker threads (0 = all cores); the mesh is the "
                      "same for any count");
    o.iso->add_flag("--ascii", o.ascii, "ASCII PLY instead of binary");
    o.iso->add_flag("--progress", o.progress, "Always draw the AO progress bar");
    o.iso->add_flag("-f,--force", o.force, "Allow replacing an input file");
    o.iso->footer("Examples:\n  chiaro volume iso ct.nrrd --value 300 -o bone.ply\n"
                  "  chiaro volume iso ct.nrrd --value p95 --ao 64 -o bone.glb "
                  "--stats-json bone.json");

    o.phantom = o.volume->add_subcommand(
        "phantom", "Writes a CT-like head phantom in Hounsfield units (skin, skull, brain, jaw, "
                   "spine; partial volume and scanner noise) as NRRD: test data made here");
    o.phantom->add_option("-o,--output", o.output, "NRRD file to write")->required();
    addChoice<PhantomKind>(o.phantom, "--kind", o.phantomParams.kind, kPhantomKindNames,
                           "head (the CT head) or gyroid (a dense test field for benchmarks)");
    o.phantom
        ->add_option("--size", o.phantomParams.size,
                     "Samples along each axis (16..1024) "
                     "over a 240 mm field of view")
        ->capture_default_str();
    o.phantom
        ->add_option("--noise", o.phantomParams.noise,
                     "Scanner noise, HU (standard "
                     "deviation)")
        ->capture_default_str();
    o.phantom->add_option("--seed", o.phantomParams.seed, "Seed of the noise")
        ->capture_default_str();
    o.phantom->add_flag("--raw", o.raw, "Raw encoding instead of gzip");
    o.phantom->add_flag("-f,--force", o.force, "Allow replacing an existing file");
}

VolumeCommand::~VolumeCommand() = default;

bool VolumeCommand::selected() const {
    return m->volume->parsed();
}

int VolumeCommand::run(const Logger& log, bool quiet) const {
    if (m->threads < 0 || m->threads > 1024) throw UsageError("--threads must be within 0..1024");
    std::optional<tbb::global_control> limit;
    if (m->threads > 0)
        limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(m->threads));
    if (m->info->parsed()) return runInfo(*m);
    if (m->phantom->parsed()) return runPhantom(*m, log);
    return runIso(*m, log, quiet);
}

} // namespace chiaro::cli
