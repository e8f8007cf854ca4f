// chiaro — command-line tool. Thin: parses options, calls the library, reports.
// Exit codes: 0 ok, 1 usage, 2 input/output error. Errors are one line naming the file.
#include "ao_command.h"
#include "chiaro/core/error.h"
#include "chiaro/core/log.h"
#include "chiaro/core/progress.h"
#include "chiaro/io/atomic_file.h"
#include "chiaro/io/image_io.h"
#include "chiaro/tonemap/contact_sheet.h"
#include "chiaro/tonemap/operators.h"
#include "cli_util.h"
#include "render_command.h"

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

using namespace chiaro;
namespace fs = std::filesystem;
using json = nlohmann::json;
using cli::checkOutput;
using cli::parseNumber;
using cli::writeText;

namespace {

// Options shared by `tonemap` and `compare`.
struct OperatorOptions {
    std::string key = "auto", white = "auto";
    double exposure = 0, saturation = 1;
    double delta = 1e-5, lowPercentile = 1, highPercentile = 99;
    double phi = 8, epsilon = 0.05;
    int scales = 8;
    double bias = 0.85, ldmax = 100, contrast = 100, fov = 40, nits = 179;
    bool sensitivity = false, veil = false, acuity = false, scotopic = false, human = false;
    std::uint64_t maxPixels = std::uint64_t(1) << 28;
};

void addOperatorOptions(CLI::App* app, OperatorOptions& o) {
    app->add_option("--exposure", o.exposure, "Exposure in stops (EV) applied before the curve")
        ->capture_default_str();
    app->add_option("--saturation", o.saturation,
                    "Colour saturation exponent s: C_d = (C_w/L_w)^s L_d")
        ->capture_default_str();
    app->add_option("--key", o.key,
                    "Reinhard key a: 'auto' (Reinhard 2002 JGT estimate) or a value in (0,1]")
        ->capture_default_str();
    app->add_option("--white", o.white,
                    "Reinhard Lwhite: 'auto', 'max' (max scaled luminance) or a value")
        ->capture_default_str();
    app->add_option("--delta", o.delta, "delta inside the log-average exp(mean ln(delta + L))")
        ->capture_default_str();
    app->add_option("--low-percentile", o.lowPercentile,
                    "Percentile taken as Lmin for automatic parameters")
        ->capture_default_str();
    app->add_option("--high-percentile", o.highPercentile,
                    "Percentile taken as Lmax for automatic parameters")
        ->capture_default_str();
    app->add_option("--phi", o.phi, "Reinhard local: sharpening phi")->capture_default_str();
    app->add_option("--epsilon", o.epsilon, "Reinhard local: contrast threshold epsilon")
        ->capture_default_str();
    app->add_option("--scales", o.scales, "Reinhard local: number of scales (ratio 1.6)")
        ->capture_default_str();
    app->add_option("--bias", o.bias, "Drago: bias b in [0.5, 1]")->capture_default_str();
    app->add_option("--ldmax", o.ldmax, "Display maximum luminance, cd/m^2 (Ward, Drago)")
        ->capture_default_str();
    app->add_option("--contrast", o.contrast, "Ward histogram: display contrast Ldmax/Ldmin")
        ->capture_default_str();
    app->add_option("--fov", o.fov, "Ward histogram: horizontal field of view, degrees")
        ->capture_default_str();
    app->add_option("--nits-per-unit", o.nits, "cd/m^2 per input unit (179 for Radiance files)")
        ->capture_default_str();
    app->add_flag("--sensitivity", o.sensitivity,
                  "Ward histogram: human contrast sensitivity (pcond -s)");
    app->add_flag("--veil", o.veil, "Ward histogram: veiling glare (pcond -v)");
    app->add_flag("--acuity", o.acuity, "Ward histogram: loss of visual acuity (pcond -a)");
    app->add_flag("--scotopic", o.scotopic, "Ward histogram: scotopic colour loss (pcond -c)");
    app->add_flag("--human", o.human, "Ward histogram: all four of the above (pcond -h)");
    app->add_option("--max-pixels", o.maxPixels, "Refuse inputs with more pixels than this")
        ->capture_default_str();
}

ToneMapSettings toSettings(const OperatorOptions& o) {
    ToneMapSettings s;
    s.exposureEv = o.exposure;
    s.saturation = o.saturation;
    s.stats.delta = o.delta;
    s.stats.lowPercentile = o.lowPercentile;
    s.stats.highPercentile = o.highPercentile;
    if (o.key != "auto") {
        s.reinhard.key = s.reinhardLocal.key = s.key = parseNumber("--key", o.key);
    }
    if (o.white == "auto")
        s.reinhard.white = ReinhardParams::White::Auto;
    else if (o.white == "max")
        s.reinhard.white = ReinhardParams::White::Max;
    else {
        s.reinhard.white = ReinhardParams::White::Value;
        s.reinhard.whiteValue = parseNumber("--white", o.white);
    }
    s.reinhardLocal.phi = o.phi;
    s.reinhardLocal.epsilon = o.epsilon;
    s.reinhardLocal.scales = o.scales;
    s.drago.bias = o.bias;
    s.drago.ldmax = o.ldmax;
    s.ward.ldmax = s.wardContrast.ldmax = o.ldmax;
    s.ward.contrast = o.contrast;
    s.ward.fovDegrees = o.fov;
    s.ward.nitsPerUnit = s.wardContrast.nitsPerUnit = o.nits;
    s.ward.sensitivity = o.sensitivity || o.human;
    s.ward.veil = o.veil || o.human;
    s.ward.acuity = o.acuity || o.human;
    s.ward.scotopic = o.scotopic || o.human;
    return s;
}

json statsJson(const LuminanceStats& s) {
    return {{"pixels", s.pixels},
            {"log_average", s.logAverage},
            {"delta", s.delta},
            {"min", s.min},
            {"max", s.max},
            {"mean", s.mean},
            {"low_percentile", s.lowPercentile},
            {"high_percentile", s.highPercentile},
            {"low", s.low},
            {"high", s.high},
            {"dynamic_range_stops", s.dynamicRangeStops()},
            {"robust_dynamic_range_stops", s.robustDynamicRangeStops()},
            {"dynamic_range_decades", s.dynamicRangeDecades()},
            {"nan", s.bad.nan},
            {"inf", s.bad.inf},
            {"negative", s.bad.negative},
            {"zero", s.zero}};
}

Image readInput(const fs::path& path, std::uint64_t maxPixels, ImageInfo* info = nullptr) {
    ReadOptions ro;
    ro.maxPixels = maxPixels;
    return readImage(path, ro, info);
}

std::string curveCsv(const ToneMapResult& r, bool withNits) {
    std::ostringstream os;
    os << (withNits ? "world,display,display_cd_m2\n" : "world,display\n");
    for (const auto& p : r.curve) {
        os << fmt::format("{:.9g},{:.9g}", p[0], p[1]);
        if (withNits) os << fmt::format(",{:.9g}", p[2]);
        os << '\n';
    }
    return os.str();
}

int runInfo(const fs::path& path, bool asJson, std::uint64_t maxPixels) {
    ImageInfo info;
    const Image img = readInput(path, maxPixels, &info);
    const LuminanceStats s = computeLuminanceStats(img);
    json j = {{"file", path.string()},
              {"width", info.width},
              {"height", info.height},
              {"channels", info.fileChannels},
              {"format", info.format},
              {"pixel_type", info.pixelType},
              {"compression", info.compression},
              {"tiled", info.tiled},
              {"exposure_header", info.exposureHeader},
              {"luminance", statsJson(s)}};
    if (asJson) {
        std::cout << j.dump(2) << '\n';
        return 0;
    }
    std::cout << fmt::format("{}: {}x{}, {} channel(s), {} {}{}{}\n", path.string(), info.width,
                             info.height, info.fileChannels, info.format, info.pixelType,
                             info.compression.empty() ? "" : ", " + info.compression,
                             info.tiled ? ", tiled" : "");
    if (info.exposureHeader != 1.0)
        std::cout << fmt::format("  EXPOSURE header {} (divided out)\n", info.exposureHeader);
    std::cout << fmt::format(
        "  luminance: min {:.4g}  max {:.4g}  mean {:.4g}  log-average {:.4g}\n", s.min, s.max,
        s.mean, s.logAverage);
    std::cout << fmt::format("  percentiles: {:g}% {:.4g}  {:g}% {:.4g}\n", s.lowPercentile, s.low,
                             s.highPercentile, s.high);
    std::cout << fmt::format(
        "  dynamic range: {:.1f} stops ({:.1f} decades), robust {:.1f} stops\n",
        s.dynamicRangeStops(), s.dynamicRangeDecades(), s.robustDynamicRangeStops());
    std::cout << fmt::format("  pixels: {} total, {} zero, {} NaN, {} Inf, {} negative\n", s.pixels,
                             s.zero, s.bad.nan, s.bad.inf, s.bad.negative);
    return 0;
}

/// `chiaro operators`: the registry as text, names or JSON.
int runOperators(bool asJson, bool namesOnly, bool gpuOnly) {
    nlohmann::json list = nlohmann::json::array();
    for (const OperatorInfo& info : operatorRegistry()) {
        if (gpuOnly && !info.gpu) continue;
        if (namesOnly) {
            std::printf("%s\n", std::string(info.name).c_str());
            continue;
        }
        if (!asJson) {
            std::printf("%-15s %s%s\n", std::string(info.name).c_str(),
                        std::string(info.summary).c_str(), info.gpu ? " [GPU]" : "");
            for (const OperatorParameter& p : info.parameters)
                std::printf("    %-16s %-10g %s%s%s\n", std::string(p.option).c_str(),
                            p.defaultValue, std::string(p.help).c_str(), p.unit.empty() ? "" : ", ",
                            std::string(p.unit).c_str());
            continue;
        }
        nlohmann::json params = nlohmann::json::array();
        for (const OperatorParameter& p : info.parameters)
            params.push_back({{"option", p.option},
                              {"default", p.defaultValue},
                              {"min", p.min},
                              {"max", std::isfinite(p.max) ? nlohmann::json(p.max) : "inf"},
                              {"unit", p.unit},
                              {"help", p.help}});
        list.push_back({{"name", info.name},
                        {"summary", info.summary},
                        {"gpu", info.gpu},
                        {"parameters", params}});
    }
    if (asJson && !namesOnly) std::printf("%s\n", list.dump(2).c_str());
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App app{"chiaro — HDR tone mapping and ambient occlusion toolkit.\n"
                 "Tone-maps HDR images (.hdr .exr .pfm .tif) with the classic operators, "
                 "reports luminance statistics, draws comparison sheets, and bakes or renders "
                 "ray-traced ambient occlusion."};
    app.require_subcommand(1);
    app.fallthrough(); // global options (-q) also after the subcommand
    app.set_version_flag("--version", "chiaro 0.1.0");
    bool quiet = false;
    app.add_flag("-q,--quiet", quiet, "Print nothing but errors");

    // info
    auto* info = app.add_subcommand("info", "Size, format and luminance statistics of an image");
    std::string infoPath;
    bool infoJson = false;
    std::uint64_t infoMaxPixels = std::uint64_t(1) << 28;
    info->add_option("IMAGE", infoPath, "Image file")->required();
    info->add_flag("--json", infoJson, "Print JSON instead of text");
    info->add_option("--max-pixels", infoMaxPixels, "Refuse inputs with more pixels than this");

    // operators
    auto* opsCmd = app.add_subcommand(
        "operators", "List the tone-mapping operators: name, paper, GPU curve, parameters");
    bool opsJson = false, opsNames = false, opsGpu = false;
    opsCmd->add_flag("--json", opsJson, "Print JSON instead of text");
    opsCmd->add_flag("--names", opsNames, "Print only the names, one a line (for scripts)");
    opsCmd->add_flag("--gpu", opsGpu, "Only those the GPU renderer has (global curves)");

    // tonemap
    auto* tm = app.add_subcommand("tonemap", "Tone-map an HDR image to a display image");
    std::string tmIn, tmOut, tmOp = "reinhard", statsPath, curvePath, dither = "none";
    double gamma = 0;
    bool srgbFloat = false, force = false, half = false;
    int bits = 8, pngLevel = 6;
    OperatorOptions tmOpts;
    tm->add_option("IN", tmIn, "Input HDR image")->required();
    tm->add_option("OUT", tmOut,
                   "Output image: .png .jpg .tif (display-encoded) or .exr .pfm .hdr (linear)")
        ->required();
    tm->add_option("--op", tmOp, "Operator (`chiaro operators` describes each)")
        ->check(CLI::IsMember(operatorNames()))
        ->capture_default_str();
    addOperatorOptions(tm, tmOpts);
    auto* gammaOpt = tm->add_option("--gamma", gamma,
                                    "Encode 8/16-bit output with a power law 1/G instead of sRGB");
    tm->add_flag("--srgb", srgbFloat, "Apply the sRGB OETF to float outputs too (default: linear)")
        ->excludes(gammaOpt);
    tm->add_option("--bits", bits, "Bits per channel of PNG/TIFF output: 8 or 16")
        ->capture_default_str();
    tm->add_option("--dither", dither, "Dithering before quantisation: none, ordered, blue-noise")
        ->check(CLI::IsMember(ditherNames()))
        ->capture_default_str();
    tm->add_option("--png-compression", pngLevel, "zlib level 0-9 for PNG")->capture_default_str();
    tm->add_flag("--half", half, "Write half-float EXR");
    tm->add_option("--stats-json", statsPath, "Write statistics and the parameters used as JSON");
    tm->add_option("--curve-csv", curvePath, "Write the global tone curve as CSV");
    tm->add_flag("--force", force, "Allow the output to overwrite the input");
    tm->footer(
        "\nExamples:\n"
        "  chiaro tonemap in.hdr out.png                         Reinhard 2002, automatic "
        "key/white\n"
        "  chiaro tonemap in.exr out.png --op ward-histogram --human   visibility matching (pcond "
        "-h)\n"
        "  chiaro tonemap in.hdr out.exr --op reinhard-local      linear display values in [0,1]\n"
        "  chiaro tonemap in.hdr out.png --bits 16 --dither blue-noise --stats-json s.json\n"
        "Exit codes: 0 ok, 1 usage error, 2 input/output error.");

    // compare
    auto* cmp =
        app.add_subcommand("compare", "Contact sheet of operators with histogram and curves");
    std::string cmpIn, cmpOut, cmpOps, plotPath;
    int tileWidth = 320, columns = 4;
    bool progress = false, cmpForce = false;
    OperatorOptions cmpOpts;
    cmp->add_option("IN", cmpIn, "Input HDR image")->required();
    cmp->add_option("-o,--output", cmpOut, "Contact sheet PNG")->required();
    cmp->add_option("--ops", cmpOps, "Comma-separated operators (default: all)");
    cmp->add_option("--plot", plotPath, "Also write the histogram + curves plot alone (PNG)");
    std::string cmpJson;
    cmp->add_option("--json", cmpJson,
                    "Write the statistics and, per operator, the parameters used and the time");
    cmp->add_option("--tile-width", tileWidth, "Width of each tile in pixels")
        ->capture_default_str();
    cmp->add_option("--columns", columns, "Tiles per row")->capture_default_str();
    cmp->add_flag("--progress", progress, "Show progress even when stderr is not a terminal");
    cmp->add_flag("--force", cmpForce, "Allow the output to overwrite the input");
    addOperatorOptions(cmp, cmpOpts);
    cmp->footer("\nExample:\n  chiaro compare in.exr -o sheet.png --ops reinhard,drago,agx --plot "
                "curves.png");

    cli::AoCommand aoCommand(app);
    cli::RenderCommand renderCommand(app);

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        if (e.get_exit_code() == 0) return app.exit(e); // --help, --version
        // One line, as every other error (CLI11's own exit() adds a "Run with --help" line).
        std::fprintf(stderr, "chiaro: %s (see --help)\n", e.what());
        return int(ExitCode::Usage);
    }
    const Logger log(quiet ? LogLevel::Quiet : LogLevel::Info);

    try {
        if (*info) return runInfo(infoPath, infoJson, infoMaxPixels);
        if (*opsCmd) return runOperators(opsJson, opsNames, opsGpu);
        if (aoCommand.selected()) return aoCommand.run(log, quiet);
        if (renderCommand.selected()) return renderCommand.run(log, quiet);

        if (*tm) {
            const auto start = std::chrono::steady_clock::now();
            const Operator op = parseOperator(tmOp);
            const ToneMapSettings settings = toSettings(tmOpts);
            WriteOptions wo;
            if (*gammaOpt) {
                wo.encode.transfer = Transfer::Gamma;
                wo.encode.gamma = float(gamma);
                if (!(gamma > 0 && gamma <= 10)) throw UsageError("--gamma must be in (0, 10]");
            }
            wo.encodeFloat = srgbFloat;
            wo.encode.bits = bits;
            wo.encode.dither = parseDither(dither);
            wo.pngCompression = pngLevel;
            wo.exrHalf = half;
            if (bits != 8 && bits != 16) throw UsageError("--bits must be 8 or 16");
            checkOutputFormat(tmOut, wo);
            checkOutput(tmOut, {tmIn}, force);
            if (!statsPath.empty()) checkOutput(statsPath, {tmIn}, force);
            if (!curvePath.empty()) checkOutput(curvePath, {tmIn}, force);

            using Clock = std::chrono::steady_clock;
            auto ms = [](Clock::time_point a, Clock::time_point b) {
                return std::chrono::duration<double, std::milli>(b - a).count();
            };
            Image scene = readInput(tmIn, tmOpts.maxPixels);
            const int width = scene.width(), height = scene.height();
            const auto readDone = Clock::now();
            // 8/16-bit outputs take the streaming path: mapped rows go straight to codes.
            const bool integerOut = fileKindOf(tmOut) == FileKind::Integer;
            const ToneMapResult r =
                toneMap(std::move(scene), op, settings, integerOut ? &wo.encode : nullptr);
            const auto mapDone = Clock::now();
            for (const auto& w : r.warnings) log.warn("{}: {}", tmIn, w);
            if (integerOut)
                writeEncoded(tmOut, r.encoded, wo);
            else
                writeImage(tmOut, r.display, wo);
            const auto writeDone = Clock::now();
            const double seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
            if (!statsPath.empty()) {
                json j = statsJson(r.stats);
                for (auto& [k, v] : r.parameters.items()) j[k] = v;
                j["parameters"] = r.parameters;
                j["input"] = tmIn;
                j["output"] = tmOut;
                j["width"] = width;
                j["height"] = height;
                j["seconds"] = seconds;
                j["timings_ms"] = {{"read", ms(start, readDone)},
                                   {"tonemap", ms(readDone, mapDone)},
                                   {"write", ms(mapDone, writeDone)}};
                writeText(statsPath, j.dump(2) + "\n");
            }
            if (!curvePath.empty()) {
                if (r.curve.empty())
                    log.warn("{} is a local operator: it has no global curve; {} not written", tmOp,
                             curvePath);
                else
                    writeText(curvePath, curveCsv(r, op == Operator::WardHistogram));
            }
            log.info("{} -> {} ({}, {}x{}, {:.0f} ms)", tmIn, tmOut, tmOp, width, height,
                     seconds * 1000);
            return 0;
        }

        if (*cmp) {
            std::vector<Operator> ops;
            if (cmpOps.empty())
                ops = allOperators();
            else {
                std::stringstream ss(cmpOps);
                for (std::string name; std::getline(ss, name, ',');)
                    if (!name.empty()) ops.push_back(parseOperator(name));
            }
            if (ops.empty()) throw UsageError("--ops lists no operator");
            const ToneMapSettings settings = toSettings(cmpOpts);
            if (fileKindOf(cmpOut) != FileKind::Integer)
                throw UsageError(
                    fmt::format("{}: the contact sheet must be .png, .jpg or .tif", cmpOut));
            checkOutput(cmpOut, {cmpIn}, cmpForce);
            if (!plotPath.empty()) checkOutput(plotPath, {cmpIn}, cmpForce);
            if (!cmpJson.empty()) checkOutput(cmpJson, {cmpIn}, cmpForce);
            const Image scene = readInput(cmpIn, cmpOpts.maxPixels);
            std::vector<ToneMapResult> results;
            ProgressBar bar("compare", ops.size(),
                            quiet ? ProgressMode::Never
                                  : (progress ? ProgressMode::Always : ProgressMode::Auto));
            for (Operator op : ops) {
                const auto t0 = std::chrono::steady_clock::now();
                results.push_back(toneMap(scene, op, settings));
                results.back().parameters["tonemap_ms"] =
                    std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                        .count();
                bar.add();
            }
            bar.finish();
            for (const auto& w : results.front().warnings) log.warn("{}: {}", cmpIn, w);
            std::vector<SheetEntry> entries;
            for (std::size_t i = 0; i < ops.size(); ++i)
                entries.push_back({std::string(operatorName(ops[i])), &results[i].display,
                                   results[i].curve, results[i].curveWorldPerInputUnit});
            const LuminanceStats& stats = results.front().stats;
            const Image sheet = makeContactSheet(
                entries, stats, fs::path(cmpIn).filename().string(), tileWidth, columns);
            writeImage(cmpOut, sheet);
            if (!plotPath.empty()) writeImage(plotPath, makeCurvePlot(entries, stats));
            if (!cmpJson.empty()) {
                json j = {{"input", cmpIn}, {"output", cmpOut}, {"statistics", statsJson(stats)}};
                for (const auto& r : results) j["operators"].push_back(r.parameters);
                writeText(cmpJson, j.dump(2) + "\n");
            }
            log.info("{} -> {} ({} operators)", cmpIn, cmpOut, ops.size());
            return 0;
        }
    } catch (const Error& e) {
        std::fprintf(stderr, "chiaro: %s\n", e.what());
        return int(e.code());
    } catch (const std::exception& e) {
        std::fprintf(stderr, "chiaro: %s\n", e.what());
        return int(ExitCode::InputOutput);
    }
    return 0;
}
