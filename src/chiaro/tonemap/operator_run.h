#pragma once
// What an operator's implementation gets from toneMap() and gives back: the image (its bad
// pixels already clamped), the settings, the statistics and, for a global operator, its
// curve resolved for this image; the operator maps the pixels (streaming global curves
// straight into the encoder), fills in the parameters it used and tabulates its curve.
//
// Each operator is one file under tonemap/operators/ that returns its registry entry
// (name, summary, parameters, GPU curve, checks, implementation); operators.cpp lists the
// entries, one line each.
#include "chiaro/tonemap/apply.h"
#include "chiaro/tonemap/operators.h"

#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace chiaro {

struct OperatorRun {
    const Image& scene;
    const ToneMapSettings& settings;
    float exposure;   ///< 2^EV
    float saturation; ///< s of C_d = (C_w / L_w)^s L_d
    const DisplayEncoder* encoder;
    DisplayOutput& out;
    std::optional<GlobalToneCurve> global; ///< the curve for this image (global operators)
    /// The frame luminance the operator is exposed for when it is not the image's own: the
    /// caller's (ToneMapSettings::frame) or a sequence's adapted one.
    std::optional<glsl::FrameLuminance> frame;
    ToneMapResult& result;
    bool streamed = false; ///< the operator wrote `out` (else it filled result.display)
    /// Per row, 1 where `scene` still holds bad pixels (a read-only input: mapGlobal cleans
    /// those rows span by span instead of toneMap copying the frame); null when clean.
    const std::vector<std::uint8_t>* dirtyRows = nullptr;
    /// For an operator with OperatorInfo::halfLuminance: the scene's luminance at half
    /// resolution from the statistics pass (computeLuminanceStats), its to consume; null
    /// when the scene is not the image as measured (bad pixels cleaned, blue shift).
    Image* halfLuminance = nullptr;

    const LuminanceStats& stats() const { return result.stats; }
    nlohmann::json& parameters() { return result.parameters; }
    double logAverage() const { return result.stats.logAverage > 0 ? result.stats.logAverage : 1; }
    double key() const { return settings.key.value_or(0.18); }

    /// The global curve (`global`) applied to every pixel by its SIMD kernel.
    void mapGlobal();
    /// The global curve Lw -> display in [0, 1], at 256 log-spaced world luminances over
    /// the image's range (the CSV and the contact sheet's plot).
    template <class LumCurve>
    void tabulate(const LumCurve& curve) {
        const LuminanceStats& s = result.stats;
        if (s.positive == 0) return;
        const double lo = s.min, hi = std::max(s.max, s.min * 2);
        constexpr int kSamples = 256;
        for (int i = 0; i < kSamples; ++i) {
            const double Lw = lo * std::pow(hi / lo, double(i) / (kSamples - 1));
            result.curve.push_back({Lw, curve(Lw), 0.0});
        }
    }
};

/// The fields every global curve shares (exposure, key, saturation; the rest at their
/// neutral values); each operator's curve sets its own.
glsl::GlobalCurve baseCurve(const ToneMapSettings& settings);

// The registry entries, one per file under tonemap/operators/.
OperatorInfo reinhardOperator();
OperatorInfo reinhardLocalOperator();
OperatorInfo segmentedOperator();
OperatorInfo durandOperator();
OperatorInfo wardHistogramOperator();
OperatorInfo mantiuk08Operator();
OperatorInfo wardContrastOperator();
OperatorInfo dragoOperator();
OperatorInfo acesOperator();
OperatorInfo acesHillOperator();
OperatorInfo hableOperator();
OperatorInfo pbrNeutralOperator();
OperatorInfo agxOperator();
OperatorInfo linearOperator();

} // namespace chiaro
