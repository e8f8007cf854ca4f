// ward-contrast: Ward 1994's contrast-based scale factor, one global scale from the
// log-average world luminance in cd/m²:
//     m = (1.219 + (Ldmax/2)^0.4)^2.5 / (1.219 + Lwa^0.4)^2.5 / Ldmax.
#include "chiaro/core/error.h"
#include "chiaro/tonemap/operator_run.h"
#include "chiaro/tonemap/tone_curves.h"

namespace chiaro {

void WardContrastParams::validate() const {
    if (!(nitsPerUnit > 0)) throw ParameterError("nits per unit", "must be positive");
    if (!(ldmax > 0)) throw ParameterError("ldmax", "must be positive");
}

OperatorInfo wardContrastOperator() {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    return {
        .op = Operator::WardContrast,
        .name = "ward-contrast",
        .summary = "Ward 1994 contrast-based scale factor: one global scale from the log-average",
        .parameters = {{"ldmax", WardContrastParams{}.ldmax, 0, kInf, "cd/m²", "display maximum"},
                       {"nits per unit", WardContrastParams{}.nitsPerUnit, 0, kInf,
                        "cd/m² per unit", "input scale (179: Radiance)"}},
        .curve = [](const ToneMapSettings& s) -> std::optional<glsl::GlobalCurve> {
            const WardContrastParams& w = s.wardContrast;
            w.validate();
            glsl::GlobalCurve c = baseCurve(s);
            c.op = glsl::kToneWardContrast;
            c.nitsPerUnit = float(w.nitsPerUnit);
            c.ldmax = float(w.ldmax);
            return c;
        },
        .validate = [](const ToneMapSettings& s) { s.wardContrast.validate(); },
        .apply =
            [](OperatorRun& run) {
                const WardContrastParams& w = run.settings.wardContrast;
                const double Lwa = run.logAverage() * w.nitsPerUnit;
                auto& P = run.parameters();
                P["adaptation_cd_m2"] = Lwa;
                P["scale_factor"] = wardContrastScale(float(Lwa), float(w.ldmax));
                P["ldmax"] = w.ldmax;
                P["nits_per_unit"] = w.nitsPerUnit;
                const float scale = run.global->scale;
                run.mapGlobal();
                run.tabulate([&](double Lw) { return std::min(1.0, Lw * scale); });
            },
    };
}

} // namespace chiaro
