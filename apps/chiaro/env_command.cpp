#include "env_command.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/progress.h"
#include "chiaro/env/cube_map.h"
#include "chiaro/env/environment.h"
#include "chiaro/env/prefilter.h"
#include "chiaro/env/sh9.h"
#include "chiaro/env/sky.h"
#include "chiaro/io/canvas.h"
#include "chiaro/io/image_io.h"
#include "chiaro/io/output_set.h"
#include "chiaro/tonemap/operators.h"
#include "cli_util.h"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace chiaro::cli {

struct EnvCommand::Options {
    CLI::App* cmd = nullptr;
    CLI::App* sky = nullptr;
    std::string input, outDir, irradianceJson;
    double nits = 0;
    int size = 128, levels = 6, samples = 256;
    std::uint64_t maxPixels = std::uint64_t(1) << 27;
    bool force = false, progress = false;
    // sky
    std::string model = "preetham", skyOut, skySize = "1024x512";
    float turbidity = 2.5f, elevation = 35, azimuth = 0, albedo = 0.2f;
    bool noSunDisc = false;
};

EnvCommand::EnvCommand(CLI::App& app) : m(std::make_unique<Options>()) {
    Options& o = *m;
    o.cmd = app.add_subcommand(
        "env", "Image-based lighting data from an HDR environment (CPU): cube, irradiance, "
               "GGX-prefiltered levels, DFG table, preview; or `env sky`: an analytic sky");
    o.cmd->add_option("IN", o.input,
                      "Environment: a 2:1 equirect (.hdr .exr .pfm; top row the zenith) or a "
                      "4:3 / 3:4 cube cross");
    o.cmd->add_option("-o,--output", o.outDir,
                      "Folder for cube.exr (level 0 as a horizontal cross), irradiance.exr (the "
                      "exact irradiance, lux, equirect), specular_K.exr (prefiltered level K, "
                      "roughness K/(levels-1), crosses), dfg.exr (R: A, G: B over n.v × "
                      "roughness) and preview.png");
    o.cmd->add_option("--environment-nits-per-unit", o.nits,
                      "cd/m² per file unit (default: the EXR's whiteLuminance, else 179)");
    o.cmd->add_option("--size", o.size, "Cube face size of level 0 (a power of two, 4..2048)")
        ->capture_default_str();
    o.cmd->add_option("--levels", o.levels, "Prefiltered levels (roughness 0 … 1)")
        ->capture_default_str();
    o.cmd->add_option("--samples", o.samples, "GGX samples per prefiltered texel")
        ->capture_default_str();
    o.cmd->add_option("--irradiance-json", o.irradianceJson,
                      "Write the irradiance at +Y and -Y (exact and SH9, lux) and the nine SH "
                      "coefficients as JSON");
    o.cmd->add_option("--max-pixels", o.maxPixels, "Refuse environments with more pixels")
        ->capture_default_str();
    o.cmd->add_flag("--force", o.force, "Overwrite outputs named like the input");
    o.cmd->add_flag("--progress", o.progress, "Show progress even when stderr is not a terminal");
    o.cmd->footer("\nExamples:\n  chiaro env studio.hdr -o studio-ibl --irradiance-json "
                  "studio.json\n  chiaro env sky --turbidity 3 --sun-elevation 20 -o sky.exr\n"
                  "Units: environment values × nits-per-unit are cd/m²; irradiance is lux.");

    o.sky = o.cmd->add_subcommand(
        "sky", "An analytic daylight sky in cd/m² as an equirect .exr (top row the zenith), "
               "with the sun's disc carrying its illuminance");
    o.sky
        ->add_option("--model", o.model,
                     "Sky model (Hosek-Wilkie is not built in: its "
                     "dataset is not packaged)")
        ->check(CLI::IsMember({"preetham"}))
        ->capture_default_str();
    o.sky->add_option("--turbidity", o.turbidity, "Atmospheric turbidity, 1.7 (clear) .. 10 (hazy)")
        ->capture_default_str();
    o.sky->add_option("--sun-elevation", o.elevation, "Sun above the horizon, degrees (0..90)")
        ->capture_default_str();
    o.sky
        ->add_option("--sun-azimuth", o.azimuth,
                     "Sun azimuth, degrees: 0 towards -Z (the map's centre), 90 towards +X")
        ->capture_default_str();
    o.sky->add_option("--albedo", o.albedo, "Ground albedo below the horizon (0..1)")
        ->capture_default_str();
    o.sky->add_option("--size", o.skySize, "Equirect size WxH (2:1)")->capture_default_str();
    o.sky->add_flag("--no-sun-disc", o.noSunDisc, "Leave the sun's disc out (the sky only)");
    o.sky->add_option("-o,--output", o.skyOut, "The sky (.exr, with whiteLuminance = 1)")
        ->required();
    o.sky->add_flag("--force", o.force, "Overwrite an existing output");
}

EnvCommand::~EnvCommand() = default;

bool EnvCommand::selected() const {
    return bool(*m->cmd);
}

std::string EnvCommand::option(const std::string& parameter) const {
    if (parameter == "prefilter size" || parameter == "sky size") return "--size";
    if (parameter == "prefilter levels") return "--levels";
    if (parameter == "prefilter samples") return "--samples";
    if (parameter == "sun elevation") return "--sun-elevation";
    if (parameter == "sun azimuth") return "--sun-azimuth";
    return optionFor(parameter);
}

namespace {

json rgb(glm::dvec3 c) {
    return json::array({c.x, c.y, c.z});
}

/// A chrome-like sphere (white metal, f0 = 1) of the given roughness, seen from +Z: the
/// prefiltered level along the reflection, times the split-sum's A + B.
Image sphereOf(const std::vector<env::CubeMap>& chain, const Image& dfg, float roughness,
               int size) {
    Image out(size, size, 3);
    const float levels = float(chain.size());
    const float lod = roughness * (levels - 1);
    const int l0 = int(lod), l1 = std::min(l0 + 1, int(chain.size()) - 1);
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const float u = 2 * (float(x) + 0.5f) / float(size) - 1;
            const float v = 1 - 2 * (float(y) + 0.5f) / float(size);
            const float r2 = u * u + v * v;
            if (r2 >= 1) continue; // black around the sphere
            const glm::vec3 n(u, v, std::sqrt(1 - r2)), view(0, 0, 1);
            const glm::vec3 r = 2 * glm::dot(n, view) * n - view;
            // The camera looks along -Z: the sphere's front reflects what is behind the viewer.
            const glm::vec3 L = glm::mix(chain[std::size_t(l0)].sample(r),
                                         chain[std::size_t(l1)].sample(r), lod - float(l0));
            const int i = std::clamp(int(n.z * float(dfg.width())), 0, dfg.width() - 1);
            const int j = std::clamp(int(roughness * float(dfg.height())), 0, dfg.height() - 1);
            out.setRgb(x, y, L * (dfg.at(i, j, 0) + dfg.at(i, j, 1)));
        }
    return out;
}

} // namespace

int EnvCommand::runSky(const Logger& log) const {
    const Options& o = *m;
    env::SkyParams p;
    p.turbidity = o.turbidity;
    p.sunElevationDegrees = o.elevation;
    p.sunAzimuthDegrees = o.azimuth;
    p.groundAlbedo = o.albedo;
    p.validate();
    const auto [w, h] = parseSize("--size", o.skySize);
    if (w != 2 * h) throw UsageError(fmt::format("--size must be 2:1 (got {}x{})", w, h));
    if (w < 8 || w > 16384) throw UsageError("--size must be 8..16384 wide");
    if (extensionOf(o.skyOut) != ".exr")
        throw UsageError(fmt::format("{}: the sky must be written as .exr", o.skyOut));
    OutputSet outputs({}, o.force);
    const fs::path out = outputs.add(o.skyOut);
    const Image sky = env::skyEquirect(p, w, !o.noSunDisc);
    WriteOptions wo;
    wo.whiteLuminance = 1.0f;
    outputs.write(out, [&](const fs::path& path) { writeImage(path, sky, wo); });
    outputs.commit();
    const glm::vec3 s = p.sunDirection();
    log.info("{}: Preetham sky, turbidity {:g}, sun {:g}° up at azimuth {:g}° (towards {:.3f}, "
             "{:.3f}, {:.3f}), zenith {:.0f} cd/m², sun {:.0f} lux{}",
             o.skyOut, p.turbidity, p.sunElevationDegrees, p.sunAzimuthDegrees, s.x, s.y, s.z,
             luminance(env::skyRadiance(p, {0, 1, 0})), env::sunIlluminance(p),
             o.noSunDisc ? " (disc left out)" : "");
    return 0;
}

int EnvCommand::run(const Logger& log, bool quiet) const {
    const Options& o = *m;
    if (*o.sky) return runSky(log);
    if (o.input.empty()) throw UsageError("env needs an environment file IN (or `env sky`)");
    if (o.outDir.empty()) throw UsageError("env needs -o DIR");
    env::PrefilterParams pp;
    pp.size = o.size;
    pp.levels = o.levels;
    pp.samples = o.samples;
    pp.validate();
    if (!o.irradianceJson.empty() && extensionOf(o.irradianceJson) != ".json")
        throw UsageError(fmt::format("{}: --irradiance-json must be .json", o.irradianceJson));
    const fs::path dir = o.outDir;
    if (fs::exists(dir) && !fs::is_directory(dir))
        throw IoError(o.outDir, "exists and is not a folder");
    // A folder made here is removed again if the run fails (no output at all, not an empty
    // folder); one that existed is left as it was.
    struct MadeFolder {
        fs::path path;
        bool made = false;
        ~MadeFolder() {
            std::error_code ec;
            if (made) fs::remove(path, ec); // only if still empty: after commit it is not
        }
    } folder{dir, !fs::exists(dir)};
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw IoError(o.outDir, fmt::format("cannot create the folder: {}", ec.message()));
    OutputSet outputs({o.input}, o.force);
    const fs::path cubeOut = outputs.add(dir / "cube.exr");
    const fs::path irrOut = outputs.add(dir / "irradiance.exr");
    std::vector<fs::path> specOut;
    for (int k = 0; k < pp.levels; ++k)
        specOut.push_back(outputs.add(dir / fmt::format("specular_{}.exr", k)));
    const fs::path dfgOut = outputs.add(dir / "dfg.exr");
    const fs::path previewOut = outputs.add(dir / "preview.png");
    const fs::path jsonOut = o.irradianceJson.empty() ? fs::path() : outputs.add(o.irradianceJson);

    using Clock = std::chrono::steady_clock;
    auto seconds = [](Clock::time_point a) {
        return std::chrono::duration<double>(Clock::now() - a).count();
    };
    env::EnvironmentOptions eo;
    if (o.cmd->count("--environment-nits-per-unit")) eo.nitsPerUnit = o.nits;
    eo.maxPixels = o.maxPixels;
    env::EnvironmentReport report;
    auto t = Clock::now();
    const Image equirect = env::loadEnvironment(o.input, eo, &report);
    if (report.nonFinite + report.negative)
        log.warn("{}: {} NaN/infinite and {} negative texel value(s) set to 0", o.input,
                 report.nonFinite, report.negative);
    log.info("{}: {}x{} {}, {} cd/m² per unit ({}), read in {:.2f} s", o.input, report.fileWidth,
             report.fileHeight,
             report.layout == env::EnvironmentLayout::Equirect ? "equirect" : "cube cross",
             report.nitsPerUnit, report.nitsSource, seconds(t));

    ProgressBar bar("env", std::uint64_t(pp.levels + 3),
                    quiet ? ProgressMode::Never
                          : (o.progress ? ProgressMode::Always : ProgressMode::Auto));
    t = Clock::now();
    const env::Sh9 sh = env::projectSh9(equirect);
    const double shSeconds = seconds(t);
    t = Clock::now();
    const env::CubeMap cube = env::equirectToCube(equirect, pp.size);
    bar.add();
    const Image irradiance = env::irradianceMap(equirect, 64);
    bar.add();
    const Image dfg = env::dfgTable(32, 1024);
    bar.add();
    const std::vector<env::CubeMap> chain = env::prefilterGgx(cube, pp);
    bar.add(std::uint64_t(pp.levels));
    bar.finish();
    const double prefilterSeconds = seconds(t);

    WriteOptions nits; // cd/m²: read back with the right units and no flags
    nits.whiteLuminance = 1.0f;
    outputs.write(cubeOut, [&](const fs::path& p) { writeImage(p, env::cubeToCross(cube), nits); });
    outputs.write(irrOut, [&](const fs::path& p) { writeImage(p, irradiance); });
    for (int k = 0; k < pp.levels; ++k)
        outputs.write(specOut[std::size_t(k)], [&](const fs::path& p) {
            writeImage(p, env::cubeToCross(chain[std::size_t(k)]), nits);
        });
    outputs.write(dfgOut, [&](const fs::path& p) {
        Image rgb(dfg.width(), dfg.height(), 3);
        for (int y = 0; y < dfg.height(); ++y)
            for (int x = 0; x < dfg.width(); ++x)
                rgb.setRgb(x, y, glm::vec3(dfg.at(x, y, 0), dfg.at(x, y, 1), 0.0f));
        writeImage(p, rgb);
    });

    // The preview: the map, its SH9 irradiance as a white Lambertian surface's luminance
    // (E / pi), and white metal spheres at roughness 0, 0.5, 1, tone-mapped together.
    const int pw = 512, ph = 256, s = 256, pad = 8, label = 22;
    Image hdr(2 * pw + 3 * pad, ph + s + 3 * pad + 2 * label, 3);
    const Image small = env::downsampleEquirect(equirect, pw);
    auto paste = [&](const Image& img, int x0, int y0, int w, int h) {
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                hdr.setRgb(x0 + x, y0 + y, img.rgb(x * img.width() / w, y * img.height() / h));
    };
    paste(small, pad, label + pad, pw, ph);
    Image shImage(pw, ph, 3);
    for (int y = 0; y < ph; ++y)
        for (int x = 0; x < pw; ++x)
            shImage.setRgb(x, y,
                           sh.irradiance(env::equirectTexelDirection(x, y, pw, ph)) / 3.14159265f);
    paste(shImage, 2 * pad + pw, label + pad, pw, ph);
    const float roughness[3] = {0.0f, 0.5f, 1.0f};
    for (int i = 0; i < 3; ++i)
        paste(sphereOf(chain, dfg, roughness[i], s), pad + i * (s + pad), 2 * label + 2 * pad + ph,
              s, s);
    ToneMapSettings ts;
    ts.wardContrast.nitsPerUnit = 1;
    const ToneMapResult tm = toneMap(hdr, Operator::Reinhard, ts);
    Canvas canvas(hdr.width(), hdr.height(), glm::vec3(0));
    canvas.paste(tm.display, 0, 0, hdr.width(), hdr.height());
    const glm::vec3 white(0.9f);
    canvas.text(pad, label - 4,
                fmt::format("{} ({} cd/m² per unit)", fs::path(o.input).filename().string(),
                            report.nitsPerUnit),
                white);
    canvas.text(2 * pad + pw, label - 4, "SH9 irradiance / pi (a white Lambertian surface)", white);
    for (int i = 0; i < 3; ++i)
        canvas.text(pad + i * (s + pad), 2 * label + pad + ph - 4,
                    fmt::format("white metal, roughness {:g}", roughness[i]), white);
    outputs.write(previewOut, [&](const fs::path& p) { writeImage(p, canvas.image()); });

    const glm::dvec3 up = env::exactIrradiance(equirect, {0, 1, 0});
    const glm::dvec3 down = env::exactIrradiance(equirect, {0, -1, 0});
    if (!o.irradianceJson.empty()) {
        json coefficients = json::array();
        for (const glm::vec3 c : sh.radiance) coefficients.push_back(rgb(c));
        json j = {
            {"file", o.input},
            {"nits_per_unit", report.nitsPerUnit},
            {"nits_source", report.nitsSource},
            {"clamped_values", report.nonFinite + report.negative},
            {"irradiance",
             {{"+y", {{"exact", rgb(up)}, {"sh9", rgb(sh.irradiance({0, 1, 0}))}}},
              {"-y", {{"exact", rgb(down)}, {"sh9", rgb(sh.irradiance({0, -1, 0}))}}}}},
            {"units", "irradiance: lux (cd/m² · sr); sh9: radiance coefficients L_lm, cd/m²"},
            {"sh9", coefficients},
            {"basis", "real SH, (l,m) = (0,0) (1,-1) (1,0) (1,1) (2,-2) (2,-1) (2,0) (2,1) "
                      "(2,2): 0.282095; 0.488603 y, 0.488603 z, 0.488603 x; 1.092548 xy, "
                      "1.092548 yz, 0.315392 (3z²-1), 1.092548 xz, 0.546274 (x²-y²); "
                      "E(n) = sum A_l L_lm Y_lm(n), A = pi, 2pi/3, pi/4"},
            {"axes", "+Y up (the equirect's top row), the equirect's centre column looks "
                     "along -Z, +X a quarter turn to its right (right-handed)"},
            {"seconds", {{"sh9", shSeconds}, {"cube_irradiance_prefilter", prefilterSeconds}}}};
        outputs.write(jsonOut, [&](const fs::path& p) { writeText(p, j.dump(2) + "\n"); });
    }
    outputs.commit();
    log.info("{}: irradiance at +Y {:.4g} lux (SH9 {:.4g}), at -Y {:.4g} lux; SH9 in {:.3f} s, "
             "cube + irradiance + {} levels in {:.2f} s",
             o.outDir, luminance(glm::vec3(up)), luminance(sh.irradiance({0, 1, 0})),
             luminance(glm::vec3(down)), shSeconds, pp.levels, prefilterSeconds);
    return 0;
}

} // namespace chiaro::cli
