// The filmic curves of shaders/common/tone_curves.glsl (aces, aces-hill, hable,
// pbr-neutral, agx), each applied per channel to 2^EV · a / Lw_avg · C so mid grey lands
// where the curve expects it. A new curve of this kind is a function in tone_curves.glsl,
// a kTone* id in global_tone_map.glsl (and its case there), a functor in curve_functors.h,
// a case in global_curve_kernels.cpp and one entry here.
#include "chiaro/tonemap/curve_functors.h"
#include "chiaro/tonemap/operator_run.h"

namespace chiaro {

namespace {

// The registry entry of a per-channel curve `Curve` (a functor rgb -> rgb) that the GPU
// pass knows as `kShaderOp`.
template <class Curve, int kShaderOp>
OperatorInfo filmic(Operator op, std::string_view name, std::string_view summary) {
    return {
        .op = op,
        .name = name,
        .summary = summary,
        .parameters = {},
        .curve = [](const ToneMapSettings& s) -> std::optional<glsl::GlobalCurve> {
            glsl::GlobalCurve c = baseCurve(s);
            c.op = kShaderOp;
            return c;
        },
        .validate = nullptr,
        .apply =
            [](OperatorRun& run) {
                run.parameters()["key"] = run.key();
                const float k = run.global->scale;
                const Curve curve;
                run.mapGlobal();
                run.tabulate(
                    [&](double Lw) { return double(luminance(curve(glm::vec3(float(Lw) * k)))); });
            },
    };
}

} // namespace

OperatorInfo acesOperator() {
    return filmic<curves::Aces, glsl::kToneAces>(Operator::Aces, "aces",
                                                 "ACES filmic fit (Narkowicz 2015)");
}
OperatorInfo acesHillOperator() {
    return filmic<curves::AcesHill, glsl::kToneAcesHill>(Operator::AcesHill, "aces-hill",
                                                         "ACES RRT+ODT fit (Hill)");
}
OperatorInfo hableOperator() {
    return filmic<curves::Hable, glsl::kToneHable>(Operator::Hable, "hable",
                                                   "Hable 2010 (Uncharted 2) filmic curve");
}
OperatorInfo pbrNeutralOperator() {
    return filmic<curves::PbrNeutral, glsl::kTonePbrNeutral>(Operator::PbrNeutral, "pbr-neutral",
                                                             "Khronos PBR Neutral tone mapper");
}
OperatorInfo agxOperator() {
    return filmic<curves::Agx, glsl::kToneAgx>(Operator::Agx, "agx",
                                               "AgX (Sobotka), the Blender 4 default look");
}

} // namespace chiaro
