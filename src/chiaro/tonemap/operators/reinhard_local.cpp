// reinhard-local: Reinhard et al. 2002 dodging and burning (reinhard_local.h).
#include "chiaro/tonemap/operator_run.h"

namespace chiaro {

OperatorInfo reinhardLocalOperator() {
    return {
        .op = Operator::ReinhardLocal,
        .name = "reinhard-local",
        .summary = "Reinhard et al. 2002 dodging-and-burning: a local scale per pixel from 8 "
                   "Gaussians",
        .parameters = {{"key", 0, 0, 1, "", "key a; unset: automatic"},
                       {"phi", ReinhardLocalParams{}.phi, 1, 20, "", "sharpening"},
                       {"epsilon", ReinhardLocalParams{}.epsilon, 0, 1, "",
                        "contrast threshold of the scale selection"},
                       {"scales", double(ReinhardLocalParams{}.scales), 1, 16, "",
                        "number of scales (ratio 1.6)"}},
        .curve = nullptr, // local: no global curve; the renderer has its own GPU passes
        .validate = [](const ToneMapSettings& s) { s.reinhardLocal.validate(); },
        .apply =
            [](OperatorRun& run) {
                const ReinhardLocalParams& p = run.settings.reinhardLocal;
                ReinhardLocalReport rep;
                reinhardLocal(run.scene, p, run.stats(), run.exposure, run.saturation, &rep,
                              run.encoder, run.out, run.halfLuminance);
                run.streamed = true;
                auto& P = run.parameters();
                P["key"] = rep.resolved.key;
                P["key_estimated"] = rep.resolved.keyEstimated;
                P["phi"] = p.phi;
                P["epsilon"] = p.epsilon;
                P["scales"] = p.scales;
                P["scale_histogram"] = rep.scaleHistogram;
            },
        .gpuLocal = true,
        .halfLuminance = true,
    };
}

} // namespace chiaro
