// linear: display = clamp(2^EV · a / Lw_avg · C), Reinhard's scaling without a curve.
#include "chiaro/tonemap/operator_run.h"

namespace chiaro {

OperatorInfo linearOperator() {
    return {
        .op = Operator::Linear,
        .name = "linear",
        .summary = "linear scaling a / Lw_avg, each channel clipped",
        .parameters = {},
        .curve = [](const ToneMapSettings& s) -> std::optional<glsl::GlobalCurve> {
            glsl::GlobalCurve c = baseCurve(s);
            c.op = glsl::kToneLinear;
            return c;
        },
        .validate = nullptr,
        .apply =
            [](OperatorRun& run) {
                run.parameters()["key"] = run.key();
                const float s = run.global->scale;
                run.mapGlobal();
                run.tabulate([&](double Lw) { return std::min(1.0, Lw * s); });
            },
    };
}

} // namespace chiaro
