// Per-target display encoding (encode_kernels.h). This file is compiled once per SIMD
// target: hwy/foreach_target.h includes it again for each.
#include "chiaro/io/encode_kernels.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <stdexcept>

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "chiaro/io/encode_kernels.cpp"
// foreach_target.h must come first, then the per-target headers.
// clang-format off
#include <hwy/foreach_target.h> // IWYU pragma: keep
#include <hwy/highway.h>
#include "chiaro/core/simd_math-inl.h"
// clang-format on

HWY_BEFORE_NAMESPACE();
namespace chiaro::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <EncodeTransfer kTransfer, class D, class V = hn::VFromD<D>>
HWY_INLINE V Transfer(D d, V v, V invGamma) {
    if constexpr (kTransfer == EncodeTransfer::Srgb) {
        const V u = hn::Sqrt(hn::Sqrt(v)); // exactly rounded, so the same on every target
        V c = hn::Add(hn::Set(d, -0.3060371627f), hn::Mul(u, hn::Set(d, 0.06487336761f)));
        c = hn::Add(hn::Set(d, 0.6387697314f), hn::Mul(u, c));
        c = hn::Add(hn::Set(d, -0.8389655447f), hn::Mul(u, c));
        c = hn::Add(hn::Set(d, 1.360225677f), hn::Mul(u, c));
        c = hn::Add(hn::Set(d, 0.1407767627f), hn::Mul(u, c));
        c = hn::Add(hn::Set(d, -0.05964174829f), hn::Mul(u, c));
        return hn::IfThenElse(hn::Le(v, hn::Set(d, 0.0031308f)), hn::Mul(v, hn::Set(d, 12.92f)), c);
    } else if constexpr (kTransfer == EncodeTransfer::Gamma) {
        return chiaro::HWY_NAMESPACE::FastPow(d, hn::Add(v, hn::Set(d, 1e-30f)), invGamma);
    } else {
        return v;
    }
}

// N values (any channel) -> N codes. Rounding to nearest even by the float adder: adding
// 1.5 * 2^23 leaves the rounded integer in the low bits. No clamp is needed: the offset is
// in (-1/2, 1/2), so the sum is within (-1/2, maxCode + 1/2).
template <EncodeTransfer kTransfer, class T, class D, class V = hn::VFromD<D>>
HWY_INLINE void EncodeVector(D d, const float* src, V offset, V invGamma, V maxCode, T* dst) {
    const hn::RebindToSigned<D> di;
    V v = hn::LoadU(d, src);
    v = hn::IfThenElseZero(hn::Gt(v, hn::Zero(d)), hn::Min(v, hn::Set(d, 1.0f))); // NaN -> 0
    const V magic = hn::Set(d, 12582912.0f);
    const V y = hn::Add(hn::Mul(Transfer<kTransfer>(d, v, invGamma), maxCode), offset);
    const auto codes = hn::Sub(hn::BitCast(di, hn::Add(y, magic)), hn::BitCast(di, magic));
    const hn::Rebind<T, D> dt;
    if constexpr (sizeof(T) == 1)
        hn::StoreU(hn::U8FromU32(hn::BitCast(hn::RebindToUnsigned<D>(), codes)), dt, dst);
    else
        hn::StoreU(hn::DemoteTo(dt, codes), dt, dst);
}

// 8-bit sRGB codes without dither, exact, from Srgb8Table.
template <class D, class V = hn::VFromD<D>>
HWY_INLINE void EncodeSrgb8Vector(D d, const float* src, const std::uint32_t* table,
                                  std::uint8_t* dst) {
    const hn::RebindToSigned<D> di;
    V v = hn::LoadU(d, src);
    v = hn::IfThenElseZero(hn::Gt(v, hn::Zero(d)), v); // NaN and negatives -> 0
    // Positive floats order as their bits: clamp as integers to [2^-14, below 1].
    auto bits = hn::BitCast(di, v);
    bits = hn::Min(hn::Max(bits, hn::Set(di, int(Srgb8Table::kFirstBits))),
                   hn::Set(di, int(Srgb8Table::kLastBits)));
    const auto bucket =
        hn::Sub(hn::ShiftRight<16>(bits), hn::Set(di, int(Srgb8Table::kFirstBits >> 16)));
    const auto entry = hn::GatherIndex(di, reinterpret_cast<const std::int32_t*>(table), bucket);
    const auto low = hn::And(bits, hn::Set(di, 0xffff));
    const auto threshold = hn::And(entry, hn::Set(di, 0x1ffff));
    // base + 1, less one (the mask's -1) where the value is below the threshold.
    const auto code = hn::Add(hn::Add(hn::ShiftRight<17>(entry), hn::Set(di, 1)),
                              hn::VecFromMask(di, hn::Gt(threshold, low)));
    const hn::Rebind<std::uint8_t, D> d8;
    hn::StoreU(hn::U8FromU32(hn::BitCast(hn::RebindToUnsigned<D>(), code)), d8, dst);
}

// The span is encoded as a flat run of 3 values per pixel (RGB rows are read as they lie
// in memory, no de-interleaving); rows with other strides are packed to RGB first, 256
// pixels at a time. vectorFn(src, i, dst) encodes the N values from src to dst, i being
// their index in the chunk; the last values of a chunk go through one zero-padded vector,
// so they get the same arithmetic.
template <class T, class VectorFn>
HWY_INLINE void ForEachVector(const float* src, int count, int channels, T* dst,
                              VectorFn&& vectorFn) {
    const hn::ScalableTag<float> d;
    const int N = int(hn::Lanes(d));
    constexpr int kMaxLanes = int(HWY_MAX_BYTES / sizeof(float));
    constexpr int kChunk = 256;
    HWY_ALIGN float packed[3 * kChunk];
    for (int c0 = 0; c0 < count; c0 += kChunk) {
        const int n = std::min(kChunk, count - c0), values = 3 * n;
        const float* s = src + std::size_t(c0) * std::size_t(channels);
        if (channels != 3) {
            for (int x = 0; x < n; ++x)
                for (int c = 0; c < 3; ++c) packed[3 * x + c] = s[std::size_t(x) * channels + c];
            s = packed;
        }
        T* o = dst + std::size_t(c0) * 3;
        int i = 0;
        for (; i + N <= values; i += N) vectorFn(s + i, i, o + i);
        if (i < values) {
            HWY_ALIGN float tail[kMaxLanes] = {};
            T codes[kMaxLanes];
            std::memcpy(tail, s + i, sizeof(float) * std::size_t(values - i));
            vectorFn(tail, i, codes);
            std::memcpy(o + i, codes, sizeof(T) * std::size_t(values - i));
        }
    }
}

template <EncodeTransfer kTransfer, class T>
void EncodeSpanT(const float* src, int count, int channels, const EncodeSpanArgs& args, T* dst) {
    const hn::ScalableTag<float> d;
    const auto invGamma = hn::Set(d, args.invGamma), maxCode = hn::Set(d, args.maxCode);
    // The offsets cover a chunk and a vector more (EncodeSpanArgs), so the padded last
    // vector reads them in bounds.
    const float* offsets = args.valueOffsets;
    ForEachVector(src, count, channels, dst, [&](const float* s, int i, T* o) {
        const auto offset = offsets ? hn::LoadU(d, offsets + i) : hn::Zero(d);
        EncodeVector<kTransfer>(d, s, offset, invGamma, maxCode, o);
    });
}

void EncodeSrgb8(const float* src, int count, int channels, std::uint8_t* dst) {
    const hn::ScalableTag<float> d;
    const std::uint32_t* table = Srgb8Table::get().entries;
    ForEachVector(src, count, channels, dst,
                  [&](const float* s, int, std::uint8_t* o) { EncodeSrgb8Vector(d, s, table, o); });
}

template <class T>
void EncodeSpanAny(const float* src, int count, int channels, const EncodeSpanArgs& args, T* dst) {
    if constexpr (sizeof(T) == 1)
        if (args.transfer == EncodeTransfer::Srgb && !args.valueOffsets)
            return EncodeSrgb8(src, count, channels, dst);
    switch (args.transfer) {
    case EncodeTransfer::Srgb:
        return EncodeSpanT<EncodeTransfer::Srgb>(src, count, channels, args, dst);
    case EncodeTransfer::Gamma:
        return EncodeSpanT<EncodeTransfer::Gamma>(src, count, channels, args, dst);
    case EncodeTransfer::Linear:
        return EncodeSpanT<EncodeTransfer::Linear>(src, count, channels, args, dst);
    }
}

void EncodeSpan8(const float* src, int count, int channels, const EncodeSpanArgs& args,
                 std::uint8_t* dst) {
    EncodeSpanAny(src, count, channels, args, dst);
}
void EncodeSpan16(const float* src, int count, int channels, const EncodeSpanArgs& args,
                  std::uint16_t* dst) {
    EncodeSpanAny(src, count, channels, args, dst);
}

} // namespace chiaro::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace chiaro::kernels {

namespace {
int exactSrgb8(std::uint32_t bits) {
    const double v = double(std::bit_cast<float>(bits));
    const double e = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
    return int(std::floor(255.0 * e + 0.5));
}
} // namespace

const Srgb8Table& Srgb8Table::get() {
    static const Srgb8Table table = [] {
        Srgb8Table t{};
        for (int b = 0; b < kBuckets; ++b) {
            const std::uint32_t first = kFirstBits + (std::uint32_t(b) << 16);
            const int base = exactSrgb8(first);
            const int last = exactSrgb8(first | 0xffffu);
            if (last > base + 1) throw std::logic_error("sRGB table: two code steps in one bucket");
            std::uint32_t threshold = 0x10000u; // none
            if (last > base) {                  // the first low half-word whose code is base + 1
                std::uint32_t lo = 0, hi = 0xffffu;
                while (lo < hi) {
                    const std::uint32_t mid = (lo + hi) / 2;
                    if (exactSrgb8(first | mid) > base)
                        hi = mid;
                    else
                        lo = mid + 1;
                }
                threshold = lo;
            }
            t.entries[b] = (std::uint32_t(base) << 17) | threshold;
        }
        return t;
    }();
    return table;
}

HWY_EXPORT(EncodeSpan8);
HWY_EXPORT(EncodeSpan16);

void encodeSpan(const float* src, int count, int channels, const EncodeSpanArgs& args,
                std::uint8_t* dst) {
    HWY_DYNAMIC_DISPATCH(EncodeSpan8)(src, count, channels, args, dst);
}
void encodeSpan(const float* src, int count, int channels, const EncodeSpanArgs& args,
                std::uint16_t* dst) {
    HWY_DYNAMIC_DISPATCH(EncodeSpan16)(src, count, channels, args, dst);
}
} // namespace chiaro::kernels
#endif
