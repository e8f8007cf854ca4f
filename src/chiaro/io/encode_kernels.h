#pragma once
// The display encoder's inner loop as SIMD kernels (core/simd.h: one per target, chosen
// at run time, the same bits on each). DisplayEncoder (encode.h) calls them for the sRGB,
// gamma and linear transfers; the HDR signals (PQ, HLG) stay on its scalar path.
//
// For each pixel of a span, for each of R, G, B:
//   v    = clamp(src, 0, 1)                      NaN -> 0
//   e    = sRGB OETF(v) | fastPow(v + 1e-30, 1/gamma) | v
//   code = round(e * maxCode + offset)           to nearest, ties to even
// offset is 0 (plain rounding) or a dither threshold less 1/2, from (-1/2, 1/2): ordered
// or blue-noise dithering (the same as floor(e * maxCode + threshold) but at exact ties).
// 8-bit sRGB without dither (the common case) is exact: code = round(255 OETF(v)), the
// OETF in double, read from a table (Srgb8Table below). Otherwise the sRGB OETF is
// 1.055 v^(1/2.4) - 0.055 as a degree-6 polynomial in v^(1/4) (two square roots), least
// squares over [0.0031308, 1] (bench/fit_srgb.py): at most 4.4e-4 of an 8-bit code and
// 0.12 of a 16-bit code from the exact curve; 12.92 v below 0.0031308.
#include <cstdint>

namespace chiaro::kernels {

enum class EncodeTransfer : int { Srgb, Gamma, Linear };

struct EncodeSpanArgs {
    EncodeTransfer transfer = EncodeTransfer::Srgb;
    float invGamma = 1.0f / 2.2f;
    float maxCode = 255; ///< 255 or 65535
    /// Dither offsets, one per value (three per pixel), for the span's first 256 pixels
    /// and 16 more (read by the last, padded vector); the span repeats them every 256
    /// pixels (a multiple of the dither tile). nullptr: no dither.
    const float* valueOffsets = nullptr;
};

/// round(255 OETF(v)) for every float v in [2^-14, 1), from its bits: the top 16 (sign 0,
/// exponent, 7 mantissa bits) pick a bucket, over which the code rises by at most one
/// (7 mantissa bits are the fewest for which that holds near v = 1/2), and the low 16
/// bits are compared with the bucket's threshold. One 32-bit entry per bucket:
/// (code at the bucket's start << 17) | threshold (65536: none in this bucket).
/// Below 2^-14 the code is 0, from 1 up 255. Built once, in double precision.
struct Srgb8Table {
    static constexpr std::uint32_t kFirstBits = 0x38800000u; ///< 2^-14
    static constexpr std::uint32_t kLastBits = 0x3f7fffffu;  ///< the float below 1
    static constexpr int kBuckets = int((kLastBits >> 16) - (kFirstBits >> 16)) + 1;
    std::uint32_t entries[kBuckets];
    static const Srgb8Table& get();
};

/// `count` pixels of `channels` floats (the first three are encoded) -> packed RGB codes.
void encodeSpan(const float* src, int count, int channels, const EncodeSpanArgs& args,
                std::uint8_t* dst);
void encodeSpan(const float* src, int count, int channels, const EncodeSpanArgs& args,
                std::uint16_t* dst);

} // namespace chiaro::kernels
