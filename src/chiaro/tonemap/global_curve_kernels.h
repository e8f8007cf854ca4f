#pragma once
// The global curves' span loop as SIMD kernels (core/simd.h: one per target, chosen at run
// time). The curves are shaders/common/global_tone_map.glsl's, the functions the GPU pass
// runs, compiled per target and vectorised by the compiler (the formulas stay written
// once, in GLSL); only exactly rounded operations, so every target gives the same bits.
#include "chiaro/tonemap/operators.h"

namespace chiaro::kernels {

/// `count` pixels of `channels` (3 or 4) floats of a sanitised scene -> packed linear
/// display RGB in [0, 1] through `curve` (GlobalToneCurve: which curve, its scale and
/// parameters, the saturation exponent).
void mapGlobalSpan(const GlobalToneCurve& curve, const float* src, int count, int channels,
                   float* dst);

} // namespace chiaro::kernels
