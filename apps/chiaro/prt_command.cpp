#include "prt_command.h"

#include "chiaro/ao/prt.h"
#include "chiaro/core/error.h"
#include "chiaro/core/progress.h"
#include "chiaro/env/environment.h"
#include "chiaro/env/sh.h"
#include "chiaro/env/sky.h"
#include "chiaro/gpu/context.h"
#include "chiaro/io/exr.h"
#include "chiaro/io/image_io.h"
#include "chiaro/io/mesh_export.h"
#include "chiaro/render/prt_eval.h"
#include "chiaro/render/prt_render.h"
#include "chiaro/scene/ply_reader.h"
#include "chiaro/tonemap/operators.h"
#include "cli_util.h"
#include "mesh_argument.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <tbb/global_control.h>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace chiaro::cli {

struct PrtCommand::Options {
    CLI::App* prt = nullptr;
    CLI::App* bake = nullptr;
    CLI::App* render = nullptr;
    CLI::App* eval = nullptr;
    std::string orders = "3,4";
    int referenceSamples = 4096;
    std::string input, output, statsJson;
    bool force = false, progress = false;
    int threads = 0;
    // bake
    PrtParams params;
    bool unshadowed = false, ascii = false, recomputeNormals = false, allowExternalFiles = false;
    std::string maxDistance = "inf";
    float crease = 180.0f;
    TexelBakeParams texel{512, 4, false}; ///< an .exr bake: the maps' size and padding
    std::string mesh;                     ///< prt render of maps: the mesh they belong to
    // render
    std::string environment = "sky", size = "960x540", eye, target, op = "aces", hdrOut, albedo;
    std::string metering = "mesh"; ///< prt render: what the exposure is measured on
    double nits = 0, exposure = 0;
    float rotate = 0, fov = 40.0f;
    int frames = 1;
};

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
}

ProgressMode progressMode(const PrtCommand::Options& o, bool quiet) {
    return quiet ? ProgressMode::Never : (o.progress ? ProgressMode::Always : ProgressMode::Auto);
}

std::string kindOf(const PrtParams& p) {
    return !p.shadowed ? "unshadowed" : p.bounces > 0 ? "interreflected" : "shadowed";
}

/// The header comments of a bake: one machine-readable line (key=value), then the basis.
std::vector<std::string> bakeComments(const PrtParams& p) {
    const int n = p.coefficients();
    return {
        fmt::format("chiaro prt order={} kind={} samples={} bounces={} albedo={} max_distance={}",
                    p.order, kindOf(p), p.samples, p.bounces, p.albedo,
                    std::isfinite(p.maxDistance) ? fmt::format("{}", p.maxDistance) : "inf"),
        fmt::format("t0..t{}: diffuse transfer T_i = integral of Y_i(w) V(w) max(0, n.w) dw; "
                    "irradiance E = sum_i L_i t_i for environment radiance coefficients L_i",
                    n - 1),
        "basis: real orthonormal spherical harmonics on this file's x y z (+y up), index "
        "i = l(l+1)+m: Y0 = 0.282095, Y1..Y3 = 0.488603 (y, z, x), Y4..Y8 = 1.092548 xy, "
        "1.092548 yz, 0.315392 (3z^2-1), 1.092548 xz, 0.546274 (x^2-y^2); Y9..Y15 = "
        "0.590044 y (3x^2-y^2), 2.890611 xyz, 0.457046 y (5z^2-1), 0.373176 z (5z^2-3), "
        "0.457046 x (5z^2-1), 1.445306 z (x^2-y^2), 0.590044 x (x^2-3y^2)",
    };
}

/// The key=value pairs of a bake's "chiaro prt" comment (empty when there is none).
std::map<std::string, std::string> bakeInfo(const std::vector<std::string>& comments) {
    std::map<std::string, std::string> info;
    for (const std::string& c : comments) {
        if (c.rfind("chiaro prt ", 0) != 0) continue;
        std::istringstream words(c.substr(11));
        std::string w;
        while (words >> w)
            if (const auto eq = w.find('='); eq != std::string::npos)
                info[w.substr(0, eq)] = w.substr(eq + 1);
    }
    return info;
}

/// The bake's parameters from the options, checked; "local" max distance is resolved once
/// the mesh is read (resolveMaxDistance).
PrtParams bakeParams(const PrtCommand::Options& o) {
    if (o.unshadowed && o.maxDistance != "inf")
        throw UsageError("--max-distance limits the occluders: the unshadowed transfer has none");
    PrtParams p = o.params;
    p.shadowed = !o.unshadowed;
    if (o.maxDistance != "inf" && o.maxDistance != "local")
        p.maxDistance = float(parseNumber("--max-distance", o.maxDistance));
    p.validate();
    return p;
}
void resolveMaxDistance(const PrtCommand::Options& o, const Mesh& mesh, PrtParams& p) {
    if (o.maxDistance == "local") p.maxDistance = localAoDistance(mesh.bounds());
}
ImportOptions importOptions(const PrtCommand::Options& o) {
    ImportOptions io;
    io.creaseDegrees = o.crease;
    io.recomputeNormals = o.recomputeNormals;
    io.allowExternalFiles = o.allowExternalFiles;
    return io;
}

/// The transfer maps' file: channels T0..T15 (float), the bake's header as attributes.
constexpr const char* kPrtHeaderAttribute = "chiaroPrt";

int runBake(const PrtCommand::Options& o, const Logger& log, bool quiet) {
    const std::string ext = extensionOf(o.output);
    if (ext != ".ply" && ext != ".gltf" && ext != ".glb" && ext != ".exr")
        throw UsageError(fmt::format("{}: prt bake writes .ply, .gltf or .glb (per vertex) or "
                                     ".exr (transfer maps per texel)",
                                     o.output));
    const bool texel = ext == ".exr";
    if (!texel && (o.bake->count("--resolution") || o.bake->count("--padding")))
        throw UsageError("--resolution and --padding are for transfer maps (-o MAPS.exr)");
    if (texel) o.texel.validate();
    PrtParams p = bakeParams(o); // every option checked before the mesh is read
    std::vector<fs::path> outputs = {o.output};
    if (!o.statsJson.empty()) outputs.push_back(o.statsJson);
    OutputSet files({o.input}, o.force);
    std::vector<fs::path> temp;
    for (const auto& out : outputs) temp.push_back(files.add(out));

    const Mesh mesh = loadMeshArgument(o.input, importOptions(o), log, files, [&](const Mesh& m) {
        if (texel && !m.hasUvs())
            throw IoError(o.input, "has no texture coordinates: transfer maps need UVs (bake "
                                   "per vertex to .ply instead)");
    });
    resolveMaxDistance(o, mesh, p);
    EmbreeDevice device;
    const EmbreeScene scene(device, mesh);
    ProgressBar bar("prt bake", 0, progressMode(o, quiet));
    const std::vector<std::string> comments = bakeComments(p);
    if (texel) {
        PrtMaps maps = bakePrtMaps(scene, mesh, p, o.texel, &bar);
        bar.finish();
        ExrChannels c;
        for (int k = 0; k < p.coefficients(); ++k) {
            c.names.push_back(fmt::format("T{:02d}", k)); // sorts in the file as it reads
            c.channels.push_back(std::move(maps.maps[std::size_t(k)]));
        }
        std::string header;
        for (const auto& line : comments) header += line + "\n";
        c.attributes[kPrtHeaderAttribute] = header;
        files.write(temp[0], [&](const fs::path& path) { writeExrChannels(path, c); });
        log.info("prt bake {}: order {} ({} maps of {}²), {}, {} texels, {:.3g} M rays in "
                 "{:.2f} s ({:.2f} Mrays/s)",
                 o.input, p.order, p.coefficients(), o.texel.resolution, kindOf(p),
                 maps.coveredTexels, double(maps.stats.rays) * 1e-6, maps.stats.seconds,
                 maps.stats.mraysPerSecond());
        if (!o.statsJson.empty()) {
            const json j = {{"mesh", o.input},
                            {"mode", "texel"},
                            {"order", p.order},
                            {"kind", kindOf(p)},
                            {"samples", p.samples},
                            {"bounces", p.bounces},
                            {"albedo", p.albedo},
                            {"resolution", o.texel.resolution},
                            {"padding", o.texel.padding},
                            {"texels", maps.coveredTexels},
                            {"rays", maps.stats.rays},
                            {"seconds", maps.stats.seconds}};
            files.write(temp[1], [&](const fs::path& path) { writeText(path, j.dump(2) + "\n"); });
        }
        files.commit();
        for (const auto& out : outputs) log.info("wrote {}", out.string());
        return 0;
    }
    const PrtBake b = bakePrt(scene, mesh, p, &bar);
    bar.finish();

    const VertexProperty t{"t", p.coefficients(), b.transfer};
    MeshExport view{mesh.positions, mesh.normals, {}, mesh.triangles, {}, {}, nullptr, {}, {}};
    view.extra = std::span<const VertexProperty>(&t, 1);
    view.comments = comments;
    files.write(temp[0], [&](const fs::path& path) {
        if (ext == ".ply")
            writePly(path, view, o.ascii ? PlyFormat::Ascii : PlyFormat::Binary);
        else
            writeGltf(path, view);
    });
    log.info("prt bake {}: order {} ({} coefficients), {}, {:.3g} M rays in {:.2f} s ({:.2f} "
             "Mrays/s); BVH build {:.0f} ms",
             o.input, p.order, p.coefficients(), kindOf(p), double(b.stats.rays) * 1e-6,
             b.stats.seconds, b.stats.mraysPerSecond(), scene.buildSeconds() * 1e3);
    if (!o.statsJson.empty()) {
        const json j = {
            {"mesh", o.input},
            {"order", p.order},
            {"coefficients", p.coefficients()},
            {"kind", kindOf(p)},
            {"samples", p.samples},
            {"bounces", p.bounces},
            {"albedo", p.albedo},
            {"max_distance", std::isfinite(p.maxDistance) ? json(p.maxDistance) : json("inf")},
            {"vertices", mesh.vertexCount()},
            {"triangles", mesh.triangleCount()},
            {"rays", b.stats.rays},
            {"seconds", b.stats.seconds},
            {"mrays_per_s", b.stats.mraysPerSecond()},
            {"bvh_build_seconds", scene.buildSeconds()}};
        files.write(temp[1], [&](const fs::path& path) { writeText(path, j.dump(2) + "\n"); });
    }
    files.commit();
    for (const auto& out : outputs) log.info("wrote {}", out.string());
    return 0;
}

/// --environment: a file (with --environment-nits-per-unit) or the sky without its sun.
Image loadEnvironmentArgument(const PrtCommand::Options& o, const CLI::App* command) {
    if (o.environment == "sky") return env::skyEquirect(env::SkyParams{}, 512, /*sunDisc=*/false);
    env::EnvironmentOptions eo;
    if (command->count("--environment-nits-per-unit")) eo.nitsPerUnit = o.nits;
    return env::loadEnvironment(o.environment, eo);
}

glm::vec3 parseAlbedo(const std::string& s) {
    const std::vector<float> v = parseList("--albedo", s);
    if (v.size() != 1 && v.size() != 3)
        throw UsageError("--albedo takes one value or three (R,G,B)");
    const glm::vec3 a = v.size() == 1 ? glm::vec3(v[0]) : glm::vec3(v[0], v[1], v[2]);
    for (int c = 0; c < 3; ++c)
        if (!(a[c] >= 0.0f && a[c] <= 1.0f)) throw UsageError("--albedo must be within 0..1");
    return a;
}

int runRender(const PrtCommand::Options& o, const Logger& log, bool quiet) {
    // Every option is checked before anything is read.
    if (o.frames < 1 || o.frames > 10000) throw UsageError("--frames must be within 1..10000");
    if (!(o.fov > 0.0f && o.fov < 180.0f))
        throw UsageError("--fov must be within (0, 180) degrees");
    if (!std::isfinite(o.rotate)) throw UsageError("--rotate must be a finite angle");
    const auto [width, height] = parseSize("--size", o.size);
    const Operator op = parseOperator(o.op);
    ToneMapSettings settings;
    settings.exposureEv = o.exposure;
    settings.validate(op);
    const WriteOptions wo;
    checkOutputFormat(o.output, wo);
    if (!o.hdrOut.empty() && extensionOf(o.hdrOut) != ".exr")
        throw UsageError(fmt::format("{}: --hdr-out writes .exr", o.hdrOut));
    std::optional<glm::vec3> eye, target, albedo;
    if (!o.eye.empty()) {
        const auto e = parseVec3("--eye", o.eye);
        eye = glm::vec3(e[0], e[1], e[2]);
    }
    if (!o.target.empty()) {
        const auto t = parseVec3("--target", o.target);
        target = glm::vec3(t[0], t[1], t[2]);
    }
    if (!o.albedo.empty()) albedo = parseAlbedo(o.albedo);
    std::vector<fs::path> outputs;
    for (int f = 0; f < o.frames; ++f) outputs.push_back(frameFileName(o.output, f, o.frames));
    if (!o.hdrOut.empty())
        for (int f = 0; f < o.frames; ++f) outputs.push_back(frameFileName(o.hdrOut, f, o.frames));
    if (!o.statsJson.empty()) outputs.push_back(o.statsJson);
    std::vector<fs::path> inputs = {o.input};
    if (o.environment != "sky") inputs.push_back(o.environment);
    OutputSet files(inputs, o.force);
    std::vector<fs::path> temp;
    for (const auto& out : outputs) temp.push_back(files.add(out));

    // The bake: its transfer vectors (or maps) and, from its header, how it was made.
    const auto t0 = Clock::now();
    PlyReport report;
    PlyVertexProperties transfer;
    transfer.prefix = "t";
    const bool perTexel = extensionOf(o.input) == ".exr";
    if (!perTexel && extensionOf(o.input) != ".ply")
        throw UsageError(fmt::format("{}: prt render reads a bake in PLY (chiaro prt bake MESH "
                                     "-o BAKE.ply) or transfer maps (-o MAPS.exr, with --mesh)",
                                     o.input));
    if (perTexel && o.mesh.empty())
        throw UsageError(fmt::format("{}: transfer maps need --mesh, the mesh they were baked "
                                     "for",
                                     o.input));
    if (!perTexel && !o.mesh.empty())
        throw UsageError("--mesh is for transfer maps (an .exr bake): a PLY bake is the mesh");
    std::optional<PrtMaps> maps;
    Mesh mesh;
    if (perTexel) {
        ExrChannels c = readExrChannels(o.input);
        const std::size_t n = c.channels.size();
        if (n != 9 && n != 16)
            throw IoError(o.input, fmt::format("has {} channels; transfer maps have 9 (order 3) "
                                               "or 16 (order 4), T00..",
                                               n));
        maps.emplace();
        maps->order = n == 9 ? 3 : 4;
        for (std::size_t k = 0; k < n; ++k) {
            if (c.names[k] != fmt::format("T{:02d}", k))
                throw IoError(o.input, fmt::format("channel '{}' where T{:02d} was expected",
                                                   c.names[k].substr(0, 16), k));
            for (std::size_t i = 0; i < c.channels[k].pixelCount(); ++i)
                if (!std::isfinite(c.channels[k].data()[i]))
                    throw IoError(o.input, "has a transfer value that is not finite");
            maps->maps.push_back(std::move(c.channels[k]));
        }
        std::istringstream lines(c.attributes[kPrtHeaderAttribute]);
        for (std::string line; std::getline(lines, line);) report.comments.push_back(line);
        OutputSet none({}, false);
        mesh = loadMeshArgument(o.mesh, ImportOptions{}, log, none, [&](const Mesh& m) {
            if (!m.hasUvs()) throw IoError(o.mesh, "has no texture coordinates for the maps");
        });
        transfer.count = int(n);
    } else {
        mesh = readPly(o.input, ImportOptions{}.maxTriangles, &report, &transfer);
    }
    if (transfer.count != 9 && transfer.count != 16)
        throw IoError(o.input, transfer.count == 0
                                   ? "has no PRT transfer (vertex properties t0..t8 or t0..t15): "
                                     "make one with chiaro prt bake"
                                   : fmt::format("has {} transfer properties t0..; a PRT bake has "
                                                 "9 (order 3) or 16 (order 4)",
                                                 transfer.count));
    const std::string meshFile = perTexel ? o.mesh : o.input;
    if (mesh.triangleCount() == 0) throw IoError(meshFile, "has no faces");
    for (float v : transfer.values)
        if (!std::isfinite(v)) throw IoError(o.input, "has a transfer value that is not finite");
    for (const glm::vec3& p : mesh.positions)
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw IoError(meshFile, "has a vertex position that is not finite");
    const int order = transfer.count == 9 ? 3 : 4;
    const auto info = bakeInfo(report.comments);
    if (!albedo) { // the bake's albedo: its interreflections were computed with it
        const auto a = info.find("albedo");
        float value = 0.8f;
        if (a != info.end()) {
            char* end = nullptr;
            value = std::strtof(a->second.c_str(), &end);
            if (end == a->second.c_str() || *end != '\0' || !(value >= 0.0f && value <= 1.0f))
                throw IoError(o.input, fmt::format("its header's albedo '{}' is not a number in "
                                                   "0..1 (give --albedo)",
                                                   a->second.substr(0, 32)));
        }
        albedo = glm::vec3(value);
    }
    const double readSeconds = seconds(t0);

    // The environment and its coefficients.
    const auto t1 = Clock::now();
    const Image equirect = loadEnvironmentArgument(o, o.render);
    const std::vector<glm::vec3> light = env::projectSh(equirect, order);
    // Logged once both inputs are read, so that a bad one is the only line of a failure.
    log.info("{}: {}, order {} ({}), read in {:.0f} ms", o.input,
             maps ? fmt::format("{}x{} transfer maps for {}", maps->maps[0].width(),
                                maps->maps[0].height(), o.mesh)
                  : fmt::format("{} vertices", mesh.vertexCount()),
             order, info.count("kind") ? info.at("kind") : "transfer", readSeconds * 1e3);
    log.info("{}: {}x{}, projected onto {} SH coefficients in {:.0f} ms", o.environment,
             equirect.width(), equirect.height(), order * order, seconds(t1) * 1e3);

    Camera camera = frameBounds(mesh.bounds(), width, height, o.fov);
    if (eye) camera.eye = *eye;
    if (target) camera.target = *target;
    camera.validate();

    gpu::EglContext context(gpu::ContextOptions{gpu::Platform::Auto, false});
    const render::PrtRenderer prt =
        maps ? render::PrtRenderer(mesh, *maps) : render::PrtRenderer(mesh, transfer.values, order);
    ProgressBar bar("prt render", std::uint64_t(o.frames), progressMode(o, quiet));
    json frames = json::array();
    std::optional<glsl::FrameLuminance> exposure; // the first frame's, held for the others
    for (int f = 0; f < o.frames; ++f) {
        const float degrees = o.rotate + 360.0f * float(f) / float(o.frames);
        const auto tr = Clock::now();
        const std::vector<glm::vec3> turned =
            env::ShRotation(env::rotationAboutY(degrees), order).apply(light);
        const double rotateSeconds = seconds(tr);
        const auto tg = Clock::now();
        const Image rgba = prt.render(camera, turned, *albedo);
        context.check("prt render");
        const double renderSeconds = seconds(tg);
        // The environment behind the mesh, turned as its coefficients were.
        Image hdr(width, height, 3);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const float* p = rgba.row(y) + 4 * x;
                glm::vec3 c(p[0], p[1], p[2]);
                if (p[3] < 1.0f) {
                    const glm::vec3 d =
                        camera.primaryRay(float(x) + 0.5f, float(y) + 0.5f).direction;
                    c +=
                        (1.0f - p[3]) *
                        env::sampleEquirect(equirect, env::turnAboutY(glm::normalize(d), -degrees));
                }
                hdr.setRgb(x, y, c);
            }
        if (!exposure && o.metering == "mesh") {
            // Spot metering on the subject: its pixels alone, so that a dark environment
            // around a lit mesh (a studio) does not push it into white.
            std::vector<glm::vec3> lit;
            for (int y = 0; y < height; ++y)
                for (int x = 0; x < width; ++x)
                    if (rgba.row(y)[4 * x + 3] >= 1.0f) lit.push_back(hdr.rgb(x, y));
            if (!lit.empty()) {
                Image subject(int(lit.size()), 1, 3);
                for (std::size_t i = 0; i < lit.size(); ++i) subject.setRgb(int(i), 0, lit[i]);
                exposure = frameLuminance(toneMap(subject, op, settings).stats);
            }
        }
        if (exposure) settings.frame = exposure;
        ToneMapResult r = toneMap(hdr, op, settings);
        if (!exposure) exposure = frameLuminance(r.stats);
        files.write(temp[std::size_t(f)],
                    [&](const fs::path& path) { writeImage(path, r.display, wo); });
        if (!o.hdrOut.empty()) {
            WriteOptions h;
            h.whiteLuminance = 1.0f; // cd/m²
            files.write(temp[std::size_t(o.frames + f)],
                        [&](const fs::path& path) { writeImage(path, hdr, h); });
        }
        frames.push_back({{"frame", f},
                          {"rotation_degrees", degrees},
                          {"rotate_us", rotateSeconds * 1e6},
                          {"render_ms", renderSeconds * 1e3}});
        bar.add(1);
    }
    bar.finish();
    if (!o.statsJson.empty()) {
        const json j = {{"bake", o.input},
                        {"order", order},
                        {"vertices", mesh.vertexCount()},
                        {"environment", o.environment},
                        {"albedo", {albedo->x, albedo->y, albedo->z}},
                        {"gpu", context.info().renderer},
                        {"metering", o.metering},
                        {"exposure_compensation_ev", o.exposure},
                        {"metered_cd_m2", exposure ? json(exposure->adapted) : json()},
                        {"frames", frames}};
        files.write(temp.back(), [&](const fs::path& path) { writeText(path, j.dump(2) + "\n"); });
    }
    files.commit();
    auto sequence = [&](const std::string& name) { // "a.png" or "a_0000.png .. a_0007.png"
        return o.frames > 1 ? fmt::format("{} .. {}", frameFileName(name, 0, o.frames).string(),
                                          frameFileName(name, o.frames - 1, o.frames).string())
                            : name;
    };
    log.info("wrote {}{}{}", sequence(o.output),
             o.hdrOut.empty() ? "" : fmt::format(" and {} (cd/m²)", sequence(o.hdrOut)),
             o.frames > 1 ? fmt::format(" ({} frames)", o.frames) : "");
    return 0;
}

int runEval(const PrtCommand::Options& o, const Logger& log, bool quiet) {
    PrtParams p = bakeParams(o);
    if (o.referenceSamples < 2 || o.referenceSamples > (1 << 20))
        throw UsageError("--reference-samples must be within 2..1048576");
    std::vector<int> orders;
    for (float f : parseList("--orders", o.orders)) {
        if (f != 3.0f && f != 4.0f) throw UsageError("--orders lists 3 and/or 4 (e.g. 3,4)");
        if (std::find(orders.begin(), orders.end(), int(f)) == orders.end())
            orders.push_back(int(f));
    }
    std::vector<fs::path> inputs = {o.input};
    if (o.environment != "sky") inputs.push_back(o.environment);
    OutputSet files(inputs, o.force);
    fs::path temp;
    if (!o.statsJson.empty()) temp = files.add(o.statsJson);
    const Image equirect = loadEnvironmentArgument(o, o.eval);
    const Mesh mesh = loadMeshArgument(o.input, importOptions(o), log, files);
    resolveMaxDistance(o, mesh, p);
    EmbreeDevice device;
    const EmbreeScene scene(device, mesh);
    ProgressBar bar("prt eval", 0, progressMode(o, quiet));
    const render::PrtEvaluation e =
        render::evaluatePrt(scene, mesh, equirect, p, orders, o.referenceSamples, &bar);
    bar.finish();
    std::string table = fmt::format(
        "prt eval {} under {}: {} vertices, bakes of {} rays, reference of {} rays (MIS; mean "
        "E {:.4g} lux, {:.2f} s)\n  order  coefficients  rel. RMSE   bias      max      bake "
        "s\n",
        o.input, o.environment, e.vertices, p.samples, o.referenceSamples, e.meanIrradiance,
        e.referenceSeconds);
    json rows = json::array();
    for (const auto& r : e.orders) {
        table += fmt::format("  {:<5}  {:<12}  {:<9.4f}  {:<+8.4f}  {:<7.4f}  {:.2f}\n", r.order,
                             r.order * r.order, r.rmse, r.bias, r.maxError, r.bakeSeconds);
        rows.push_back({{"order", r.order},
                        {"rmse", r.rmse},
                        {"bias", r.bias},
                        {"max_error", r.maxError},
                        {"bake_seconds", r.bakeSeconds}});
    }
    if (!quiet) std::fputs(table.c_str(), stdout);
    if (!o.statsJson.empty()) {
        const json j = {{"mesh", o.input},
                        {"environment", o.environment},
                        {"vertices", e.vertices},
                        {"samples", p.samples},
                        {"reference_samples", o.referenceSamples},
                        {"mean_irradiance_lux", e.meanIrradiance},
                        {"reference_seconds", e.referenceSeconds},
                        {"errors_relative_to", "the reference's mean irradiance (luminance)"},
                        {"orders", rows}};
        files.write(temp, [&](const fs::path& path) { writeText(path, j.dump(2) + "\n"); });
    }
    files.commit();
    (void)log;
    return 0;
}

} // namespace

PrtCommand::PrtCommand(CLI::App& app) : m(std::make_unique<Options>()) {
    Options& o = *m;
    o.prt = app.add_subcommand(
        "prt", "Precomputed radiance transfer (Sloan, Kautz & Snyder 2002): bake per-vertex SH "
               "transfer vectors with Embree, relight them under any environment on the GPU");
    o.prt->require_subcommand(1);
    auto shared = [&](CLI::App* c) {
        c->add_option("--stats-json", o.statsJson, "Write the statistics as JSON");
        c->add_flag("--progress", o.progress, "Show progress even when stderr is not a terminal");
        c->add_option("--threads", o.threads,
                      "Worker threads (0 = all cores); results are identical for any count")
            ->capture_default_str();
        c->add_flag("--force", o.force, "Allow an output to overwrite an input");
    };

    o.bake = o.prt->add_subcommand(
        "bake", "Per-vertex diffuse transfer T_i = ∫ Y_i(ω) V(ω) max(0, n·ω) dω, so that "
                "E = Σ L_i T_i under an environment with SH coefficients L_i");
    o.bake
        ->add_option("MESH", o.input,
                     "Mesh: .obj .ply .gltf .glb .fbx, or builtin:demo, builtin:bumpy-sphere, "
                     "builtin:sphere-on-plane, builtin:deforming")
        ->required();
    o.bake
        ->add_option("-o,--output", o.output,
                     "The bake: .ply (x y z nx ny nz t0..t8 or t0..t15) or .gltf/.glb "
                     "(VEC4 attributes _T_0.._T_2, or .._T_3 for order 4; the last "
                     "zero-padded) per vertex; or .exr, transfer maps per texel of the UV "
                     "atlas (float channels T00..T08 or ..T15, the header in 'chiaroPrt')")
        ->required();
    o.bake
        ->add_option("--order", o.params.order,
                     "SH order: 3 (9 coefficients, bands 0-2) or 4 (16, bands 0-3)")
        ->capture_default_str();
    o.bake->add_option("--samples", o.params.samples, "Rays per vertex (1..65536)")
        ->capture_default_str();
    o.bake
        ->add_option("--bounces", o.params.bounces,
                     "Interreflection bounces (0..16): 0 is the shadowed transfer, each bounce "
                     "adds diffuse light reflected inside the mesh")
        ->capture_default_str();
    o.bake
        ->add_option("--albedo", o.params.albedo,
                     "Grey diffuse albedo the bounces reflect with (0..1); prt render uses it")
        ->capture_default_str();
    o.bake->add_flag("--unshadowed", o.unshadowed,
                     "The unshadowed transfer (no visibility: the SH irradiance of the normal)");
    o.bake
        ->add_option("--max-distance", o.maxDistance,
                     "Occluders farther than this do not shadow: 'inf', 'local' (10% of the "
                     "bounding radius) or a number in scene units")
        ->capture_default_str();
    o.bake->add_option("--seed", o.params.seed, "Seed of the per-vertex scrambles")
        ->capture_default_str();
    o.bake
        ->add_option("--crease", o.crease,
                     "Crease angle in degrees for computed normals (180 = smooth)")
        ->capture_default_str();
    o.bake->add_flag("--recompute-normals", o.recomputeNormals,
                     "Compute normals even when the file has them");
    o.bake->add_flag("--ascii", o.ascii, "Write ASCII PLY");
    o.bake
        ->add_option("--resolution", o.texel.resolution,
                     "-o MAPS.exr: the transfer maps' side, texels (1..8192; the mesh's UVs)")
        ->capture_default_str();
    o.bake
        ->add_option("--padding", o.texel.padding,
                     "-o MAPS.exr: texels of dilation around each UV island (0..256)")
        ->capture_default_str();
    addAllowExternalFiles(o.bake, o.allowExternalFiles);
    shared(o.bake);
    o.bake->footer(
        "\nThe basis: real orthonormal SH on the mesh's axes (+Y up), index l(l+1)+m, the order "
        "of shaders/common/sh.glsl; the PLY header states it. Rays are the AO baker's (cosine-"
        "weighted Owen-scrambled Sobol), so band 0 of a shadowed bake is pi AO Y0.\n"
        "Examples:\n"
        "  chiaro prt bake bunny.ply -o bunny_prt.ply --order 4 --samples 512\n"
        "  chiaro prt bake builtin:demo -o demo_prt.ply --bounces 2 --albedo 0.7");

    o.render = o.prt->add_subcommand(
        "render", "Draw a PRT bake lit by an environment on the GPU (headless EGL), turning "
                  "the environment by rotating its SH coefficients");
    o.render
        ->add_option("BAKE", o.input,
                     "A bake from chiaro prt bake: a PLY (a glTF bake is for other tools), or "
                     "transfer maps (.exr) with --mesh")
        ->required();
    o.render->add_option("--mesh", o.mesh,
                         "The mesh transfer maps were baked for (its UVs place them)");
    o.render
        ->add_option("-o,--output", o.output,
                     "Image (.png .jpg .tif ...); with --frames N, NAME_0000.png ...")
        ->required();
    o.render
        ->add_option("--environment", o.environment,
                     "Equirect or cube cross (.hdr .exr ...), or 'sky' (the Preetham sky "
                     "without its sun: order 3-4 cannot hold a sun)")
        ->capture_default_str();
    o.render->add_option("--environment-nits-per-unit", o.nits,
                         "cd/m² per unit of the environment file (default: its whiteLuminance, "
                         "else 179)");
    o.render->add_option("--rotate", o.rotate, "Turn the environment about +Y, degrees")
        ->capture_default_str();
    o.render
        ->add_option("--frames", o.frames, "Frames of one full turn of the environment (1..10000)")
        ->capture_default_str();
    o.render->add_option("--albedo", o.albedo,
                         "Diffuse albedo A or R,G,B (default: the bake's, from its header)");
    o.render->add_option("--size", o.size, "Image size WxH")->capture_default_str();
    o.render->add_option("--eye", o.eye, "Camera position x,y,z (default: framing the mesh)");
    o.render->add_option("--target", o.target, "Point looked at x,y,z (default: mesh centre)");
    o.render->add_option("--fov", o.fov, "Vertical field of view, degrees")->capture_default_str();
    o.render->add_option("--op", o.op, "Tone-mapping operator (chiaro operators lists them)")
        ->capture_default_str();
    o.render->add_option("--exposure", o.exposure, "Exposure compensation, EV")
        ->capture_default_str();
    o.render
        ->add_option("--metering", o.metering,
                     "What the automatic exposure is measured on: mesh (its pixels alone, as a "
                     "spot meter on the subject) or frame (the whole image, environment "
                     "included)")
        ->check(CLI::IsMember({"mesh", "frame"}))
        ->capture_default_str();
    o.render->add_option(
        "--hdr-out", o.hdrOut,
        "Also write the frame in cd/m² (.exr; with --frames N, NAME_0000.exr ...)");
    shared(o.render);
    o.render->footer("\nThe exposure of the first frame is held for the others, so a turning "
                     "environment brightens and darkens the mesh as it would a camera.\n"
                     "Examples:\n"
                     "  chiaro prt render bunny_prt.ply -o bunny.png --environment studio.hdr\n"
                     "  chiaro prt render demo_prt.ply -o turn.png --frames 8   # "
                     "turn_0000.png .. turn_0007.png");
    addEval();
}

PrtCommand::~PrtCommand() = default;

void PrtCommand::addEval() {
    Options& o = *m;
    o.eval = o.prt->add_subcommand(
        "eval", "PRT's error against ray-traced environment lighting: shadowed irradiance of "
                "order-3 and order-4 bakes vs a converged E = ∫ L V cos dω");
    o.eval->add_option("MESH", o.input, "Mesh (as prt bake takes it)")->required();
    o.eval->add_option("--environment", o.environment, "Equirect or cube cross, or 'sky'")
        ->capture_default_str();
    o.eval->add_option("--environment-nits-per-unit", o.nits,
                       "cd/m² per unit of the environment file");
    o.eval->add_option("--orders", o.orders, "SH orders to bake: 3, 4 or 3,4")
        ->capture_default_str();
    o.eval->add_option("--samples", o.params.samples, "Rays per vertex (1..65536)")
        ->capture_default_str();
    o.eval
        ->add_option("--reference-samples", o.referenceSamples,
                     "Rays per vertex of the reference (cosine + environment, MIS)")
        ->capture_default_str();
    o.eval->add_option("--max-distance", o.maxDistance, "'inf', 'local' or a number")
        ->capture_default_str();
    o.eval->add_option("--seed", o.params.seed, "Seed of the per-vertex scrambles")
        ->capture_default_str();
    o.eval->add_option("--stats-json", o.statsJson, "Write the table as JSON");
    o.eval->add_flag("--progress", o.progress, "Show progress even when stderr is not a terminal");
    o.eval->add_option("--threads", o.threads, "Worker threads (0 = all cores)")
        ->capture_default_str();
    o.eval->add_flag("--force", o.force, "Allow an output to overwrite an input");
    o.eval->footer("\nErrors are of the luminance of E, relative to the reference's mean; the "
                   "reference is converged (cosine and environment rays, MIS), so they measure "
                   "what the bake loses: the order-N projection and the bake's own "
                   "noise.\nExample:\n  chiaro prt eval "
                   "bunny.ply --environment city.exr --samples 512");
}

bool PrtCommand::selected() const {
    return bool(*m->prt);
}

int PrtCommand::run(const Logger& log, bool quiet) const {
    if (m->threads < 0 || m->threads > 1024) throw UsageError("--threads must be within 0..1024");
    std::optional<tbb::global_control> limit;
    if (m->threads > 0)
        limit.emplace(tbb::global_control::max_allowed_parallelism, std::size_t(m->threads));
    if (*m->eval) return runEval(*m, log, quiet);
    return *m->bake ? runBake(*m, log, quiet) : runRender(*m, log, quiet);
}

} // namespace chiaro::cli
