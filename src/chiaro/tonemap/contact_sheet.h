#pragma once
// Figures that compare tone-mapping operators on one image:
//  - a contact sheet: each operator's result as a labelled tile, with the image's
//    statistics in a header, and the curve plot below;
//  - the curve plot: the luminance histogram of the input (log axis) with each
//    operator's global tone curve drawn over it, so one sees where the pixels are and
//    what each curve does there. Local operators have no global curve and are listed
//    as such in the legend.
#include "chiaro/core/image.h"
#include "chiaro/tonemap/luminance_stats.h"

#include <array>
#include <string>
#include <vector>

namespace chiaro {

struct SheetEntry {
    std::string label;
    const Image* display = nullptr;           ///< linear display RGB
    std::vector<std::array<double, 3>> curve; ///< {world, display [0,1], ...}; empty = local
    double curveWorldPerInputUnit = 1;        ///< e.g. 179 when the curve's world is cd/m^2
    std::string note;                         ///< after the label under the tile (a score)
};

Image makeCurvePlot(const std::vector<SheetEntry>& entries, const LuminanceStats& stats,
                    int width = 900, int height = 420);

/// ParameterError unless the tile width is within 16..4096 pixels and the columns 1..64 (a
/// sheet is at most 64 × 4096 pixels wide).
void checkSheetLayout(int tileWidth, int columns);

Image makeContactSheet(const std::vector<SheetEntry>& entries, const LuminanceStats& stats,
                       const std::string& title, int tileWidth = 320, int columns = 4);

} // namespace chiaro
