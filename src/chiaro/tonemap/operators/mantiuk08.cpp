// mantiuk08: Mantiuk, Daly & Kerofsky 2008 display-adaptive tone mapping (mantiuk08.h).
#include "chiaro/tonemap/operator_run.h"

namespace chiaro {

OperatorInfo mantiuk08Operator() {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const Mantiuk08Params d;
    return {
        .op = Operator::Mantiuk08,
        .name = "mantiuk08",
        .summary = "Mantiuk, Daly & Kerofsky 2008: the global curve that best keeps the visible "
                   "contrasts on the given display (optimised per image)",
        .parameters = {{"contrast enhancement", d.contrastEnhancement, 0, 10, "",
                        "scale of the scene contrasts to preserve (>1 enhances)"},
                       {"scene adaptation", *d.sceneAdaptation, 0, 1e8, "cd/m²",
                        "adaptation of the scene's sensitivity; 0: each background's own"},
                       {"nits per unit", d.nitsPerUnit, 0, kInf, "cd/m² per unit",
                        "input scale (179: Radiance)"}},
        .curve = nullptr, // the curve comes from the image's contrasts: CPU only
        .validate = [](const ToneMapSettings& s) { s.mantiuk08.validate(); },
        .apply =
            [](OperatorRun& run) {
                const Mantiuk08Params& m = run.settings.mantiuk08;
                Mantiuk08Report rep;
                mantiuk08(run.scene, m, run.exposure, run.saturation, &rep, run.encoder, run.out,
                          run.settings.sequence);
                run.streamed = true;
                auto& P = run.parameters();
                P["display_model"] = m.display.describe();
                P["display_black_cd_m2"] = m.display.luminance(0);
                P["display_peak_cd_m2"] = m.display.luminance(1);
                P["display_range_log10"] = m.display.dynamicRange();
                P["contrast_enhancement"] = m.contrastEnhancement;
                if (m.sceneAdaptation)
                    P["scene_adaptation_cd_m2"] = *m.sceneAdaptation;
                else
                    P["scene_adaptation_cd_m2"] = "auto";
                P["nits_per_unit"] = m.nitsPerUnit;
                P["pixels_per_degree"] = m.pixelsPerDegree;
                P["iterations"] = rep.curve.iterations;
                P["converged"] = rep.curve.converged;
                P["variables"] = rep.curve.variables;
                P["equations"] = rep.curve.equations;
                if (rep.outOfRange)
                    run.result.warnings.push_back(
                        "luminance outside 1e-8 … 1e8 cd/m² (check --nits-per-unit): those "
                        "pixels are not in the contrast statistics");
                run.result.curve = rep.table;
                run.result.curveWorldPerInputUnit = m.nitsPerUnit * double(run.exposure);
            },
    };
}

} // namespace chiaro
