#pragma once
// The tone-mapping operators' options as a front end takes them — the CLI's --key auto,
// the Python module's key="auto" — and the settings they make. One table for every front
// end: the names are the registry's (OperatorParameter::name: "key", "sigma s", "nits per
// unit") plus the options every operator shares ("exposure", "saturation", "delta", "low
// percentile", "high percentile", "display model", "ward samples", "blue shift" …), so a
// parameter added to an operator is added here once and reaches every front end.
#include "chiaro/io/image_io.h"
#include "chiaro/tonemap/operators.h"

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace chiaro {

struct OperatorOptions {
    std::string key = "auto";   ///< "auto" (Reinhard 2002 JGT estimate) or a number
    std::string white = "auto"; ///< "auto", "max" or a number
    double exposure = 0, saturation = 1;
    double delta = 1e-5, lowPercentile = 1, highPercentile = 99;
    double phi = 8, epsilon = 0.05;
    int scales = 8;
    int layers = SegmentedParams{}.layers, analysisSize = SegmentedParams{}.analysisSize;
    double localWeight = SegmentedParams{}.localWeight, minRegion = SegmentedParams{}.minRegion;
    std::string sigmaS = "auto"; ///< "auto" (or 0: 2% of the long side) or pixels
    double sigmaR = DurandParams{}.sigmaR, baseContrast = DurandParams{}.baseContrast;
    std::string displayModel = "lcd";     ///< a preset or g=2.2:l=200:b=0.8:k=0.01:a=60
    std::string sceneAdaptation = "1000"; ///< cd/m², or "auto" (or 0)
    double contrastEnhancement = Mantiuk08Params{}.contrastEnhancement;
    double bias = 0.85, ldmax = 100, contrast = 100, fov = 40, nits = 179;
    bool sensitivity = false, veil = false, acuity = false, scotopic = false, human = false;
    std::string wardSamples = "pcond"; ///< "pcond" or "foveal"
    bool blueShift = false;
    std::uint64_t maxPixels = std::uint64_t(1) << 28; ///< inputs with more are refused
    /// Whether "nits per unit" / "ldmax" were given: without them a file's EXR
    /// whiteLuminance sets the units (applyFileUnits) and an HDR display's peak sets ldmax.
    bool nitsGiven = false, ldmaxGiven = false;
};

/// The options as the library's settings; the values are checked where they are used.
/// UsageError naming the option for a word that is not a number ("key" "bright").
ToneMapSettings toSettings(const OperatorOptions& o);
/// Without "nits per unit", a file's EXR whiteLuminance (cd/m² of RGB 1) sets the units.
void applyFileUnits(const OperatorOptions& o, const ImageInfo& info, ToneMapSettings& s);

/// Sets the option `name` (spaces or '_' between words: "sigma s", "sigma_s") from a
/// number, a string or a bool as the option takes it. UsageError for an unknown name (the
/// message lists the names) or a value of the wrong kind.
void setOperatorOption(OperatorOptions& o, std::string_view name, const nlohmann::json& value);
/// Every name setOperatorOption takes, in the table's order.
std::vector<std::string> operatorOptionNames();
/// The names among them that are flags (true or false; a command line's value-less option).
std::vector<std::string> operatorOptionFlags();

} // namespace chiaro
