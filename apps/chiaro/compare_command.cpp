#include "compare_command.h"

#include "chiaro/core/error.h"
#include "chiaro/core/progress.h"
#include "chiaro/tonemap/contact_sheet.h"
#include "cli_util.h"

#include <chrono>
#include <fmt/format.h>

namespace chiaro::cli {

namespace fs = std::filesystem;

using json = nlohmann::json;

CompareCommand::CompareCommand(CLI::App& app)
    : m_cmd(app.add_subcommand("compare", "Contact sheet of operators with histogram and curves")) {
    CLI::App* cmp = m_cmd;
    cmp->add_option("IN", m_in, "Input HDR image")->required();
    cmp->add_option("-o,--output", m_out, "Contact sheet: .png, .jpg or .tif")->required();
    cmp->add_option("--ops", m_ops, "Comma-separated operators (default: all)")
        ->delimiter(',')
        ->check(CLI::IsMember(operatorNames()));
    cmp->add_option("--plot", m_plotPath, "Also write the histogram + curves plot alone (PNG)");
    cmp->add_option("--json", m_json,
                    "Write the statistics and, per operator, the parameters used and the time");
    cmp->add_option("--tile-width", m_tileWidth, "Width of each tile in pixels")
        ->capture_default_str();
    cmp->add_option("--columns", m_columns, "Tiles per row")->capture_default_str();
    cmp->add_flag("--progress", m_progress, "Show progress even when stderr is not a terminal");
    cmp->add_flag("--force", m_force, "Allow the output to overwrite the input");
    addOperatorOptions(cmp, m_operator);
    cmp->add_flag("--quality", m_quality,
                  "Score each operator with TMQI (Yeganeh & Wang 2013) under its tile and in "
                  "--json (images of at least 176x176 pixels)");
    cmp->footer("\nExample:\n  chiaro compare in.exr -o sheet.png --ops reinhard,drago,agx --plot "
                "curves.png");
}

int CompareCommand::run(const Logger& log, bool quiet) const {
    std::vector<Operator> ops;
    if (m_ops.empty())
        ops = allOperators();
    else
        for (const std::string& name : m_ops) ops.push_back(parseOperator(name));
    ToneMapSettings settings = toSettings(m_operator);
    for (Operator op : ops) settings.validate(op); // before the image is read
    checkSheetLayout(m_tileWidth, m_columns);
    if (fileKindOf(m_out) != FileKind::Integer)
        throw UsageError(fmt::format("{}: the contact sheet must be .png, .jpg or .tif", m_out));
    OutputSet outputs({m_in}, m_force);
    const fs::path out = outputs.add(m_out);
    const fs::path plotOut = m_plotPath.empty() ? fs::path() : outputs.add(m_plotPath);
    const fs::path jsonOut = m_json.empty() ? fs::path() : outputs.add(m_json);
    ImageInfo inputInfo;
    const Image scene = readInput(m_in, m_operator.maxPixels, &inputInfo);
    if (m_quality && (scene.width() < kTmqiMinSide || scene.height() < kTmqiMinSide))
        throw UsageError(fmt::format("{}: --quality needs at least {}x{} pixels (TMQI's window "
                                     "at its fifth scale); the image is {}x{}",
                                     m_in, kTmqiMinSide, kTmqiMinSide, scene.width(),
                                     scene.height()));
    applyFileUnits(m_operator, inputInfo, settings);
    std::vector<ToneMapResult> results;
    ProgressBar bar("compare", ops.size(),
                    quiet ? ProgressMode::Never
                          : (m_progress ? ProgressMode::Always : ProgressMode::Auto));
    for (Operator op : ops) {
        const auto t0 = std::chrono::steady_clock::now();
        results.push_back(toneMap(scene, op, settings));
        results.back().parameters["tonemap_ms"] =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0)
                .count();
        bar.add();
    }
    bar.finish();
    for (const auto& w : results.front().warnings) log.warn("{}: {}", m_in, w);
    std::vector<SheetEntry> entries;
    for (std::size_t i = 0; i < ops.size(); ++i) {
        entries.push_back({std::string(operatorName(ops[i])),
                           &results[i].display,
                           results[i].curve,
                           results[i].curveWorldPerInputUnit,
                           {}});
        if (!m_quality) continue;
        // A witness, not a judge: what the score leaves out is in docs/tonemapping.md.
        const TmqiResult q = tmqiOfLinearDisplay(scene, results[i].display);
        results[i].parameters["tmqi"] = tmqiJson(q);
        entries.back().note = fmt::format("TMQI {:.3f} (S {:.2f} N {:.2f})", q.Q, q.S, q.N);
    }
    const LuminanceStats& stats = results.front().stats;
    const Image sheet = makeContactSheet(
        entries, stats, std::filesystem::path(m_in).filename().string(), m_tileWidth, m_columns);
    outputs.write(out, [&](const fs::path& p) { writeImage(p, sheet); });
    if (!m_plotPath.empty())
        outputs.write(plotOut,
                      [&](const fs::path& p) { writeImage(p, makeCurvePlot(entries, stats)); });
    if (!m_json.empty()) {
        json j = {{"input", m_in}, {"output", m_out}, {"statistics", statsJson(stats)}};
        for (const auto& r : results) j["operators"].push_back(r.parameters);
        outputs.write(jsonOut, [&](const fs::path& p) { writeText(p, j.dump(2) + "\n"); });
    }
    outputs.commit();
    log.info("{} -> {} ({} operators)", m_in, m_out, ops.size());
    return 0;
}

} // namespace chiaro::cli
