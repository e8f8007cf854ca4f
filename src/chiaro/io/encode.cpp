#include "chiaro/io/encode.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace chiaro {

float encodeTransfer(float linear, Transfer transfer, float gamma) {
    const float x = std::clamp(linear, 0.0f, 1.0f);
    switch (transfer) {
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
    static const std::array<float, 64> table = [] {
        std::array<float, 64> t{};
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) {
                // Bit-interleaved construction of the 8x8 Bayer index matrix.
                int v = 0, xc = x ^ y, yc = y;
                for (int bit = 2; bit >= 0; --bit)
                    v = (v << 2) | (((xc >> bit) & 1) << 1) | ((yc >> bit) & 1);
                t[std::size_t(y * 8 + x)] = (float(v) + 0.5f) / 64.0f;
            }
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

Dither parseDither(std::string_view name) {
    if (name == "none") return Dither::None;
    if (name == "ordered") return Dither::Ordered;
    if (name == "blue-noise") return Dither::BlueNoise;
    throw UsageError(fmt::format("unknown dither '{}' (none, ordered, blue-noise)", name));
}

EncodedImage encodeImage(const Image& in, const EncodeOptions& options) {
    if (options.bits != 8 && options.bits != 16)
        throw UsageError(fmt::format("unsupported bit depth {} (8 or 16)", options.bits));
    if (options.transfer == Transfer::Gamma && !(options.gamma > 0.0f && options.gamma <= 10.0f))
        throw UsageError(fmt::format("gamma {} out of range (0, 10]", options.gamma));
    EncodedImage out;
    out.width = in.width();
    out.height = in.height();
    out.channels = in.channels() == 1 ? 1 : 3;
    out.bits = options.bits;
    const std::size_t n = in.pixelCount() * std::size_t(out.channels);
    const float maxCode = options.bits == 8 ? 255.0f : 65535.0f;

    // 8-bit: the encoded value x 255 is tabulated over [0,1] in 65536 steps, so the transfer
    // function costs one lookup per channel instead of a pow (which would dominate the
    // pass); the table's input step moves a code by at most 0.05. 16-bit codes are finer
    // than that step near black, so they are computed exactly.
    constexpr int kLut = 65536;
    std::vector<float> lut;
    if (options.bits == 8) {
        lut.resize(kLut);
        parallelFor(kLut, [&](std::size_t i) {
            lut[i] = encodeTransfer(float(i) / float(kLut - 1), options.transfer, options.gamma) *
                     maxCode;
        });
    }
    auto codeOf = [&](float v) {
        return options.bits == 8 ? lut[std::size_t(v * float(kLut - 1) + 0.5f)]
                                 : encodeTransfer(v, options.transfer, options.gamma) * maxCode;
    };
    const float* thresholds = nullptr;
    int tile = 1;
    if (options.dither == Dither::Ordered) thresholds = bayer8().data(), tile = 8;
    if (options.dither == Dither::BlueNoise) thresholds = blueNoise64().data(), tile = 64;

    auto quantise = [&](auto* dst) {
        const int ch = out.channels, inCh = in.channels();
        parallelRows(in.height(), [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                const float* src = in.row(y);
                auto* d = dst + std::size_t(y) * std::size_t(in.width()) * std::size_t(ch);
                const float* trow = thresholds ? thresholds + (y % tile) * tile : nullptr;
                for (int x = 0; x < in.width(); ++x) {
                    const float offset = trow ? trow[x % tile] : 0.5f;
                    for (int c = 0; c < ch; ++c) {
                        float v = src[std::size_t(x) * inCh + c];
                        v = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; // NaN -> 0
                        const float code = codeOf(v) + offset;
                        d[std::size_t(x) * ch + c] =
                            static_cast<std::remove_pointer_t<decltype(dst)>>(
                                std::min(code, maxCode));
                    }
                }
            }
        });
    };
    if (options.bits == 8) {
        out.bytes8 = std::make_unique_for_overwrite<std::uint8_t[]>(n);
        quantise(out.bytes8.get());
    } else {
        out.bytes16 = std::make_unique_for_overwrite<std::uint16_t[]>(n);
        quantise(out.bytes16.get());
    }
    return out;
}

} // namespace chiaro
