#include "volume_command.h"

#include "chiaro/ao/embree.h"
#include "chiaro/ao/raytraced.h"
#include "chiaro/core/error.h"
#include "chiaro/core/progress.h"
#include "chiaro/gpu/context.h"
#include "chiaro/io/image_io.h"
#include "chiaro/io/mesh_export.h"
#include "chiaro/render/passes/volume/volume_pass.h"
#include "chiaro/render/renderer.h"
#include "chiaro/scene/ply_reader.h"
#include "chiaro/scene/surfel.h"
#include "chiaro/volume/isosurface.h"
#include "chiaro/volume/openvdb_io.h"
#include "chiaro/volume/phantom.h"
#include "chiaro/volume/volume_io.h"
#include "chiaro/volume/volume_scene.h"
#include "cli_util.h"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <glm/trigonometric.hpp>
#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>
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
    CLI::App* render = nullptr;
    CLI::App* splat = nullptr;
    std::string meshOut;
    float overlap = 2.0f;
    std::string transfer = "ct-bone", size = "960x720", eye, target, up, hdrOut;
    float fov = 35, scale = 0.001f, sunLux = 60000, ambient = 600, sunAzimuth = 35,
          sunElevation = 40;
    VolumeRenderSettings dvr;
    std::optional<float> ev100;
    PhantomParams phantomParams;
    bool raw = false;
    std::string input, output, statsJson, value, aoDistance = "local", grid, inside = "auto";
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
    std::vector<VdbGridInfo> vdbGrids; // an OpenVDB file's, from the same read
    const Volume v = readVolume(o.input, {.grid = o.grid, .vdbGrids = &vdbGrids});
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
        if (!v.name.empty()) {
            j["grid"] = v.name;
            json grids = json::array();
            for (const auto& g : vdbGrids)
                grids.push_back({{"name", g.name},
                                 {"value_type", g.valueType},
                                 {"class", g.gridClass},
                                 {"active_voxels", g.activeVoxels},
                                 {"active_min", {g.activeMin.x, g.activeMin.y, g.activeMin.z}},
                                 {"active_max", {g.activeMax.x, g.activeMax.y, g.activeMax.z}},
                                 {"readable", g.readable}});
            j["grids"] = grids;
        }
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
    if (!v.name.empty()) {
        std::cout << fmt::format("  grid '{}' made dense over its active voxels' box (+1 "
                                 "voxel each side); the file's grids:\n",
                                 v.name);
        for (const auto& g : vdbGrids)
            std::cout << fmt::format("    {:<16} {:<7} {:<11} {} active voxels in [{} {} {}] .. "
                                     "[{} {} {}]{}\n",
                                     g.name, g.valueType, g.gridClass, g.activeVoxels,
                                     g.activeMin.x, g.activeMin.y, g.activeMin.z, g.activeMax.x,
                                     g.activeMax.y, g.activeMax.z,
                                     g.readable ? "" : "  (not scalar: not read)");
    }
    return 0;
}

/// The iso value: a number, or "pN" for the N-th percentile of the samples.
float isoValue(const std::string& text, const Volume& v, const Logger& log) {
    if (text.empty() || (text[0] != 'p' && text[0] != 'P'))
        return float(parseNumber("--value", text));
    const double p = parseNumber("--value", text.substr(1));
    for (const auto& e : volumeStats(v).percentiles)
        if (e.p == p) {
            log.info("--value {} is {:.6g}", text, e.value);
            return e.value;
        }
    throw UsageError(fmt::format("--value pN: N must be one of 1 5 25 50 75 95 99 (got {})", p));
}

/// --inside: auto is below for signed distances (OpenVDB level sets), above otherwise.
bool insideBelow(const std::string& inside, const Volume& v) {
    return inside == "below" || (inside == "auto" && v.signedDistance);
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
    const Volume v = readVolume(o.input, {o.grid});
    const double readSeconds = seconds(t0);
    IsosurfaceParams p;
    p.value = isoValue(o.value, v, log);
    p.topology = o.topology;
    p.normals = !o.noNormals;
    p.insideBelow = insideBelow(o.inside, v);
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
                  {"inside", p.insideBelow ? "below" : "above"},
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

TransferFunction transferOf(const std::string& spec) {
    for (const auto& n : transferPresetNames())
        if (spec == n) return transferPreset(n);
    if (extensionOf(spec) == ".json") return readTransferFunction(spec);
    std::string names;
    for (const auto& n : transferPresetNames()) names += (names.empty() ? "" : ", ") + n;
    throw UsageError(fmt::format("--transfer {}: a preset ({}) or a .json file", spec, names));
}

/// What `volume render` and `volume splat` see the volume with: the camera (in front of a
/// scan, framing its box), the sun and the options (no adaptation, no bloom, an exposure for
/// the subject rather than the dark background).
struct Studio {
    Camera camera;
    std::optional<Light> sun;
    render::RenderOptions options;
};

/// `box` (in the scene's units) framed from the front: medical volumes (LPS, z superior) are
/// seen from −y (anterior) with z up; with another up (`--up`, or `defaultUp`: y for a PLY
/// point cloud) from x × up, a little from the right and above.
Studio studio(const VolumeCommand::Options& o, const Bounds& box, int width, int height,
              glm::vec3 defaultUp = glm::vec3(0, 0, 1)) {
    Studio st;
    Camera& cam = st.camera;
    cam.width = width;
    cam.height = height;
    cam.fovYDegrees = o.fov;
    cam.up = o.up.empty() ? defaultUp : [&] {
        const auto u = parseVec3("--up", o.up);
        return glm::vec3(u[0], u[1], u[2]);
    }();
    if (!(glm::length(cam.up) > 0)) throw UsageError("--up must not be zero");
    cam.target = box.centre();
    if (!o.target.empty()) {
        const auto t = parseVec3("--target", o.target);
        cam.target = {t[0], t[1], t[2]};
    }
    const float distance = box.radius() / std::tan(glm::radians(0.5f * o.fov)) * 1.05f;
    const glm::vec3 up = glm::normalize(cam.up);
    const glm::vec3 side = std::abs(up.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
    const glm::vec3 front = glm::normalize(glm::cross(side, up)); // −y for z up
    cam.eye = cam.target + distance * glm::normalize(0.25f * side + front + 0.2f * up);
    if (!o.eye.empty()) {
        const auto e = parseVec3("--eye", o.eye);
        cam.eye = {e[0], e[1], e[2]};
    }
    // The sun: azimuth about the camera's up from the camera's direction, elevation above.
    {
        const glm::vec3 up = glm::normalize(cam.up);
        glm::vec3 fwd = cam.target - cam.eye;
        fwd = glm::normalize(fwd - up * glm::dot(fwd, up));
        const glm::vec3 right = glm::cross(fwd, up);
        const float az = glm::radians(o.sunAzimuth), el = glm::radians(o.sunElevation);
        const glm::vec3 toSun =
            std::cos(el) * (-std::cos(az) * fwd - std::sin(az) * right) + std::sin(el) * up;
        Light sun;
        sun.type = Light::Type::Directional;
        sun.direction = -glm::normalize(toSun);
        sun.intensity = o.sunLux;
        if (o.sunLux > 0) st.sun = sun;
    }
    render::RenderOptions& ro = st.options;
    ro.width = width;
    ro.height = height;
    ro.adaptation = false;
    ro.bloom = false;
    ro.shadows.enabled = false;
    // Exposed for the volume, not the frame (mostly background): middle grey at an eighth
    // of a white Lambertian surface facing the sun under the sky.
    ro.ev100 = o.ev100
                   ? *o.ev100
                   : std::log2(0.125 * (o.sunLux / std::numbers::pi + o.ambient) * 100.0 / 12.5);

    return st;
}

int runRender(const VolumeCommand::Options& o, const Logger& log) {
    const std::string ext = extensionOf(o.output);
    if (ext != ".png" && ext != ".jpg" && ext != ".tif")
        throw UsageError(fmt::format("{}: volume render writes .png, .jpg or .tif", o.output));
    const auto [width, height] = parseSize("--size", o.size);
    if (!(o.scale > 0 && std::isfinite(o.scale))) throw UsageError("--scale must be positive");
    if (!(o.fov > 1 && o.fov < 170)) throw UsageError("--fov must be within 1..170 degrees");
    o.dvr.validate();
    TransferFunction tf = transferOf(o.transfer); // checked before the volume is read
    std::vector<fs::path> outputs = {o.output};
    if (!o.hdrOut.empty()) outputs.push_back(o.hdrOut);
    if (!o.statsJson.empty()) outputs.push_back(o.statsJson);
    std::vector<fs::path> inputs = {o.input};
    if (extensionOf(o.transfer) == ".json") inputs.push_back(o.transfer);
    OutputSet files(inputs, o.force);
    std::vector<fs::path> temp;
    for (const auto& out : outputs) temp.push_back(files.add(out));

    auto vs = std::make_shared<VolumeScene>();
    const auto t0 = Clock::now();
    vs->volume = readVolume(o.input, {o.grid});
    const VolumeStats stats = volumeStats(vs->volume);
    vs->transfer = tf.resolved(stats);
    vs->worldScale = o.scale;
    vs->settings = o.dvr;
    const double readSeconds = seconds(t0);

    // The scene: the volume, a sun and a sky's ambient, a dark background.
    RenderScene scene;
    scene.name = fs::path(o.input).filename().string();
    scene.volume = vs;
    scene.ambient = glm::vec3(o.ambient);
    scene.background = glm::vec3(0.02f * o.ambient);
    const Studio st = studio(o, volumeBounds(vs->volume, o.scale), width, height);
    if (st.sun) scene.lights.push_back(*st.sun);
    const Camera& cam = st.camera;
    const render::RenderOptions& ro = st.options;

    gpu::EglContext context;
    render::Renderer renderer(scene, ro);
    if (const std::size_t bad = renderer.volume()->nonFiniteSamples())
        log.warn("{}: {} NaN or infinite samples drawn as the transfer function's lowest value",
                 o.input, bad);
    const auto t1 = Clock::now();
    renderer.render(cam, 0, true);
    context.check("rendering the volume");
    files.write(temp[0], [&](const fs::path& t) { writeEncoded(t, renderer.readDisplay(), {}); });
    const double renderSeconds = seconds(t1);
    if (!o.hdrOut.empty())
        files.write(temp[1], [&](const fs::path& t) { writeImage(t, renderer.readHdr()); });
    double volumeMs = 0, frameMs = 0;
    if (!o.statsJson.empty()) {
        // GPU timers answer a few frames late: render until the first frame's are in.
        for (int f = 0; f < 4; ++f) renderer.render(cam, 0, false);
        for (const auto& e : renderer.passTimes()) {
            frameMs += e.depth == 0 ? e.ms : 0.0;
            if (e.name == "volume") volumeMs = e.ms;
        }
    }
    log.info(
        "volume render: {} with {} ({} steps of {:.3g} mm at most) in {:.2f} s (read {:.2f} s)",
        o.output, vs->transfer.name, o.dvr.maxSteps, renderer.volume()->lastParams().step / o.scale,
        renderSeconds, readSeconds);
    if (!o.statsJson.empty()) {
        json j = {{"file", o.input},
                  {"transfer", vs->transfer.name},
                  {"width", width},
                  {"height", height},
                  {"step", renderer.volume()->lastParams().step},
                  {"gpu", context.info().renderer},
                  {"volume_ms", volumeMs},
                  {"empty_bricks", renderer.volume()->emptyBrickShare()},
                  {"light_ms", renderer.volume()->lightMilliseconds()},
                  {"preintegrated", o.dvr.preintegrate},
                  {"frame_ms", frameMs},
                  {"read_seconds", readSeconds},
                  {"render_seconds", renderSeconds}};
        files.write(temp.back(), [&](const fs::path& t) { writeText(t, j.dump(2) + "\n"); });
    }
    files.commit();
    return 0;
}

int runSplat(const VolumeCommand::Options& o, const Logger& log) {
    for (const std::string& out : {o.output, o.meshOut}) {
        if (out.empty()) continue;
        const std::string ext = extensionOf(out);
        if (ext != ".png" && ext != ".jpg" && ext != ".tif")
            throw UsageError(fmt::format("{}: volume splat writes .png, .jpg or .tif", out));
    }
    const auto [width, height] = parseSize("--size", o.size);
    if (!(o.scale > 0 && std::isfinite(o.scale))) throw UsageError("--scale must be positive");
    if (!(o.overlap > 0 && o.overlap <= 8)) throw UsageError("--overlap must be within (0, 8]");
    std::vector<fs::path> outputs = {o.output};
    if (!o.meshOut.empty()) outputs.push_back(o.meshOut);
    if (!o.statsJson.empty()) outputs.push_back(o.statsJson);
    OutputSet files({o.input}, o.force);
    std::vector<fs::path> temp;
    for (const auto& out : outputs) temp.push_back(files.add(out));

    // The surfels: an isosurface's vertices, a PLY mesh's, or a PLY point cloud's points.
    Mesh mesh;
    std::vector<Surfel> surfels;
    json stats = {{"file", o.input}, {"overlap", o.overlap}};
    const glm::vec3 albedo(0.92f, 0.86f, 0.74f);
    const bool ply = extensionOf(o.input) == ".ply";
    Bounds box;
    if (ply) {
        if (!o.value.empty()) throw UsageError("--value: a PLY file is drawn as it is");
        if (!o.grid.empty()) throw UsageError("--grid: a PLY file has no grids");
        PlyReport report;
        mesh = readPly(o.input, std::size_t(1) << 31, &report);
        if (!mesh.triangles.empty()) {
            if (!mesh.hasNormals()) computeNormals(mesh);
            stats["source"] = "mesh";
        } else {
            if (!o.meshOut.empty())
                throw UsageError(fmt::format("--mesh-out: {} is a point cloud, with no faces "
                                             "to draw",
                                             o.input));
            SurfelCloudReport cloud;
            surfels = readSurfelCloud(o.input, albedo, o.overlap, &cloud);
            log.info("volume splat: {} of {} points as surfels ({} dropped), radii {}, colours {}",
                     surfels.size(), cloud.points, cloud.dropped,
                     cloud.radii ? "from the file" : "from 8 neighbours",
                     cloud.colours ? "from the file" : "default");
            stats["source"] = "point cloud";
            stats["points"] = cloud.points;
            stats["dropped"] = cloud.dropped;
            stats["radii_from_file"] = cloud.radii;
            stats["colours_from_file"] = cloud.colours;
            for (Surfel& x : surfels) {
                x.position *= o.scale;
                x.radius *= o.scale;
                box.lo = glm::min(box.lo, x.position - x.radius);
                box.hi = glm::max(box.hi, x.position + x.radius);
            }
        }
    } else {
        if (o.value.empty()) throw UsageError("--value is required for a volume");
        const Volume v = readVolume(o.input, {o.grid});
        IsosurfaceParams p;
        p.value = isoValue(o.value, v, log);
        p.insideBelow = v.signedDistance;
        mesh = extractIsosurface(v, p);
        if (mesh.triangles.empty())
            throw UsageError(fmt::format("--value {}: no isosurface", p.value));
        stats["source"] = "isosurface";
        stats["value"] = p.value;
    }
    if (!mesh.triangles.empty()) {
        for (auto& x : mesh.positions) x *= o.scale; // to metres, as the renderer's scene
        surfels = surfelsFromMesh(mesh, albedo, o.overlap);
        box = mesh.bounds();
        stats["triangles"] = mesh.triangleCount();
    }
    stats["surfels"] = surfels.size();
    const Studio st = studio(o, box, width, height, ply ? glm::vec3(0, 1, 0) : glm::vec3(0, 0, 1));
    RenderScene base;
    base.name = fs::path(o.input).filename().string();
    base.ambient = glm::vec3(o.ambient);
    base.background = glm::vec3(0.02f * o.ambient);
    if (st.sun) base.lights.push_back(*st.sun);
    gpu::EglContext context;
    const auto draw = [&](const RenderScene& scene, const fs::path& out) {
        render::Renderer r(scene, st.options);
        r.render(st.camera, 0, true);
        context.check("rendering the surfels");
        files.write(out, [&](const fs::path& t) { writeEncoded(t, r.readDisplay(), {}); });
        return r.readHdr();
    };
    RenderScene splats = base;
    splats.surfels = surfels;
    const Image a = draw(splats, temp[0]);
    if (!o.meshOut.empty()) {
        RenderScene meshed = base;
        Material m;
        m.baseColor = albedo;
        m.roughness = 0.7f;
        meshed.objects.push_back({std::move(mesh), m, glm::mat4(1.0f)});
        const Image b = draw(meshed, temp[1]);
        // The splats against the mesh where both cover the pixel; holes where only the mesh.
        double sum = 0, sumSq = 0, sumL = 0;
        std::size_t both = 0, holes = 0;
        for (int y = 0; y < a.height(); ++y)
            for (int x = 0; x < a.width(); ++x) {
                const float la = a.at(x, y, 1), lb = b.at(x, y, 1);
                const bool ca = la > base.background.y * 1.001f,
                           cb = lb > base.background.y * 1.001f;
                if (cb && !ca) ++holes;
                if (!(ca && cb)) continue;
                ++both;
                sum += std::abs(la - lb);
                sumSq += double(la - lb) * (la - lb);
                sumL += lb;
            }
        const double meanL = both ? sumL / double(both) : 1.0;
        stats["compared_pixels"] = both;
        stats["mesh_only_pixels"] = holes;
        stats["mean_abs_error"] = both ? sum / double(both) / meanL : 0.0;
        stats["rms_error"] = both ? std::sqrt(sumSq / double(both)) / meanL : 0.0;
        log.info("volume splat: {} surfels vs {} triangles: luminance error (of the mesh's "
                 "mean) {:.4f} mean, {:.4f} RMS over {} pixels; {} pixels only the mesh covers",
                 surfels.size(), stats["triangles"].get<std::size_t>(),
                 stats["mean_abs_error"].get<double>(), stats["rms_error"].get<double>(), both,
                 holes);
    }
    if (!o.statsJson.empty())
        files.write(temp.back(), [&](const fs::path& t) { writeText(t, stats.dump(2) + "\n"); });
    files.commit();
    return 0;
}

/// `--grid`, for every subcommand that reads a volume.
void addGridOption(CLI::App* command, std::string& grid) {
    command->add_option("--grid", grid,
                        "The grid of an OpenVDB file (default: density, else its first scalar "
                        "grid)");
}

} // namespace

VolumeCommand::VolumeCommand(CLI::App& app) : m(std::make_unique<Options>()) {
    Options& o = *m;
    o.volume = app.add_subcommand(
        "volume", "Scan and simulation volumes (NRRD, DICOM, OpenVDB, raw + JSON sidecar): "
                  "statistics, isosurfaces, direct volume rendering, surfels");
    o.volume->require_subcommand(1);
    o.volume->footer("Volumes: NRRD (.nrrd with the data attached, .nhdr with a data file; raw, "
                     "gzip, ascii or hex encodings; int8 … float64), a DICOM file or a folder of "
                     "DICOM slices (one series), an OpenVDB file (.vdb: one scalar grid, made "
                     "dense; --grid picks it), or raw samples with a JSON "
                     "sidecar FILE.json: {\"sizes\": [X, Y, Z], \"type\": \"uint16\", "
                     "\"endian\": \"little\", \"spacing\": [SX, SY, SZ]}.");

    o.info = o.volume->add_subcommand(
        "info", "Sizes, spacing, voxel-to-world transform, sample type, value range and "
                "percentiles of a volume");
    o.info->add_option("VOLUME", o.input, "Volume file")->required();
    addGridOption(o.info, o.grid);
    o.info->add_flag("--json", o.json, "Print JSON instead of text");

    o.iso = o.volume->add_subcommand(
        "iso", "Isosurface by Flying Edges (marching cubes' surface, parallel over rows), in "
               "world coordinates, to PLY or glTF; optionally with per-vertex ambient occlusion");
    o.iso->add_option("VOLUME", o.input, "Volume file")->required();
    addGridOption(o.iso, o.grid);
    o.iso
        ->add_option("--value", o.value,
                     "Iso value in the volume's units (inside is value ≥ it: bone in a CT; see "
                     "--inside), or "
                     "pN for the N-th percentile (1 5 25 50 75 95 99)")
        ->required();
    o.iso->add_option("-o,--output", o.output, "Mesh file: .ply, .gltf or .glb")->required();
    addChoice<IsoTopology>(o.iso, "--topology", o.topology, kIsoTopologyNames,
                           "Ambiguous cubes: classic (marching cubes' separated corners), "
                           "asymptotic (the asymptotic decider, MC33's face test) or mc33 "
                           "(that and MC33's interior test: tunnels through a cube)");
    o.iso->add_flag("--no-normals", o.noNormals, "Leave out the gradient normals");
    o.iso
        ->add_option("--inside", o.inside,
                     "Which side is inside (the normals point out of it): above the value "
                     "(densities, CT), below it (signed distances), or auto: below for an "
                     "OpenVDB level set, else above")
        ->capture_default_str()
        ->check(CLI::IsMember({"auto", "above", "below"}));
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

    o.render = o.volume->add_subcommand(
        "render", "Direct volume rendering on the GPU: the volume ray-marched through a transfer "
                  "function, lit by a sun and the sky in cd/m², exposed and tone-mapped as "
                  "`chiaro render` does");
    o.render->add_option("VOLUME", o.input, "Volume file")->required();
    addGridOption(o.render, o.grid);
    o.render
        ->add_option("--transfer", o.transfer,
                     fmt::format("Transfer function: a preset ({}) or a .json file of control "
                                 "points {{value, color, opacity per unit distance}}, with an "
                                 "optional \"gradient opacity\" and triangle \"widgets\" over "
                                 "value × |∇v| (docs/volume.md)",
                                 fmt::join(transferPresetNames(), ", ")))
        ->capture_default_str();
    o.render->add_option("-o,--output", o.output, "Image: .png, .jpg or .tif")->required();
    o.render->add_option("--size", o.size, "Image size WxH")->capture_default_str();
    o.render->add_option("--eye", o.eye,
                         "Camera position x,y,z in metres (default: in front, "
                         "framing the volume)");
    o.render->add_option("--target", o.target, "Point looked at (default: the volume's centre)");
    o.render->add_option("--up", o.up, "Up vector (default 0,0,1: a scan's superior axis)");
    o.render->add_option("--fov", o.fov, "Vertical field of view, degrees")->capture_default_str();
    o.render
        ->add_option("--scale", o.scale,
                     "Metres per unit of the volume's world (0.001: "
                     "millimetres)")
        ->capture_default_str();
    o.render
        ->add_option("--step", o.dvr.step,
                     "The march's step in metres (0: half the finest "
                     "voxel spacing)")
        ->capture_default_str();
    o.render->add_option("--max-steps", o.dvr.maxSteps, "Steps a ray at most")
        ->capture_default_str();
    o.render->add_flag_callback(
        "--no-jitter", [&o] { o.dvr.jitter = false; },
        "Start every ray at the box (no per-pixel "
        "offset: slab artefacts at coarse steps)");
    o.render->add_flag_callback(
        "--no-shading", [&o] { o.dvr.shading = false; },
        "Emission only: albedo × the sky's ambient");
    o.render->add_flag_callback(
        "--no-preintegration", [&o] { o.dvr.preintegrate = false; },
        "One sample a step (jittered) instead of pre-integrated segments");
    o.render->add_flag_callback(
        "--no-shadows", [&o] { o.dvr.shadows = false; }, "No volumetric shadows from the sun");
    o.render->add_flag_callback(
        "--no-volume-ao", [&o] { o.dvr.ambientOcclusion = false; },
        "No local ambient occlusion of the sky's light");
    o.render
        ->add_option("--ao-radius", o.dvr.aoRadius,
                     "Local ambient occlusion's radius, metres (0: 12 voxels)")
        ->capture_default_str();
    o.render
        ->add_option("--brick-size", o.dvr.brickSize,
                     "Empty-space skipping: cells a brick side (0: off)")
        ->capture_default_str();
    o.render->add_option("--sun", o.sunLux, "The sun's illuminance, lux (0: none)")
        ->capture_default_str();
    o.render->add_option("--sun-azimuth", o.sunAzimuth, "The sun's azimuth from the view, degrees")
        ->capture_default_str();
    o.render->add_option("--sun-elevation", o.sunElevation, "The sun's elevation, degrees")
        ->capture_default_str();
    o.render->add_option("--ambient", o.ambient, "The sky's ambient radiance, cd/m²")
        ->capture_default_str();
    o.render->add_option("--ev100", o.ev100,
                         "Exposure (EV at ISO 100); default: middle grey at a "
                         "quarter of a white surface's luminance in the sun");
    o.render->add_option("--hdr-out", o.hdrOut, "Also write the frame in cd/m² (.exr, .pfm, .hdr)");
    o.render->add_option("--stats-json", o.statsJson,
                         "Write the pass's GPU time and settings as JSON");
    o.render->add_flag("-f,--force", o.force, "Allow replacing an input file");
    o.render->footer("Examples:\n  chiaro volume render head.nrrd --transfer ct-skin -o head.png\n"
                     "  chiaro volume render mri.nrrd --transfer mri --size 1920x1080 -o mri.png");
    addSplat();
}

VolumeCommand::~VolumeCommand() = default;

void VolumeCommand::addSplat() {
    Options& o = *m;
    o.splat = o.volume->add_subcommand(
        "splat", "Surfel rendering: an isosurface's vertices, a PLY mesh's, or a PLY point "
                 "cloud's points as surfels (oriented disks), splatted into the renderer's "
                 "G-buffer with Gaussian kernels, a visibility pass and normalisation; "
                 "optionally the mesh beside them, compared");
    o.splat
        ->add_option("INPUT", o.input,
                     "Volume file (with --value), or a .ply: a mesh (its vertices become "
                     "surfels) or a point cloud (x y z, nx ny nz; radius and red green blue "
                     "if it has them, else radii from 8 neighbours)")
        ->required();
    addGridOption(o.splat, o.grid);
    o.splat->add_option("--value", o.value,
                        "Iso value, or pN for a percentile (volumes; required for them)");
    o.splat->add_option("--up", o.up,
                        "Up vector (default 0,0,1 for a volume: a scan's superior axis; 0,1,0 "
                        "for a PLY)");
    o.splat->add_option("-o,--output", o.output, "Image of the surfels: .png, .jpg or .tif")
        ->required();
    o.splat->add_option("--mesh-out", o.meshOut,
                        "Also render the mesh the surfels come from, and compare");
    o.splat
        ->add_option("--overlap", o.overlap,
                     "Surfel radius over the radius of its vertex's area (or point's share of "
                     "its neighbours' disk)")
        ->capture_default_str();
    o.splat->add_option("--size", o.size, "Image size WxH")->capture_default_str();
    o.splat->add_option("--scale", o.scale, "Metres per unit of the volume's (or PLY's) world")
        ->capture_default_str();
    o.splat->add_option("--sun", o.sunLux, "The sun's illuminance, lux")->capture_default_str();
    o.splat->add_option("--ambient", o.ambient, "The sky's ambient radiance, cd/m²")
        ->capture_default_str();
    o.splat->add_option("--stats-json", o.statsJson, "Write the counts and the comparison as JSON");
    o.splat->add_flag("-f,--force", o.force, "Allow replacing an input file");
}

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
    if (m->render->parsed()) return runRender(*m, log);
    if (m->splat->parsed()) return runSplat(*m, log);
    return runIso(*m, log, quiet);
}

} // namespace chiaro::cli
