#include "flip_command.h"

#include "chiaro/core/error.h"
#include "chiaro/io/image_io.h"
#include "chiaro/io/output_set.h"
#include "chiaro/metrics/flip.h"
#include "cli_util.h"
#include "tonemap_options.h"

#include <algorithm>
#include <array>
#include <fmt/format.h>
#include <iostream>

namespace chiaro::cli {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {
/// A dark-to-bright heat ramp for the map (black, purple, red, orange, pale yellow), so that
/// small errors are still visible against none.
glm::vec3 heat(float v) {
    static constexpr std::array<std::array<float, 3>, 6> stops = {{{0.00f, 0.00f, 0.02f},
                                                                   {0.23f, 0.06f, 0.43f},
                                                                   {0.55f, 0.13f, 0.50f},
                                                                   {0.87f, 0.29f, 0.38f},
                                                                   {0.99f, 0.62f, 0.38f},
                                                                   {0.99f, 0.98f, 0.75f}}};
    const float t = std::clamp(v, 0.0f, 1.0f) * float(stops.size() - 1);
    const int i = std::min(int(t), int(stops.size()) - 2);
    const float f = t - float(i);
    glm::vec3 c;
    for (int k = 0; k < 3; ++k)
        c[k] =
            stops[std::size_t(i)][std::size_t(k)] +
            f * (stops[std::size_t(i) + 1][std::size_t(k)] - stops[std::size_t(i)][std::size_t(k)]);
    return c;
}

double percentile(std::vector<float> v, double p) {
    const auto k = std::size_t(p * double(v.size() - 1));
    std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(k), v.end());
    return double(v[k]);
}
} // namespace

FlipCommand::FlipCommand(CLI::App& app)
    : m_cmd(app.add_subcommand(
          "flip", "How different TEST looks from REFERENCE (NVIDIA FLIP: LDR-FLIP for display "
                  "images, HDR-FLIP for HDR ones)")) {
    CLI::App* c = m_cmd;
    c->add_option("REFERENCE", m_reference, "Reference image")->required();
    c->add_option("TEST", m_test,
                  "Test image, the same size; both display-encoded (.png .jpg "
                  ".tif: LDR-FLIP) or both scene-referred (.exr .hdr .pfm: HDR-FLIP)")
        ->required();
    c->add_option("-o,--output", m_map,
                  "Error map: .png (heat colours, 0 black to 1 pale yellow) or .exr/.pfm (the "
                  "values)");
    c->add_option("--json", m_json, "Write the mean, percentiles and parameters as JSON");
    c->add_option("--ppd", m_ppd,
                  "Pixels per degree of the viewing (default 67.02: 0.7 m from a 0.7 m wide "
                  "3840-pixel monitor)");
    c->add_option("--start-exposure", m_start,
                  "HDR-FLIP: first exposure, stops (default: from "
                  "the reference's maximum)");
    c->add_option("--stop-exposure", m_stop,
                  "HDR-FLIP: last exposure, stops (default: from the "
                  "reference's median)");
    c->add_option("--exposures", m_exposures,
                  "HDR-FLIP: number of exposures (default: one a stop)");
    c->add_flag("--force", m_force, "Allow an output to overwrite an input");
    c->add_option("--max-pixels", m_maxPixels, "Refuse inputs with more pixels than this")
        ->capture_default_str();
    c->footer("\nExamples:\n"
              "  chiaro flip cpu.png gpu.png -o flip.png      LDR-FLIP and its heat map\n"
              "  chiaro flip reference.exr render.exr --json f.json   HDR-FLIP over the "
              "reference's exposures\n"
              "Exit codes: 0 ok, 1 usage error, 2 input/output error.");
}

int FlipCommand::run(const Logger& log, bool) const {
    const FileKind kr = fileKindOf(m_reference), kt = fileKindOf(m_test);
    if (kr != kt)
        throw UsageError(fmt::format("{} and {}: compare two display images or two HDR images, "
                                     "not one of each",
                                     m_reference, m_test));
    const bool hdr = kr == FileKind::Float;
    FlipParams params;
    if (m_ppd != 0) params.pixelsPerDegree = m_ppd;
    params.validate();
    if (!hdr && (m_start || m_stop || m_exposures))
        throw UsageError("--start-exposure, --stop-exposure and --exposures are for HDR images");
    if (m_exposures && *m_exposures < 2) throw UsageError("--exposures: at least 2");
    if (!m_map.empty()) {
        WriteOptions wo;
        checkOutputFormat(m_map, wo);
    }
    OutputSet outputs({m_reference, m_test}, m_force);
    const fs::path mapOut = m_map.empty() ? fs::path() : outputs.add(m_map);
    const fs::path jsonOut = m_json.empty() ? fs::path() : outputs.add(m_json);
    const Image ref = readInput(m_reference, m_maxPixels), test = readInput(m_test, m_maxPixels);
    if (ref.width() != test.width() || ref.height() != test.height())
        throw UsageError(fmt::format("{} is {}x{}, {} is {}x{}: FLIP compares images of one size",
                                     m_test, test.width(), test.height(), m_reference, ref.width(),
                                     ref.height()));
    Image map;
    json j = {{"reference", m_reference},
              {"test", m_test},
              {"mode", hdr ? "hdr" : "ldr"},
              {"ppd", params.pixelsPerDegree}};
    if (hdr) {
        HdrFlipOptions o;
        o.startExposure = m_start, o.stopExposure = m_stop, o.exposures = m_exposures;
        HdrFlipResult r = flipHdr(ref, test, params, o);
        j["start_exposure"] = r.startExposure;
        j["stop_exposure"] = r.stopExposure;
        j["exposures"] = r.exposures;
        map = std::move(r.map);
    } else {
        map = flipLdr(ref, test, params);
    }
    std::vector<float> values(map.pixelCount());
    for (int y = 0; y < map.height(); ++y)
        for (int x = 0; x < map.width(); ++x)
            values[std::size_t(y) * std::size_t(map.width()) + std::size_t(x)] = map.at(x, y);
    const double mean = flipMean(map);
    j["mean"] = mean;
    j["median"] = percentile(values, 0.5);
    j["p95"] = percentile(values, 0.95);
    j["p99"] = percentile(values, 0.99);
    j["max"] = *std::max_element(values.begin(), values.end());
    if (!m_map.empty()) {
        if (fileKindOf(m_map) == FileKind::Float) {
            outputs.write(mapOut, [&](const fs::path& p) { writeImage(p, map); });
        } else {
            Image rgb(map.width(), map.height(), 3);
            for (int y = 0; y < map.height(); ++y)
                for (int x = 0; x < map.width(); ++x) rgb.setRgb(x, y, heat(map.at(x, y)));
            WriteOptions wo;
            wo.encode.transfer = Transfer::Linear; // the colours are the ramp's own
            outputs.write(mapOut, [&](const fs::path& p) { writeImage(p, rgb, wo); });
        }
    }
    if (!m_json.empty())
        outputs.write(jsonOut, [&](const fs::path& p) { writeText(p, j.dump(2) + "\n"); });
    outputs.commit();
    std::cout << fmt::format("{}-FLIP {:.6f} (median {:.4f}, 99th percentile {:.4f})\n",
                             hdr ? "HDR" : "LDR", mean, j["median"].get<double>(),
                             j["p99"].get<double>());
    log.info("{} vs {}: {}x{}, {:.2f} pixels per degree", m_test, m_reference, map.width(),
             map.height(), params.pixelsPerDegree);
    return 0;
}

} // namespace chiaro::cli
