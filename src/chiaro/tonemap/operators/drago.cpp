// drago: Drago et al. 2003 adaptive logarithmic mapping,
//     Ld = (Ldmax/100) / log10(Lwmax + 1) · ln(Lw + 1) / ln(2 + 8 (Lw/Lwmax)^(ln b / ln 0.5)).
#include "chiaro/core/error.h"
#include "chiaro/tonemap/operator_run.h"
#include "chiaro/tonemap/tone_curves.h"

namespace chiaro {

void DragoParams::validate() const {
    if (!(bias >= 0.5 && bias <= 1))
        throw ParameterError("bias", fmt::format("must be within [0.5, 1] (got {})", bias));
    if (!(ldmax > 0)) throw ParameterError("ldmax", "must be positive");
}

OperatorInfo dragoOperator() {
    return {
        .op = Operator::Drago,
        .name = "drago",
        .summary = "Drago et al. 2003 adaptive logarithmic mapping",
        .parameters = {{"bias", DragoParams{}.bias, 0.5, 1, "", "bias b"},
                       {"ldmax", DragoParams{}.ldmax, 0, std::numeric_limits<double>::infinity(),
                        "cd/m²", "display maximum"}},
        .curve = [](const ToneMapSettings& s) -> std::optional<glsl::GlobalCurve> {
            const DragoParams& d = s.drago;
            d.validate();
            glsl::GlobalCurve c = baseCurve(s);
            c.op = glsl::kToneDrago;
            c.bias = float(d.bias);
            c.ldmax = float(d.ldmax);
            return c;
        },
        .validate = [](const ToneMapSettings& s) { s.drago.validate(); },
        .apply =
            [](OperatorRun& run) {
                const DragoParams& d = run.settings.drago;
                auto& P = run.parameters();
                P["bias"] = d.bias;
                P["ldmax"] = d.ldmax;
                P["adaptation"] = run.logAverage();
                const GlobalToneCurve& g = *run.global;
                const float inv = g.scale, lwMax = g.lwMax, bias = g.bias, ldScale = g.ldScale;
                auto curve = [=](float L) __attribute__((always_inline)) {
                    return glsl::min(1.0f, drago2003(L, lwMax, bias, ldScale));
                };
                run.mapGlobal();
                run.tabulate([&](double Lw) { return double(curve(float(Lw) * inv)); });
            },
    };
}

} // namespace chiaro
