// durand02: Durand & Dorsey 2002 bilateral base/detail decomposition (durand.h).
#include "chiaro/tonemap/operator_run.h"

namespace chiaro {

OperatorInfo durandOperator() {
    const DurandParams d;
    return {
        .op = Operator::Durand02,
        .name = "durand02",
        .summary = "Durand & Dorsey 2002: bilateral-filter base layer compressed, detail kept "
                   "(bilateral grid)",
        .parameters = {{"sigma s", 0, 0, 1e4, "px", "spatial sigma; unset: 2% of the long side"},
                       {"sigma r", d.sigmaR, 0, 100, "ln", "range sigma"},
                       {"base contrast", d.baseContrast, 0, 100, "ln",
                        "range of the compressed base layer"}},
        .curve = nullptr, // local: no global curve; the renderer has its own GPU passes
        .validate = [](const ToneMapSettings& s) { s.durand.validate(); },
        .apply =
            [](OperatorRun& run) {
                DurandReport rep;
                // Exposed for another frame luminance (a sequence's adapted one): the anchor
                // moves by the ratio, as the renderer's durand02 follows its eye adaptation.
                const double anchor = run.frame && run.frame->adapted > 0
                                          ? std::log(double(run.frame->adapted) / run.logAverage())
                                          : 0.0;
                durand(run.scene, run.settings.durand, run.stats(), run.exposure, run.saturation,
                       &rep, run.encoder, run.out, anchor);
                run.streamed = true;
                auto& P = run.parameters();
                P["sigma_s"] = rep.sigmaS;
                P["sigma_r"] = run.settings.durand.sigmaR;
                P["base_contrast"] = run.settings.durand.baseContrast;
                P["base_low"] = rep.baseLow;
                P["base_high"] = rep.baseHigh;
                P["anchor"] = anchor;
                P["compression"] = rep.compression;
                P["colour_saturation"] = rep.saturation;
                P["grid"] = {rep.gridWidth, rep.gridHeight, rep.gridDepth};
            },
        .gpuLocal = true,
    };
}

} // namespace chiaro
