// segmented: Yee & Pattanaik 2003 segmentation into regions, Reinhard's curve adapted to
// each (segmented.h).
#include "chiaro/tonemap/operator_run.h"

namespace chiaro {

OperatorInfo segmentedOperator() {
    const SegmentedParams d;
    return {
        .op = Operator::Segmented,
        .name = "segmented",
        .summary = "Yee & Pattanaik 2003 segmentation: regions of similar luminance over "
                   "layers, Reinhard's curve adapted to each region",
        .parameters = {{"key", 0, 0, 1, "", "key a; unset: automatic"},
                       {"layers", double(d.layers), 1, 64, "",
                        "segmentation layers (bins 0.5-2 log10)"},
                       {"local weight", d.localWeight, 0, 1, "",
                        "c: 0 global adaptation, 1 each region's own"},
                       {"min region", d.minRegion, 0, 0.5, "",
                        "smaller groups are assimilated (fraction of the image)"},
                       {"analysis size", double(d.analysisSize), 16, 16384, "px",
                        "long side of the segmented image"}},
        .curve = nullptr, // local: no global curve, CPU only
        .validate = [](const ToneMapSettings& s) { s.segmented.validate(); },
        .apply =
            [](OperatorRun& run) {
                const SegmentedParams& p = run.settings.segmented;
                SegmentedReport rep;
                segmented(run.scene, p, run.stats(), run.exposure, run.saturation, &rep,
                          run.encoder, run.out, run.settings.sequence);
                run.streamed = true;
                auto& P = run.parameters();
                P["key"] = rep.resolved.key;
                P["key_estimated"] = rep.resolved.keyEstimated;
                P["layers"] = p.layers;
                P["local_weight"] = p.localWeight;
                P["min_region"] = p.minRegion;
                P["analysis"] = {{"width", rep.analysisWidth},
                                 {"height", rep.analysisHeight},
                                 {"factor", rep.factor}};
                P["groups_per_layer"] = rep.groupsPerLayer;
                P["regions_per_layer"] = rep.regionsPerLayer;
            },
    };
}

} // namespace chiaro
