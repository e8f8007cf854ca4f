#pragma once
// The HDR display signals on the CPU: shaders/common/hdr_display.glsl compiled as C++
// (PQ, HLG with its reference OOTF, BT.709 -> BT.2020). DisplayEncoder (encode.h) uses
// them for `tonemap --display pq|hlg`.
#include "chiaro/core/glsl.h"

namespace chiaro::glsl {
#include "common/hdr_display.glsl"
} // namespace chiaro::glsl

namespace chiaro {
using glsl::bt709ToBt2020;
using glsl::hlgDecodeDisplay;
using glsl::hlgEncodeDisplay;
using glsl::hlgInverseOetf;
using glsl::hlgOetf;
using glsl::hlgSystemGamma;
using glsl::pqDecode;
using glsl::pqEncode;
} // namespace chiaro
