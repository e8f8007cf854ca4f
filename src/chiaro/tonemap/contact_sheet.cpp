#include "chiaro/tonemap/contact_sheet.h"

#include "chiaro/core/error.h"
#include "chiaro/io/canvas.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace chiaro {

namespace {

const glm::vec3 kBackground(0.015f), kInk(0.85f), kGrid(0.05f), kBars(0.12f);

// A palette of distinguishable colours (linear values of Tableau-like hues), one per
// operator of the registry before it repeats.
glm::vec3 paletteColour(std::size_t i) {
    static const glm::vec3 kPalette[] = {
        {0.05f, 0.25f, 0.75f}, {0.95f, 0.35f, 0.02f}, {0.05f, 0.55f, 0.05f}, {0.80f, 0.04f, 0.04f},
        {0.35f, 0.18f, 0.60f}, {0.35f, 0.15f, 0.10f}, {0.85f, 0.30f, 0.60f}, {0.45f, 0.45f, 0.45f},
        {0.55f, 0.55f, 0.02f}, {0.02f, 0.60f, 0.70f}, {0.95f, 0.85f, 0.30f}, {0.60f, 0.90f, 0.45f},
        {0.95f, 0.55f, 0.45f}, {0.90f, 0.65f, 0.85f}, {0.55f, 0.30f, 0.10f}};
    return kPalette[i % std::size(kPalette)];
}

std::string formatLuminance(double v) {
    return fmt::format("{:.3g}", v);
}

} // namespace

Image makeCurvePlot(const std::vector<SheetEntry>& entries, const LuminanceStats& stats, int width,
                    int height) {
    const int left = 60, right = 190, top = 30, bottom = 50;
    // Tall enough for the legend: one 20-pixel line per curve.
    height = std::max(height, top + 20 * int(entries.size()) + bottom);
    Canvas c(width, height, kBackground);
    const int pw = width - left - right, ph = height - top - bottom;
    c.text(left, 20, "luminance histogram (grey) and tone curves: display value vs world luminance",
           kInk, 14);
    if (stats.positive == 0 || !(stats.max > stats.min)) {
        c.text(left, top + ph / 2, "no positive luminance range to plot", kInk, 16);
        return std::move(c.image());
    }
    const double lo = std::log10(stats.min), hi = std::log10(stats.max);
    auto xOf = [&](double L) { return float(left + (std::log10(L) - lo) / (hi - lo) * pw); };
    auto yOf = [&](double v) { return float(top + (1.0 - v) * ph); };

    // Histogram: rebin the statistics' fine histogram into 120 log-spaced bars.
    constexpr int kBars = 120;
    std::vector<double> bars(kBars, 0.0);
    const auto& h = stats.histogram;
    for (int b = 0; b < LuminanceHistogram::kBins; ++b) {
        const auto n = h.counts[std::size_t(b)];
        if (!n) continue;
        const double centre = std::bit_cast<float>(std::uint32_t(b) << LuminanceHistogram::kShift);
        const int i = std::clamp(
            int((std::log10(std::max(centre, stats.min)) - lo) / (hi - lo) * kBars), 0, kBars - 1);
        bars[std::size_t(i)] += double(n);
    }
    const double peak = *std::max_element(bars.begin(), bars.end());
    for (int i = 0; i < kBars; ++i) {
        const int x0 = left + i * pw / kBars, x1 = left + (i + 1) * pw / kBars;
        const int bh = peak > 0 ? int(bars[std::size_t(i)] / peak * ph * 0.95) : 0;
        c.fillRect(x0, top + ph - bh, std::max(1, x1 - x0 - 1), bh, glm::vec3(0.12f));
    }
    // Axes and grid: decades on x, quarters on y.
    for (int d = int(std::ceil(lo)); d <= int(std::floor(hi)); ++d) {
        const float x = xOf(std::pow(10.0, d));
        c.line(x, float(top), x, float(top + ph), kGrid, 1.0f);
        c.text(int(x) - 12, top + ph + 18, fmt::format("1e{}", d), kInk, 12);
    }
    for (int q = 0; q <= 4; ++q) {
        const float y = yOf(q / 4.0);
        c.line(float(left), y, float(left + pw), y, kGrid, 1.0f);
        c.text(left - 36, int(y) + 4, fmt::format("{:.2f}", q / 4.0), kInk, 12);
    }
    c.text(left + pw / 2 - 80, height - 12, "world luminance (input units, log)", kInk, 13);
    // Curves and legend.
    int legendY = top + 10;
    for (std::size_t e = 0; e < entries.size(); ++e) {
        const glm::vec3 col = paletteColour(e);
        const auto& curve = entries[e].curve;
        const double toInput = 1.0 / entries[e].curveWorldPerInputUnit;
        for (std::size_t i = 1; i < curve.size(); ++i) {
            const double a = curve[i - 1][0] * toInput, b = curve[i][0] * toInput;
            if (a < stats.min || b > stats.max) continue; // keep inside the plot
            c.line(xOf(a), yOf(curve[i - 1][1]), xOf(b), yOf(curve[i][1]), col, 2.0f);
        }
        c.fillRect(left + pw + 15, legendY - 9, 18, 4, col);
        c.text(left + pw + 40, legendY - 3, entries[e].label + (curve.empty() ? " (local)" : ""),
               kInk, 13);
        legendY += 20;
    }
    return std::move(c.image());
}

void checkSheetLayout(int tileWidth, int columns) {
    if (tileWidth < 16 || tileWidth > 4096)
        throw ParameterError("tile width",
                             fmt::format("must be within 16..4096 pixels (got {})", tileWidth));
    if (columns < 1 || columns > 64)
        throw ParameterError("columns", fmt::format("must be within 1..64 (got {})", columns));
}

Image makeContactSheet(const std::vector<SheetEntry>& entries, const LuminanceStats& stats,
                       const std::string& title, int tileWidth, int columns) {
    if (entries.empty()) return Image(1, 1, 3);
    const Image* first = entries.front().display;
    const double aspect = double(first->height()) / double(first->width());
    checkSheetLayout(tileWidth, columns);
    const int tileH = std::max(16, int(tileWidth * aspect));
    const int label = 24, pad = 8, header = 56;
    columns = std::max(1, std::min(columns, int(entries.size())));
    const int rows = int((entries.size() + std::size_t(columns) - 1) / std::size_t(columns));
    const int width = columns * (tileWidth + pad) + pad;
    const Image plot = makeCurvePlot(entries, stats, std::max(600, width - 2 * pad), 420);
    const int height = header + rows * (tileH + label + pad) + pad + plot.height() + pad;
    Canvas c(width, height, kBackground);
    c.text(pad, 22, title, kInk, 18);
    c.text(pad, 44,
           fmt::format("log-average {}  min {}  max {}  dynamic range {:.1f} stops (robust {:.1f})",
                       formatLuminance(stats.logAverage), formatLuminance(stats.min),
                       formatLuminance(stats.max), stats.dynamicRangeStops(),
                       stats.robustDynamicRangeStops()),
           kInk, 13);
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const int col = int(i) % columns, row = int(i) / columns;
        const int x = pad + col * (tileWidth + pad), y = header + row * (tileH + label + pad);
        c.paste(*entries[i].display, x, y, tileWidth, tileH);
        c.fillRect(x, y + tileH + 4, 10, 10, paletteColour(i));
        c.text(x + 16, y + tileH + 15,
               entries[i].note.empty() ? entries[i].label
                                       : entries[i].label + "  " + entries[i].note,
               kInk, 14);
    }
    const int plotY = header + rows * (tileH + label + pad) + pad;
    c.paste(plot, pad, plotY, plot.width(), plot.height());
    return std::move(c.image());
}

} // namespace chiaro
