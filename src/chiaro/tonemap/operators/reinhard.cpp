// reinhard: Reinhard et al. 2002, eq. 4 with the automatic key and white of the JGT 2002
// paper (reinhard.h has the formulas).
#include "chiaro/tonemap/operator_run.h"
#include "chiaro/tonemap/tone_curves.h"

namespace chiaro {

OperatorInfo reinhardOperator() {
    return {
        .op = Operator::Reinhard,
        .name = "reinhard",
        .summary = "Reinhard et al. 2002 photographic global operator, automatic key and white "
                   "(JGT 2002)",
        .parameters = {{"key", 0, 0, 1, "", "key a (middle grey); 0 or unset: automatic"},
                       {"white", 0, 0, std::numeric_limits<double>::infinity(), "scaled",
                        "Lwhite; unset: automatic, 'max': the brightest"}},
        .curve = [](const ToneMapSettings& s) -> std::optional<glsl::GlobalCurve> {
            const ReinhardParams& rp = s.reinhard;
            rp.validate();
            glsl::GlobalCurve c = baseCurve(s);
            c.op = glsl::kToneReinhard;
            c.key = rp.key ? float(*rp.key) : 0.0f; // 0: automatic (JGT 2002)
            c.whiteMode = rp.white == ReinhardParams::White::Auto  ? glsl::kWhiteAuto
                          : rp.white == ReinhardParams::White::Max ? glsl::kWhiteMax
                                                                   : glsl::kWhiteValue;
            c.white = float(rp.whiteValue);
            return c;
        },
        .validate = [](const ToneMapSettings& s) { s.reinhard.validate(); },
        .apply =
            [](OperatorRun& run) {
                const ReinhardResolved rp = resolveReinhard(run.settings.reinhard, run.stats());
                auto& P = run.parameters();
                P["key"] = rp.key;
                P["white"] = rp.white;
                P["key_estimated"] = rp.keyEstimated;
                P["white_estimated"] = rp.whiteEstimated;
                const GlobalToneCurve& g = *run.global;
                if (run.frame) { // exposed for a given frame: what the curve used
                    P["key"] = g.scale * run.frame->adapted / run.exposure;
                    P["white"] = std::sqrt(double(g.whiteSq));
                }
                const double s = g.scale;
                const float w2 = g.whiteSq;
                run.mapGlobal();
                run.tabulate([&](double Lw) {
                    return std::min(1.0, double(reinhardExtended(float(Lw * s), w2)));
                });
            },
    };
}

} // namespace chiaro
