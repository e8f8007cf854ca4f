#pragma once
// What `tonemap`, `compare` and `info` share: the tone-mapping operators' options (one set,
// spelled as the operator registry names the parameters), reading the input image, and the
// luminance statistics as JSON.
#include "chiaro/core/image.h"
#include "chiaro/io/image_io.h"
#include "chiaro/metrics/tmqi.h"
#include "chiaro/tonemap/operators.h"

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace chiaro::cli {

struct OperatorOptions {
    std::string key = "auto", white = "auto";
    double exposure = 0, saturation = 1;
    double delta = 1e-5, lowPercentile = 1, highPercentile = 99;
    double phi = 8, epsilon = 0.05;
    int scales = 8;
    int layers = SegmentedParams{}.layers, analysisSize = SegmentedParams{}.analysisSize;
    double localWeight = SegmentedParams{}.localWeight, minRegion = SegmentedParams{}.minRegion;
    std::string sigmaS = "auto";
    double sigmaR = DurandParams{}.sigmaR, baseContrast = DurandParams{}.baseContrast;
    std::string displayModel = "lcd", sceneAdaptation = "1000";
    double contrastEnhancement = Mantiuk08Params{}.contrastEnhancement;
    double bias = 0.85, ldmax = 100, contrast = 100, fov = 40, nits = 179;
    bool sensitivity = false, veil = false, acuity = false, scotopic = false, human = false;
    std::string wardSamples = "pcond";
    bool blueShift = false;
    std::uint64_t maxPixels = std::uint64_t(1) << 28;
    CLI::Option* nitsOption = nullptr;  ///< set by addOperatorOptions: was --nits-per-unit given?
    CLI::Option* ldmaxOption = nullptr; ///< likewise for --ldmax
};

void addOperatorOptions(CLI::App* app, OperatorOptions& o);
/// The options as the library's settings; the values are checked where they are used.
ToneMapSettings toSettings(const OperatorOptions& o);
nlohmann::json statsJson(const LuminanceStats& s);
/// TMQI's scores and statistics: {"Q", "S", "N", "scales", "brightness", "contrast",
/// "mean_luma", "mean_block_std"}.
nlohmann::json tmqiJson(const TmqiResult& t);
Image readInput(const std::filesystem::path& path, std::uint64_t maxPixels,
                ImageInfo* info = nullptr);
/// Without --nits-per-unit, a file's EXR whiteLuminance (cd/m² of RGB 1) sets the units.
void applyFileUnits(const OperatorOptions& o, const ImageInfo& info, ToneMapSettings& s);

} // namespace chiaro::cli
