#include "chiaro/io/encode.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/core/parallel.h"
#include "chiaro/core/target_clones.h"
#include "chiaro/io/encode_kernels.h"
#include "chiaro/io/hdr_display.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace chiaro::glsl {
#include "common/dither.glsl"
} // namespace chiaro::glsl

namespace chiaro {

float encodeTransfer(float linear, Transfer transfer, float gamma, float peakNits) {
    const float x = std::clamp(linear, 0.0f, 1.0f);
    switch (transfer) {
    case Transfer::Pq:
        return glsl::pqEncode(x * peakNits);
    case Transfer::Hlg:
        return glsl::hlgEncodeDisplay(glm::vec3(x * peakNits), peakNits).x;
    case Transfer::Srgb:
        return srgbOetf(x);
    case Transfer::Gamma:
        return std::pow(x, 1.0f / gamma);
    case Transfer::Linear:
        return x;
    }
    return x;
}

const std::array<float, 64>& bayer8() {
    // The formula of shaders/common/dither.glsl, which the GPU evaluates per pixel.
    static const std::array<float, 64> table = [] {
        std::array<float, 64> t{};
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) t[std::size_t(y * 8 + x)] = glsl::bayer8(x, y);
        return t;
    }();
    return table;
}

namespace {

// Void-and-cluster (Ulichney 1993) on a 64x64 torus with a Gaussian energy of sigma 1.5.
std::array<float, 64 * 64> makeBlueNoise() {
    constexpr int N = 64, kCount = N * N;
    std::array<float, kCount> kernel{};
    for (int dy = 0; dy < N; ++dy)
        for (int dx = 0; dx < N; ++dx) {
            const int ddx = std::min(dx, N - dx), ddy = std::min(dy, N - dy);
            kernel[std::size_t(dy * N + dx)] =
                std::exp(-float(ddx * ddx + ddy * ddy) / (2 * 2.25f));
        }
    std::vector<std::uint8_t> on(kCount, 0);
    std::vector<float> energy(kCount, 0.0f);
    auto toggle = [&](int i, float sign) {
        const int x0 = i % N, y0 = i / N;
        for (int y = 0; y < N; ++y)
            for (int x = 0; x < N; ++x)
                energy[std::size_t(y * N + x)] +=
                    sign * kernel[std::size_t(((y - y0 + N) % N) * N + (x - x0 + N) % N)];
        on[std::size_t(i)] = sign > 0;
    };
    auto extreme = [&](bool wantOn, bool wantMax) {
        int best = -1;
        for (int i = 0; i < kCount; ++i) {
            if (bool(on[std::size_t(i)]) != wantOn) continue;
            if (best < 0 || (wantMax ? energy[std::size_t(i)] > energy[std::size_t(best)]
                                     : energy[std::size_t(i)] < energy[std::size_t(best)]))
                best = i;
        }
        return best;
    };
    // Initial pattern: 10% random points, relaxed until the tightest cluster is the largest void.
    std::mt19937 rng(20261212u);
    const int initial = kCount / 10;
    for (int placed = 0; placed < initial;) {
        const int i = int(rng() % kCount);
        if (!on[std::size_t(i)]) toggle(i, +1), ++placed;
    }
    for (;;) {
        const int cluster = extreme(true, true);
        toggle(cluster, -1);
        const int voidIdx = extreme(false, false);
        if (voidIdx == cluster) {
            toggle(cluster, +1);
            break;
        }
        toggle(voidIdx, +1);
    }
    std::vector<int> rank(kCount, 0);
    const std::vector<std::uint8_t> prototype = on;
    const std::vector<float> prototypeEnergy = energy;
    for (int r = initial - 1; r >= 0; --r) { // phase 1: remove tightest clusters
        const int c = extreme(true, true);
        toggle(c, -1);
        rank[std::size_t(c)] = r;
    }
    on = prototype, energy = prototypeEnergy;
    for (int r = initial; r < kCount; ++r) { // phases 2-3: fill largest voids
        const int v = extreme(false, false);
        toggle(v, +1);
        rank[std::size_t(v)] = r;
    }
    std::array<float, kCount> out{};
    for (int i = 0; i < kCount; ++i)
        out[std::size_t(i)] = (float(rank[std::size_t(i)]) + 0.5f) / float(kCount);
    return out;
}

} // namespace

const std::array<float, 64 * 64>& blueNoise64() {
    static const std::array<float, 64 * 64> table = makeBlueNoise();
    return table;
}

const std::vector<std::string>& ditherNames() {
    static const std::vector<std::string> names = {"none", "ordered", "blue-noise"};
    return names;
}

Dither parseDither(std::string_view name) {
    if (name == "none") return Dither::None;
    if (name == "ordered") return Dither::Ordered;
    if (name == "blue-noise") return Dither::BlueNoise;
    throw UsageError(fmt::format("unknown dither '{}' (none, ordered, blue-noise)", name));
}

namespace {

// The HDR signals' row encoder (the SDR transfers go through encode_kernels.h) runs in
// three small loops over a chunk held in L1, each written so GCC 12 vectorises it.
constexpr int kChunkPixels = 256;

// 1. Gather the RGB channels and clamp to [0,1] (NaN -> 0).
CHIARO_AVX2_CLONES void gatherClamped(const float* src, int pixels, int stride, float* out) {
    for (int x = 0; x < pixels; ++x)
        for (int c = 0; c < 3; ++c) {
            const float v = src[x * stride + c];
            out[3 * x + c] = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;
        }
}

// 2b. The HDR display signals, per pixel (BT.2020 mixes the channels; HLG's OOTF needs
//     the luminance).
void applyHdrDisplay(float* v, int pixels, Transfer transfer, float peakNits) {
    for (int x = 0; x < pixels; ++x) {
        float* p = v + 3 * x;
        const glm::vec3 nits = glsl::bt709ToBt2020(glm::vec3(p[0], p[1], p[2])) * peakNits;
        const glm::vec3 e =
            transfer == Transfer::Pq
                ? glm::vec3(glsl::pqEncode(nits.x), glsl::pqEncode(nits.y), glsl::pqEncode(nits.z))
                : glsl::hlgEncodeDisplay(nits, peakNits);
        p[0] = e.x, p[1] = e.y, p[2] = e.z;
    }
}

// 3. Quantise, rounding to nearest (no dither) ...
template <class T>
CHIARO_AVX2_CLONES void quantiseNearest(const float* v, int count, float maxCode, T* dst) {
    for (int i = 0; i < count; ++i) {
        const float code = v[i] * maxCode + 0.5f;
        dst[i] = T(code < maxCode ? code : maxCode);
    }
}

// ... or with a dither threshold per pixel.
template <class T>
CHIARO_AVX2_CLONES void quantise(const float* v, int pixels, float maxCode, const float* offsets,
                                 int offsetMask, int x0, T* dst) {
    for (int x = 0; x < pixels; ++x) {
        const float offset = offsets[(x0 + x) & offsetMask];
        for (int c = 0; c < 3; ++c) {
            const float code = v[3 * x + c] * maxCode + offset;
            dst[3 * x + c] = T(code < maxCode ? code : maxCode);
        }
    }
}

} // namespace

void EncodeOptions::validate() const {
    if (bits != 8 && bits != 16)
        throw ParameterError("bits", fmt::format("must be 8 or 16 (got {})", bits));
    if (transfer == Transfer::Gamma && !(gamma > 0.0f && gamma <= 10.0f))
        throw ParameterError("gamma", fmt::format("must be within (0, 10] (got {})", gamma));
    if (hdr() && !(peakNits > 0.0f && peakNits <= 10000.0f))
        throw ParameterError("peak nits",
                             fmt::format("must be within (0, 10000] cd/m² (got {})", peakNits));
}

DisplayEncoder::DisplayEncoder(const EncodeOptions& options) : m_options(options) {
    options.validate();
    m_maxCode = options.bits == 8 ? 255.0f : 65535.0f;
    if (options.dither == Dither::Ordered) m_thresholds = bayer8().data(), m_tile = 8;
    if (options.dither == Dither::BlueNoise) m_thresholds = blueNoise64().data(), m_tile = 64;
    if (m_thresholds) {
        // Per tile row, each threshold less 1/2 three times (R, G, B), for 256 pixels from any
        // column of the tile: what encodeSpan reads.
        m_valueOffsets.resize(std::size_t(m_tile * kValueOffsetsRow));
        for (int ty = 0; ty < m_tile; ++ty)
            for (int x = 0; x < kValueOffsetsRow / 3; ++x)
                for (int c = 0; c < 3; ++c)
                    m_valueOffsets[std::size_t(ty * kValueOffsetsRow + 3 * x + c)] =
                        m_thresholds[ty * m_tile + (x & (m_tile - 1))] - 0.5f;
    }
}

template <class T>
void DisplayEncoder::encodeRowImpl(const float* src, int width, int channels, int xStart, int y,
                                   T* dst) const {
    static const float kHalf[1] = {0.5f}; // no dither: round to nearest
    const float* offsets = m_thresholds ? m_thresholds + (y % m_tile) * m_tile : kHalf;
    const int mask = m_thresholds ? m_tile - 1 : 0;
    if (!m_options.hdr()) {
        kernels::EncodeSpanArgs args;
        if (m_thresholds)
            args.valueOffsets = m_valueOffsets.data() +
                                std::size_t((y % m_tile) * kValueOffsetsRow + 3 * (xStart & mask));
        args.transfer = m_options.transfer == Transfer::Srgb    ? kernels::EncodeTransfer::Srgb
                        : m_options.transfer == Transfer::Gamma ? kernels::EncodeTransfer::Gamma
                                                                : kernels::EncodeTransfer::Linear;
        args.invGamma = 1.0f / m_options.gamma;
        args.maxCode = m_maxCode;
        kernels::encodeSpan(src, width, channels, args, dst);
        return;
    }
    float chunk[3 * kChunkPixels];
    for (int x0 = 0; x0 < width; x0 += kChunkPixels) {
        const int n = std::min(kChunkPixels, width - x0);
        gatherClamped(src + std::size_t(x0) * channels, n, channels, chunk);
        applyHdrDisplay(chunk, n, m_options.transfer, m_options.peakNits);
        if (m_thresholds)
            quantise(chunk, n, m_maxCode, offsets, mask, xStart + x0, dst + std::size_t(x0) * 3);
        else
            quantiseNearest(chunk, 3 * n, m_maxCode, dst + std::size_t(x0) * 3);
    }
}

void DisplayEncoder::encodeRow(const float* src, int width, int channels, int y,
                               std::uint8_t* dst) const {
    encodeRowImpl(src, width, channels, 0, y, dst);
}
void DisplayEncoder::encodeRow(const float* src, int width, int channels, int y,
                               std::uint16_t* dst) const {
    encodeRowImpl(src, width, channels, 0, y, dst);
}

EncodedImage DisplayEncoder::allocate(int width, int height) const {
    EncodedImage out;
    out.width = width;
    out.height = height;
    out.channels = 3;
    out.bits = m_options.bits;
    const std::size_t n = std::size_t(width) * std::size_t(height) * 3;
    if (out.bits == 8)
        out.bytes8 = allocateLarge<std::uint8_t>(n);
    else
        out.bytes16 = allocateLarge<std::uint16_t>(n);
    return out;
}

void DisplayEncoder::encodeSpan(const float* src, int count, int channels, int x0, int y,
                                EncodedImage& out) const {
    const std::size_t offset = (std::size_t(y) * std::size_t(out.width) + std::size_t(x0)) * 3;
    if (out.bits == 8)
        encodeRowImpl(src, count, channels, x0, y, out.bytes8.get() + offset);
    else
        encodeRowImpl(src, count, channels, x0, y, out.bytes16.get() + offset);
}

void DisplayEncoder::encodeRowInto(const float* src, int width, int channels, int y,
                                   EncodedImage& out) const {
    encodeSpan(src, width, channels, 0, y, out);
}

namespace {
// One-channel images (AO maps, masks): each row goes through the RGB path as grey and
// keeps one channel, so grey and colour codes are the same function of the value.
EncodedImage encodeGrey(const DisplayEncoder& encoder, const Image& in) {
    const int w = in.width();
    EncodedImage rgb = encoder.allocate(w, 1);
    EncodedImage out;
    out.width = w;
    out.height = in.height();
    out.channels = 1;
    out.bits = rgb.bits;
    const std::size_t n = std::size_t(w) * std::size_t(in.height());
    if (out.bits == 8)
        out.bytes8 = allocateLarge<std::uint8_t>(n);
    else
        out.bytes16 = allocateLarge<std::uint16_t>(n);
    parallelRows(in.height(), [&](int y0, int y1) {
        std::vector<float> grey(3 * static_cast<std::size_t>(w));
        std::vector<std::uint16_t> codes(3 * static_cast<std::size_t>(w));
        std::vector<std::uint8_t> codes8(3 * static_cast<std::size_t>(w));
        for (int y = y0; y < y1; ++y) {
            const float* src = in.row(y);
            for (int x = 0; x < w; ++x)
                grey[3 * std::size_t(x)] = grey[3 * std::size_t(x) + 1] =
                    grey[3 * std::size_t(x) + 2] = src[x];
            const std::size_t row = std::size_t(y) * std::size_t(w);
            if (out.bits == 8) {
                encoder.encodeRow(grey.data(), w, 3, y, codes8.data());
                for (int x = 0; x < w; ++x)
                    out.bytes8[row + std::size_t(x)] = codes8[3 * std::size_t(x)];
            } else {
                encoder.encodeRow(grey.data(), w, 3, y, codes.data());
                for (int x = 0; x < w; ++x)
                    out.bytes16[row + std::size_t(x)] = codes[3 * std::size_t(x)];
            }
        }
    });
    return out;
}
} // namespace

EncodedImage encodeImage(const Image& in, const EncodeOptions& options) {
    const DisplayEncoder encoder(options);
    if (in.channels() == 1) return encodeGrey(encoder, in);
    if (in.channels() < 3) throw UsageError("display encoding needs a grey or RGB image");
    EncodedImage out = encoder.allocate(in.width(), in.height());
    parallelRows(in.height(), [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            encoder.encodeRowInto(in.row(y), in.width(), in.channels(), y, out);
    });
    return out;
}

} // namespace chiaro
