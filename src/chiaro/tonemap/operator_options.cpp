#include "chiaro/tonemap/operator_options.h"

#include "chiaro/core/error.h"

#include <charconv>
#include <cmath>
#include <functional>

namespace chiaro {

namespace {

/// A word that must be a finite number: ParameterError naming the parameter otherwise.
double numberOf(const std::string& parameter, const std::string& s, const char* words) {
    double v = 0;
    const char* end = s.data() + s.size();
    const auto [at, ec] = std::from_chars(s.data(), end, v);
    if (ec != std::errc() || at != end || !std::isfinite(v))
        throw ParameterError(parameter, fmt::format("must be {} (got '{}')", words, s));
    return v;
}

using json = nlohmann::json;

/// The value's kind is checked here, its range by the settings that use it.
double asNumber(std::string_view name, const json& v) {
    if (!v.is_number() || v.is_boolean())
        throw UsageError(fmt::format("{} takes a number (got {})", name, v.dump()));
    return v.get<double>();
}
bool asBool(std::string_view name, const json& v) {
    if (!v.is_boolean())
        throw UsageError(fmt::format("{} takes true or false (got {})", name, v.dump()));
    return v.get<bool>();
}
std::string asString(std::string_view name, const json& v) {
    if (!v.is_string()) throw UsageError(fmt::format("{} takes a string (got {})", name, v.dump()));
    return v.get<std::string>();
}
/// A word or a number ("auto", 0.18): kept as the word the CLI would have read.
std::string asWordOrNumber(std::string_view name, const json& v) {
    if (v.is_string()) return v.get<std::string>();
    return fmt::format("{}", asNumber(name, v));
}
int asInt(std::string_view name, const json& v) {
    const double d = asNumber(name, v);
    if (d != std::floor(d) || std::abs(d) > 1e9)
        throw UsageError(fmt::format("{} takes a whole number (got {})", name, v.dump()));
    return int(d);
}

struct Setter {
    std::string_view name;
    std::function<void(OperatorOptions&, std::string_view, const json&)> set;
    bool isFlag = false;
};

template <class T>
Setter number(std::string_view name, T OperatorOptions::*field) {
    return {name, [field](OperatorOptions& o, std::string_view n, const json& v) {
                if constexpr (std::is_same_v<T, int>)
                    o.*field = asInt(n, v);
                else
                    o.*field = T(asNumber(n, v));
            }};
}
/// A number whose being given matters (OperatorOptions::nitsGiven, ldmaxGiven).
Setter givenNumber(std::string_view name, double OperatorOptions::*field,
                   bool OperatorOptions::*given) {
    return {name, [field, given](OperatorOptions& o, std::string_view n, const json& v) {
                o.*field = asNumber(n, v);
                o.*given = true;
            }};
}
Setter flag(std::string_view name, bool OperatorOptions::*field) {
    return {
        name,
        [field](OperatorOptions& o, std::string_view n, const json& v) { o.*field = asBool(n, v); },
        true};
}
Setter word(std::string_view name, std::string OperatorOptions::*field, bool numbersToo) {
    return {name, [field, numbersToo](OperatorOptions& o, std::string_view n, const json& v) {
                o.*field = numbersToo ? asWordOrNumber(n, v) : asString(n, v);
            }};
}

const std::vector<Setter>& setters() {
    static const std::vector<Setter> table = {
        number("exposure", &OperatorOptions::exposure),
        number("saturation", &OperatorOptions::saturation),
        word("key", &OperatorOptions::key, true),
        word("white", &OperatorOptions::white, true),
        number("delta", &OperatorOptions::delta),
        number("low percentile", &OperatorOptions::lowPercentile),
        number("high percentile", &OperatorOptions::highPercentile),
        number("phi", &OperatorOptions::phi),
        number("epsilon", &OperatorOptions::epsilon),
        number("scales", &OperatorOptions::scales),
        number("layers", &OperatorOptions::layers),
        number("local weight", &OperatorOptions::localWeight),
        number("min region", &OperatorOptions::minRegion),
        number("analysis size", &OperatorOptions::analysisSize),
        word("sigma s", &OperatorOptions::sigmaS, true),
        number("sigma r", &OperatorOptions::sigmaR),
        number("base contrast", &OperatorOptions::baseContrast),
        word("display model", &OperatorOptions::displayModel, false),
        number("contrast enhancement", &OperatorOptions::contrastEnhancement),
        word("scene adaptation", &OperatorOptions::sceneAdaptation, true),
        number("bias", &OperatorOptions::bias),
        givenNumber("ldmax", &OperatorOptions::ldmax, &OperatorOptions::ldmaxGiven),
        number("contrast", &OperatorOptions::contrast),
        number("fov", &OperatorOptions::fov),
        givenNumber("nits per unit", &OperatorOptions::nits, &OperatorOptions::nitsGiven),
        flag("sensitivity", &OperatorOptions::sensitivity),
        flag("veil", &OperatorOptions::veil),
        flag("acuity", &OperatorOptions::acuity),
        flag("scotopic", &OperatorOptions::scotopic),
        flag("human", &OperatorOptions::human),
        word("ward samples", &OperatorOptions::wardSamples, false),
        flag("blue shift", &OperatorOptions::blueShift),
        {"max pixels",
         [](OperatorOptions& o, std::string_view n, const json& v) {
             const double d = asNumber(n, v);
             if (d < 1 || d != std::floor(d) || d > 1e15)
                 throw UsageError(
                     fmt::format("{} takes a whole number of pixels (got {})", n, v.dump()));
             o.maxPixels = std::uint64_t(d);
         }},
    };
    return table;
}

} // namespace

void setOperatorOption(OperatorOptions& o, std::string_view name, const nlohmann::json& value) {
    std::string spaced(name);
    for (char& c : spaced)
        if (c == '_' || c == '-') c = ' ';
    for (const Setter& s : setters())
        if (s.name == spaced) return s.set(o, s.name, value);
    std::string names;
    for (const Setter& s : setters()) names += (names.empty() ? "" : ", ") + std::string(s.name);
    throw UsageError(
        fmt::format("unknown tone-mapping option '{}' (the options: {})", name, names));
}

std::vector<std::string> operatorOptionFlags() {
    std::vector<std::string> names;
    for (const Setter& s : setters())
        if (s.isFlag) names.emplace_back(s.name);
    return names;
}

std::vector<std::string> operatorOptionNames() {
    std::vector<std::string> names;
    for (const Setter& s : setters()) names.emplace_back(s.name);
    return names;
}

ToneMapSettings toSettings(const OperatorOptions& o) {
    ToneMapSettings s;
    s.exposureEv = o.exposure;
    s.saturation = o.saturation;
    s.stats.delta = o.delta;
    s.stats.lowPercentile = o.lowPercentile;
    s.stats.highPercentile = o.highPercentile;
    if (o.key != "auto") {
        s.reinhard.key = s.reinhardLocal.key = s.segmented.key = s.key =
            numberOf("key", o.key, "'auto' or a number");
    }
    if (o.white == "auto")
        s.reinhard.white = ReinhardParams::White::Auto;
    else if (o.white == "max")
        s.reinhard.white = ReinhardParams::White::Max;
    else {
        s.reinhard.white = ReinhardParams::White::Value;
        s.reinhard.whiteValue = numberOf("white", o.white, "'auto', 'max' or a number");
    }
    s.reinhardLocal.phi = o.phi;
    s.reinhardLocal.epsilon = o.epsilon;
    s.reinhardLocal.scales = o.scales;
    s.segmented.layers = o.layers;
    s.segmented.localWeight = o.localWeight;
    s.segmented.minRegion = o.minRegion;
    s.segmented.analysisSize = o.analysisSize;
    if (o.sigmaS != "auto") { // 0, as `chiaro operators` lists the default, is auto too
        const double sigma = numberOf("sigma s", o.sigmaS, "'auto' or pixels");
        if (sigma != 0) s.durand.sigmaS = sigma;
    }
    s.durand.sigmaR = o.sigmaR;
    s.durand.baseContrast = o.baseContrast;
    s.mantiuk08.display = DisplayModel::parse(o.displayModel);
    if (o.ldmaxGiven) s.mantiuk08.display.peak = o.ldmax;
    s.mantiuk08.contrastEnhancement = o.contrastEnhancement;
    // 0, as `chiaro operators` lists automatic, is auto too.
    const double sceneY = o.sceneAdaptation == "auto"
                              ? 0.0
                              : numberOf("scene adaptation", o.sceneAdaptation, "'auto' or cd/m²");
    if (sceneY == 0)
        s.mantiuk08.sceneAdaptation.reset();
    else
        s.mantiuk08.sceneAdaptation = sceneY;
    s.mantiuk08.nitsPerUnit = o.nits;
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
    if (o.wardSamples != "pcond" && o.wardSamples != "foveal")
        throw ParameterError("ward samples",
                             fmt::format("must be pcond or foveal (got '{}')", o.wardSamples));
    s.ward.samples = o.wardSamples == "foveal" ? WardSamples::Foveal : WardSamples::Pcond;
    s.blueShift = o.blueShift;
    return s;
}

void applyFileUnits(const OperatorOptions& o, const ImageInfo& info, ToneMapSettings& s) {
    if (!o.nitsGiven && info.whiteLuminance)
        s.ward.nitsPerUnit = s.wardContrast.nitsPerUnit = s.mantiuk08.nitsPerUnit =
            *info.whiteLuminance;
}

} // namespace chiaro
