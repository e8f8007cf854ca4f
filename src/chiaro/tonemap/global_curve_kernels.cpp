// Per-target global curves (global_curve_kernels.h); hwy/foreach_target.h compiles this
// file once per SIMD target. The loops are apply.h's and the curves curve_functors.h's,
// forced inline, so the compiler vectorises them for each target's instruction set.
#include "chiaro/tonemap/global_curve_kernels.h"

#include "chiaro/tonemap/apply.h"
#include "chiaro/tonemap/curve_functors.h"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "chiaro/tonemap/global_curve_kernels.cpp"
// clang-format off
#include <hwy/foreach_target.h> // IWYU pragma: keep
#include <hwy/highway.h>
// clang-format on

HWY_BEFORE_NAMESPACE();
namespace chiaro::kernels::HWY_NAMESPACE {

template <int kOp>
void LuminanceSpan(const GlobalToneCurve& g, const float* src, int n, int ch, float* dst) {
    const curves::Luminance<kOp> curve{g};
    if (g.saturation == 1.0f)
        detail::mapLuminanceRowPlainBody(src, n, ch, g.scale, curve, dst);
    else
        detail::mapLuminanceRowSaturated(src, n, ch, g.scale, g.saturation, curve, dst);
}

template <class Curve>
void ChannelSpan(const GlobalToneCurve& g, const float* src, int n, int ch, const Curve& curve,
                 float* dst) {
    detail::forPackedRgb(src, n, ch, dst, [&](const float* rgb, int m, float* d) {
        detail::mapChannelsSpan(rgb, m, g.scale, curve, d);
    });
}

void MapGlobalSpan(const GlobalToneCurve& g, const float* src, int n, int ch, float* dst) {
    switch (g.shaderOp) {
    case glsl::kToneLinear:
        return LuminanceSpan<glsl::kToneLinear>(g, src, n, ch, dst);
    case glsl::kToneReinhard:
        return LuminanceSpan<glsl::kToneReinhard>(g, src, n, ch, dst);
    case glsl::kToneWardContrast:
        return LuminanceSpan<glsl::kToneWardContrast>(g, src, n, ch, dst);
    case glsl::kToneDrago:
        return LuminanceSpan<glsl::kToneDrago>(g, src, n, ch, dst);
    case glsl::kToneAces:
        return ChannelSpan(g, src, n, ch, curves::Aces{}, dst);
    case glsl::kToneAcesHill:
        return ChannelSpan(g, src, n, ch, curves::AcesHill{}, dst);
    case glsl::kToneHable:
        return ChannelSpan(g, src, n, ch, curves::Hable{}, dst);
    case glsl::kTonePbrNeutral:
        return ChannelSpan(g, src, n, ch, curves::PbrNeutral{}, dst);
    default:
        return ChannelSpan(g, src, n, ch, curves::Agx{}, dst);
    }
}

} // namespace chiaro::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace chiaro::kernels {
HWY_EXPORT(MapGlobalSpan);

void mapGlobalSpan(const GlobalToneCurve& curve, const float* src, int count, int channels,
                   float* dst) {
    HWY_DYNAMIC_DISPATCH(MapGlobalSpan)(curve, src, count, channels, dst);
}
} // namespace chiaro::kernels
#endif
