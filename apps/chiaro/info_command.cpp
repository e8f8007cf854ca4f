#include "info_command.h"

#include "chiaro/tonemap/luminance_stats.h"
#include "tonemap_options.h"

#include <fmt/format.h>
#include <iostream>

namespace chiaro::cli {

using json = nlohmann::json;

InfoCommand::InfoCommand(CLI::App& app)
    : m_cmd(app.add_subcommand("info", "Size, format and luminance statistics of an image")) {
    m_cmd->add_option("IMAGE", m_path, "Image file")->required();
    m_cmd->add_flag("--json", m_json, "Print JSON instead of text");
    m_cmd->add_option("--max-pixels", m_maxPixels, "Refuse inputs with more pixels than this")
        ->capture_default_str();
}

int InfoCommand::run(const Logger&, bool) const {
    ImageInfo info;
    const Image img = readInput(m_path, m_maxPixels, &info);
    const LuminanceStats s = computeLuminanceStats(img);
    json j = {{"file", m_path}};
    j.update(imageInfoJson(info));
    j["luminance"] = statsJson(s);
    if (m_json) {
        std::cout << j.dump(2) << '\n';
        return 0;
    }
    std::cout << fmt::format("{}: {}x{}, {} channel(s), {} {}{}{}\n", m_path, info.width,
                             info.height, info.fileChannels, info.format, info.pixelType,
                             info.compression.empty() ? "" : ", " + info.compression,
                             info.tiled ? ", tiled" : "");
    if (info.exposureHeader != 1.0)
        std::cout << fmt::format("  EXPOSURE header {} (divided out)\n", info.exposureHeader);
    if (info.whiteLuminance)
        std::cout << fmt::format("  whiteLuminance {} cd/m² (the luminance of RGB 1)\n",
                                 *info.whiteLuminance);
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

} // namespace chiaro::cli
