#include "chiaro/tonemap/operators.h"

#include "chiaro/core/error.h"
#include "chiaro/tonemap/apply.h"
#include "chiaro/tonemap/global_tone_map.h"
#include "chiaro/tonemap/tone_curves.h"

#include <cmath>
#include <limits>

namespace chiaro {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
} // namespace

const std::vector<OperatorInfo>& operatorRegistry() {
    static const std::vector<OperatorInfo> registry = {
        {Operator::Reinhard,
         "reinhard",
         "Reinhard et al. 2002 photographic global operator, automatic key and white (JGT 2002)",
         true,
         {{"key", 0, 0, 1, "", "key a (middle grey); 0 or unset: automatic"},
          {"white", 0, 0, kInf, "scaled", "Lwhite; unset: automatic, 'max': the brightest"}}},
        {Operator::ReinhardLocal,
         "reinhard-local",
         "Reinhard et al. 2002 dodging-and-burning: a local scale per pixel from 8 Gaussians",
         false,
         {{"key", 0, 0, 1, "", "key a; unset: automatic"},
          {"phi", ReinhardLocalParams{}.phi, 1, 20, "", "sharpening"},
          {"epsilon", ReinhardLocalParams{}.epsilon, 0, 1, "",
           "contrast threshold of the scale selection"},
          {"scales", double(ReinhardLocalParams{}.scales), 1, 16, "",
           "number of scales (ratio 1.6)"}}},
        {Operator::WardHistogram,
         "ward-histogram",
         "Ward Larson et al. 1997 histogram adjustment with Radiance pcond's human-vision options",
         false,
         {{"ldmax", WardHistogramParams{}.ldmax, 0, kInf, "cd/m²", "display maximum"},
          {"contrast", WardHistogramParams{}.contrast, 1, kInf, "", "display contrast Ldmax/Ldmin"},
          {"fov", WardHistogramParams{}.fovDegrees, 0, 180, "°", "horizontal field of view"},
          {"nits per unit", WardHistogramParams{}.nitsPerUnit, 0, kInf, "cd/m² per unit",
           "input scale (179: Radiance)"},
          {"human", 0, 0, 1, "", "sensitivity, veil, acuity and scotopic loss (pcond -h)"}}},
        {Operator::WardContrast,
         "ward-contrast",
         "Ward 1994 contrast-based scale factor: one global scale from the log-average",
         true,
         {{"ldmax", WardContrastParams{}.ldmax, 0, kInf, "cd/m²", "display maximum"},
          {"nits per unit", WardContrastParams{}.nitsPerUnit, 0, kInf, "cd/m² per unit",
           "input scale (179: Radiance)"}}},
        {Operator::Drago,
         "drago",
         "Drago et al. 2003 adaptive logarithmic mapping",
         true,
         {{"bias", DragoParams{}.bias, 0.5, 1, "", "bias b"},
          {"ldmax", DragoParams{}.ldmax, 0, kInf, "cd/m²", "display maximum"}}},
        {Operator::Aces, "aces", "ACES filmic fit (Narkowicz 2015)", true, {}},
        {Operator::AcesHill, "aces-hill", "ACES RRT+ODT fit (Hill)", true, {}},
        {Operator::Hable, "hable", "Hable 2010 (Uncharted 2) filmic curve", true, {}},
        {Operator::PbrNeutral, "pbr-neutral", "Khronos PBR Neutral tone mapper", true, {}},
        {Operator::Agx, "agx", "AgX (Sobotka), the Blender 4 default look", true, {}},
        {Operator::Linear, "linear", "linear scaling a / Lw_avg, each channel clipped", true, {}},
    };
    return registry;
}

const OperatorInfo& operatorInfo(Operator op) {
    for (const auto& info : operatorRegistry())
        if (info.op == op) return info;
    throw Error("operator missing from the registry");
}

std::vector<std::string> operatorNames(bool gpuOnly) {
    std::vector<std::string> names;
    for (const auto& info : operatorRegistry())
        if (info.gpu || !gpuOnly) names.emplace_back(info.name);
    return names;
}

std::string_view operatorName(Operator op) {
    return operatorInfo(op).name;
}

void DragoParams::validate() const {
    if (!(bias >= 0.5 && bias <= 1))
        throw ParameterError("bias", fmt::format("must be within [0.5, 1] (got {})", bias));
    if (!(ldmax > 0)) throw ParameterError("ldmax", "must be positive");
}

void WardContrastParams::validate() const {
    if (!(nitsPerUnit > 0)) throw ParameterError("nits per unit", "must be positive");
    if (!(ldmax > 0)) throw ParameterError("ldmax", "must be positive");
}

void ToneMapSettings::validate() const {
    if (!(saturation > 0 && saturation <= 2))
        throw ParameterError("saturation",
                             fmt::format("must be within (0, 2] (got {})", saturation));
    if (!std::isfinite(exposureEv) || std::fabs(exposureEv) > 64)
        throw ParameterError("exposure",
                             fmt::format("must be within [-64, 64] EV (got {})", exposureEv));
    validateKey(key);
}

void ToneMapSettings::validate(Operator op) const {
    validate();
    switch (op) {
    case Operator::Reinhard:
        reinhard.validate();
        break;
    case Operator::ReinhardLocal:
        reinhardLocal.validate();
        break;
    case Operator::WardHistogram:
        ward.validate();
        break;
    case Operator::WardContrast:
        wardContrast.validate();
        break;
    case Operator::Drago:
        drago.validate();
        break;
    default: // the fixed curves have no parameters of their own
        break;
    }
}

Operator parseOperator(std::string_view name) {
    for (const auto& info : operatorRegistry())
        if (info.name == name) return info.op;
    std::string list;
    for (const auto& n : operatorNames()) list += (list.empty() ? "" : ", ") + n;
    throw UsageError(fmt::format("unknown operator '{}' (one of: {})", name, list));
}

const std::vector<Operator>& allOperators() {
    static const std::vector<Operator> ops = [] {
        std::vector<Operator> v;
        for (const auto& info : operatorRegistry()) v.push_back(info.op);
        return v;
    }();
    return ops;
}

namespace {

// World luminances to tabulate a global curve at: log-spaced over the image's range.
std::vector<double> curveSamples(const LuminanceStats& s) {
    std::vector<double> xs;
    if (s.positive == 0) return xs;
    const double lo = s.min, hi = std::max(s.max, s.min * 2);
    constexpr int kSamples = 256;
    for (int i = 0; i < kSamples; ++i)
        xs.push_back(lo * std::pow(hi / lo, double(i) / (kSamples - 1)));
    return xs;
}

template <class LumCurve>
void tabulate(ToneMapResult& r, const LumCurve& curve) {
    for (double Lw : curveSamples(r.stats)) r.curve.push_back({Lw, curve(Lw), 0.0});
}

} // namespace

std::optional<glsl::GlobalCurve> globalCurve(Operator op, const ToneMapSettings& settings) {
    glsl::GlobalCurve c{};
    c.exposure = float(std::exp2(settings.exposureEv));
    c.key = float(settings.key.value_or(0.18));
    c.whiteMode = glsl::kWhiteAuto;
    c.white = 1;
    c.saturation = float(settings.saturation);
    c.nitsPerUnit = 1;
    c.ldmax = 100;
    c.bias = 0.85f;
    switch (op) {
    case Operator::Linear:
        c.op = glsl::kToneLinear;
        return c;
    case Operator::Reinhard: {
        const ReinhardParams& rp = settings.reinhard;
        rp.validate();
        c.op = glsl::kToneReinhard;
        c.key = rp.key ? float(*rp.key) : 0.0f; // 0: automatic (JGT 2002)
        c.whiteMode = rp.white == ReinhardParams::White::Auto  ? glsl::kWhiteAuto
                      : rp.white == ReinhardParams::White::Max ? glsl::kWhiteMax
                                                               : glsl::kWhiteValue;
        c.white = float(rp.whiteValue);
        return c;
    }
    case Operator::WardContrast: {
        const auto& w = settings.wardContrast;
        w.validate();
        c.op = glsl::kToneWardContrast;
        c.nitsPerUnit = float(w.nitsPerUnit);
        c.ldmax = float(w.ldmax);
        return c;
    }
    case Operator::Drago: {
        const auto& d = settings.drago;
        d.validate();
        c.op = glsl::kToneDrago;
        c.bias = float(d.bias);
        c.ldmax = float(d.ldmax);
        return c;
    }
    case Operator::Aces:
    case Operator::AcesHill:
    case Operator::Hable:
    case Operator::PbrNeutral:
    case Operator::Agx:
        c.op = op == Operator::Aces         ? glsl::kToneAces
               : op == Operator::AcesHill   ? glsl::kToneAcesHill
               : op == Operator::Hable      ? glsl::kToneHable
               : op == Operator::PbrNeutral ? glsl::kTonePbrNeutral
                                            : glsl::kToneAgx;
        return c;
    case Operator::ReinhardLocal:
    case Operator::WardHistogram:
        return std::nullopt;
    }
    return std::nullopt;
}

glsl::FrameLuminance frameLuminance(const LuminanceStats& stats) {
    glsl::FrameLuminance f{};
    f.adapted = float(stats.logAverage);
    const bool haveRange = stats.positive > 0;
    f.low = haveRange ? float(stats.low) : 0.0f;
    f.high = haveRange ? float(stats.high) : 0.0f;
    f.maxLuminance = float(stats.max);
    return f;
}

GlobalToneCurve resolveGlobalCurve(const glsl::GlobalCurve& curve,
                                   const glsl::FrameLuminance& frame) {
    const glsl::GlobalExposure e = glsl::exposureScale(curve, frame);
    GlobalToneCurve c;
    c.shaderOp = curve.op;
    c.perChannel = curve.op >= glsl::kToneAces;
    c.scale = e.scale;
    c.saturation = curve.saturation;
    c.whiteSq = e.whiteSq;
    c.lwMax = e.lwMax;
    c.bias = curve.bias;
    c.ldScale = e.ldScale;
    return c;
}

std::optional<GlobalToneCurve> resolveGlobalCurve(Operator op, const ToneMapSettings& settings,
                                                  const LuminanceStats& stats) {
    const std::optional<glsl::GlobalCurve> curve = globalCurve(op, settings);
    if (!curve) return std::nullopt;
    return resolveGlobalCurve(*curve, frameLuminance(stats));
}

namespace {
ToneMapResult toneMapImpl(const Image& input, Image* mutableInput, Operator op,
                          const ToneMapSettings& settings, const EncodeOptions* encode);
} // namespace

ToneMapResult toneMap(const Image& scene, Operator op, const ToneMapSettings& settings,
                      const EncodeOptions* encode) {
    return toneMapImpl(scene, nullptr, op, settings, encode);
}

ToneMapResult toneMap(Image&& scene, Operator op, const ToneMapSettings& settings,
                      const EncodeOptions* encode) {
    return toneMapImpl(scene, &scene, op, settings, encode);
}

namespace {
ToneMapResult toneMapImpl(const Image& input, Image* mutableInput, Operator op,
                          const ToneMapSettings& settings, const EncodeOptions* encode) {
    if (input.empty()) throw UsageError("cannot tone-map an empty image");
    settings.validate();

    ToneMapResult r;
    r.stats = computeLuminanceStats(input, settings.stats);
    const Image* scene = &input;
    Image cleaned;
    if (r.stats.bad.total() > 0) {
        if (mutableInput) {
            sanitize(*mutableInput);
        } else {
            cleaned = input.clone();
            sanitize(cleaned);
            scene = &cleaned;
        }
        r.warnings.push_back(fmt::format("{} NaN, {} Inf and {} negative pixels clamped",
                                         r.stats.bad.nan, r.stats.bad.inf, r.stats.bad.negative));
        // Infinite pixels now hold the brightest finite value; re-measure.
        if (r.stats.bad.inf > 0) {
            const BadPixelCounts bad = r.stats.bad;
            r.stats = computeLuminanceStats(*scene, settings.stats);
            r.stats.bad = bad;
        }
    }
    if (r.stats.positive == 0) r.warnings.push_back("image is black: output is black");

    const float exposure = float(std::exp2(settings.exposureEv));
    const float sat = float(settings.saturation);
    const double logAvg = r.stats.logAverage > 0 ? r.stats.logAverage : 1.0;
    const double key = settings.key.value_or(0.18);
    std::optional<DisplayEncoder> encoder;
    if (encode) encoder.emplace(*encode);
    const DisplayEncoder* enc = encoder ? &*encoder : nullptr;
    DisplayOutput out; // global operators stream into it (encoded or float)
    bool streamed = false;
    auto lumCurve = [&](float scale, auto curve) {
        mapLuminance(*scene, scale, sat, curve, enc, out);
        streamed = true;
    };
    const std::optional<glsl::GlobalCurve> chosen = globalCurve(op, settings);
    std::optional<GlobalToneCurve> global;
    if (chosen)
        global =
            resolveGlobalCurve(*chosen, settings.frame ? *settings.frame : frameLuminance(r.stats));
    auto& P = r.parameters;
    P["operator"] = operatorName(op);
    P["exposure_ev"] = settings.exposureEv;
    P["saturation"] = settings.saturation;

    switch (op) {
    case Operator::Linear: {
        P["key"] = key;
        const float s = global->scale;
        lumCurve(s, [](float L) { return L; });
        tabulate(r, [&](double Lw) { return std::min(1.0, Lw * s); });
        break;
    }
    case Operator::Reinhard: {
        const ReinhardResolved rp = resolveReinhard(settings.reinhard, r.stats);
        P["key"] = rp.key;
        P["white"] = rp.white;
        P["key_estimated"] = rp.keyEstimated;
        P["white_estimated"] = rp.whiteEstimated;
        if (settings.frame) { // exposed for a given frame: report what the curve used
            P["key"] = global->scale * settings.frame->adapted / exposure;
            P["white"] = std::sqrt(double(global->whiteSq));
        }
        const double s = global->scale;
        const float w2 = global->whiteSq;
        lumCurve(float(s), ReinhardCurve{w2});
        tabulate(r, [&](double Lw) {
            return std::min(1.0, double(reinhardExtended(float(Lw * s), w2)));
        });
        break;
    }
    case Operator::ReinhardLocal: {
        ReinhardLocalReport rep;
        reinhardLocal(*scene, settings.reinhardLocal, r.stats, exposure, sat, &rep, enc, out);
        streamed = true;
        P["key"] = rep.resolved.key;
        P["key_estimated"] = rep.resolved.keyEstimated;
        P["phi"] = settings.reinhardLocal.phi;
        P["epsilon"] = settings.reinhardLocal.epsilon;
        P["scales"] = settings.reinhardLocal.scales;
        P["scale_histogram"] = rep.scaleHistogram;
        break; // local: no global curve
    }
    case Operator::WardHistogram: {
        WardHistogramReport rep;
        wardHistogram(*scene, settings.ward, exposure, sat, &rep, enc, out);
        streamed = true;
        const auto& w = settings.ward;
        P["nits_per_unit"] = w.nitsPerUnit;
        P["ldmax"] = w.ldmax;
        P["contrast"] = w.contrast;
        P["fov"] = w.fovDegrees;
        P["sensitivity"] = w.sensitivity;
        P["veil"] = w.veil;
        P["acuity"] = w.acuity;
        P["scotopic"] = w.scotopic;
        P["linear_fallback"] = rep.linear;
        P["iterations"] = rep.iterations;
        P["trimmed_fraction"] = rep.trimmedFraction;
        P["foveal_size"] = {rep.fovealWidth, rep.fovealHeight};
        P["adaptation_cd_m2"] = rep.adaptation;
        r.curve = rep.curve;
        r.curveWorldPerInputUnit = w.nitsPerUnit;
        break;
    }
    case Operator::WardContrast: {
        const auto& w = settings.wardContrast;
        const double Lwa = logAvg * w.nitsPerUnit;
        const double m = wardContrastScale(float(Lwa), float(w.ldmax));
        const float scale = global->scale;
        P["adaptation_cd_m2"] = Lwa;
        P["scale_factor"] = m;
        P["ldmax"] = w.ldmax;
        P["nits_per_unit"] = w.nitsPerUnit;
        lumCurve(scale, [](float L) { return std::min(L, 1.0f); });
        tabulate(r, [&](double Lw) { return std::min(1.0, Lw * scale); });
        break;
    }
    case Operator::Drago: {
        const auto& d = settings.drago;
        const float inv = global->scale, lwMax = global->lwMax;
        const float bias = global->bias, ldScale = global->ldScale;
        P["bias"] = d.bias;
        P["ldmax"] = d.ldmax;
        P["adaptation"] = logAvg;
        auto curve = [=](float L) __attribute__((always_inline)) {
            return glsl::min(1.0f, drago2003(L, lwMax, bias, ldScale));
        };
        lumCurve(inv, curve);
        tabulate(r, [&](double Lw) { return double(curve(float(Lw) * inv)); });
        break;
    }
    case Operator::Aces:
    case Operator::AcesHill:
    case Operator::Hable:
    case Operator::PbrNeutral:
    case Operator::Agx: {
        P["key"] = key;
        const float k = global->scale;
        auto run = [&](auto curve) {
            mapChannels(*scene, k, curve, enc, out);
            streamed = true;
            tabulate(r,
                     [&](double Lw) { return double(luminance(curve(glm::vec3(float(Lw) * k)))); });
        };
        if (op == Operator::Aces)
            run([](glm::vec3 c) __attribute__((always_inline)) { return acesNarkowicz(c); });
        if (op == Operator::AcesHill)
            run([](glm::vec3 c) __attribute__((always_inline)) { return acesHill(c); });
        if (op == Operator::Hable)
            run([](glm::vec3 c) __attribute__((always_inline)) { return hable(c); });
        if (op == Operator::PbrNeutral)
            run([](glm::vec3 c) __attribute__((always_inline)) { return pbrNeutral(c); });
        if (op == Operator::Agx)
            run([](glm::vec3 c) __attribute__((always_inline)) { return agx(c); });
        break;
    }
    }
    if (streamed) {
        r.display = std::move(out.display);
        r.encoded = std::move(out.encoded);
    } else if (enc) {
        r.encoded = encodeImage(r.display, *encode);
    }
    return r;
}
} // namespace

} // namespace chiaro
