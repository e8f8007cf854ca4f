// ward-histogram: Ward Larson, Rushmeier & Piatko 1997 histogram adjustment with Radiance
// pcond's human-vision options (ward_histogram.h).
#include "chiaro/tonemap/operator_run.h"

namespace chiaro {

OperatorInfo wardHistogramOperator() {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const WardHistogramParams d;
    return {
        .op = Operator::WardHistogram,
        .name = "ward-histogram",
        .summary = "Ward Larson et al. 1997 histogram adjustment with Radiance pcond's "
                   "human-vision options",
        .parameters = {{"ldmax", d.ldmax, 0, kInf, "cd/m²", "display maximum"},
                       {"contrast", d.contrast, 1, kInf, "", "display contrast Ldmax/Ldmin"},
                       {"fov", d.fovDegrees, 0, 180, "°", "horizontal field of view"},
                       {"nits per unit", d.nitsPerUnit, 0, kInf, "cd/m² per unit",
                        "input scale (179: Radiance)"},
                       {"human", 0, 0, 1, "",
                        "sensitivity, veil, acuity and scotopic loss (pcond -h)"}},
        .curve = nullptr, // the curve comes from the image's histogram: CPU only
        .validate = [](const ToneMapSettings& s) { s.ward.validate(); },
        .apply =
            [](OperatorRun& run) {
                const WardHistogramParams& w = run.settings.ward;
                WardHistogramReport rep;
                wardHistogram(run.scene, w, run.exposure, run.saturation, &rep, run.encoder,
                              run.out);
                run.streamed = true;
                auto& P = run.parameters();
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
                run.result.curve = rep.curve;
                run.result.curveWorldPerInputUnit = w.nitsPerUnit;
            },
    };
}

} // namespace chiaro
