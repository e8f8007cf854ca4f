#pragma once
// Applying a global tone curve to every pixel, in parallel over rows.
//
// Luminance-based operators map world luminance Lw to display luminance Ld and scale the
// colour with it; with a saturation exponent s (Schlick 1994, as used by Reinhard and
// pfstmo): C_d = (C_w / L_w)^s * L_d. s = 1 keeps the world chromaticity; s < 1
// desaturates. Channel-based operators (the filmic curves) map each channel.
// Output: linear display RGB clamped to [0,1] — either a float image, or, with a
// DisplayEncoder, straight to 8/16-bit codes row by row, so the float display image is
// never written to memory (the streaming path of `chiaro tonemap` to PNG).
#include "chiaro/core/color.h"
#include "chiaro/core/image.h"
#include "chiaro/core/parallel.h"
#include "chiaro/core/target_clones.h"
#include "chiaro/io/encode.h"
#include "chiaro/tonemap/luminance_kernels.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace chiaro {

/// The mapped frame: `display` (float), or `encoded` when an encoder was given.
struct DisplayOutput {
    Image display;
    EncodedImage encoded;
    /// produceRows writes into `display` as given (it must have the frame's shape) instead
    /// of a new image: toneMap's in-place mapping, for spans read before they are written.
    bool reuseDisplay = false;
};

/// Calls spanFn(y, x0, count, float* rgb) to map `count` pixels of row y from column x0,
/// and routes them to `out`: whole rows into the float image (a new one, or out.display
/// with out.reuseDisplay), or spans of 256 pixels that the encoder takes while they are
/// still in L1.
template <class SpanFn>
void produceRows(int width, int height, const DisplayEncoder* encoder, DisplayOutput& out,
                 SpanFn&& spanFn) {
    if (!encoder) {
        if (!out.reuseDisplay)
            out.display = Image::uninitialised(width, height, 3);
        else if (out.display.width() != width || out.display.height() != height ||
                 out.display.channels() != 3)
            throw std::logic_error("produceRows: the display to reuse has another shape");
        parallelRows(height, [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) spanFn(y, 0, width, out.display.row(y));
        });
        return;
    }
    constexpr int kSpan = 256;
    out.encoded = encoder->allocate(width, height);
    parallelRows(height, [&](int y0, int y1) {
        float span[3 * kSpan];
        for (int y = y0; y < y1; ++y)
            for (int x0 = 0; x0 < width; x0 += kSpan) {
                const int n = std::min(kSpan, width - x0);
                spanFn(y, x0, n, span);
                encoder->encodeSpan(span, n, 3, x0, y, out.encoded);
            }
    });
}

/// Writes C_d = (C_w / L_w)^s * L_d for one pixel, clamped to [0,1].
inline void scaleColour(const float* p, float Lw, float Ld, float saturation, float* dst) {
    const float invL = Lw > 0.0f ? 1.0f / Lw : 0.0f;
    for (int c = 0; c < 3; ++c) {
        const float ratio = p[c] * invL;
        const float v = (saturation == 1.0f ? ratio : std::pow(ratio, saturation)) * Ld;
        dst[c] = v < 1.0f ? (v > 0.0f ? v : 0.0f) : 1.0f;
    }
}

namespace detail {
// One row of a luminance curve with s = 1, in three loops over chunks: luminance and
// colour, which read interleaved pixels, are SIMD kernels (luminance_kernels.h); between
// them the scale Ld / Lw, with the curve evaluated for every pixel (black ones masked),
// over contiguous floats, a loop GCC vectorises (a select feeding the curve would make it
// branch and give up). Forced inline, so that the curve vectorises for the target of its
// caller (the clones below, or a SIMD kernel compiled per target: global_curve_kernels.cpp,
// which also runs the per-channel curves through mapChannelsSpan).
// factor[x] = Ld / Lw. `__restrict`: the chunk's buffer is passed to the kernels, so
// without it GCC must assume that the curve's table (Ward's) may point into it, and the
// loop stops vectorising (3x slower).
template <class Curve>
[[gnu::always_inline]] inline void curveFactors(const float* __restrict lum, int n, float exposure,
                                                const Curve& curve, float* __restrict factor) {
    for (int x = 0; x < n; ++x) {
        const float L = lum[x] + 1e-30f; // input is sanitised: L >= 0
        factor[x] = float(lum[x] > 0.0f) * curve(L * exposure) / L;
    }
}

template <class Curve>
[[gnu::always_inline]] inline void mapLuminanceRowPlainBody(const float* src, int width, int ch,
                                                            float exposure, const Curve& curve,
                                                            float* dst) {
    constexpr int kChunk = 256;
    float lum[kChunk], factor[kChunk];
    for (int x0 = 0; x0 < width; x0 += kChunk) {
        const int n = std::min(kChunk, width - x0);
        const float* s = src + std::size_t(x0) * ch;
        kernels::luminanceSpan(s, n, ch, lum);
        curveFactors(lum, n, exposure, curve, factor);
        kernels::scaleColourSpan(s, n, ch, factor, dst + std::size_t(x0) * 3);
    }
}

template <class Curve>
CHIARO_AVX2_CLONES void mapLuminanceRowPlain(const float* src, int width, int ch, float exposure,
                                             const Curve& curve, float* dst) {
    mapLuminanceRowPlainBody(src, width, ch, exposure, curve, dst);
}

// A row with a saturation exponent s != 1: C_d = (C_w / L_w)^s L_d per pixel (pow stays
// scalar).
template <class Curve>
[[gnu::always_inline]] inline void mapLuminanceRowSaturated(const float* src, int n, int ch,
                                                            float exposure, float saturation,
                                                            const Curve& curve, float* dst) {
    for (int x = 0; x < n; ++x) {
        const float* p = src + std::size_t(x) * ch;
        const float L = luminanceOf(p);
        scaleColour(p, L, L > 0.0f ? curve(L * exposure) : 0.0f, saturation, dst + 3 * x);
    }
}
} // namespace detail

/// curve(exposedLw) -> Ld in [0,1]; `exposure` multiplies Lw before the curve.
template <class Curve>
void mapLuminance(const Image& in, float exposure, float saturation, const Curve& curve,
                  const DisplayEncoder* encoder, DisplayOutput& out) {
    const int ch = in.channels(), W = in.width();
    produceRows(W, in.height(), encoder, out, [&](int y, int x0, int n, float* dst) {
        const float* src = in.row(y) + std::size_t(x0) * ch;
        if (saturation == 1.0f)
            detail::mapLuminanceRowPlain(src, n, ch, exposure, curve, dst);
        else
            detail::mapLuminanceRowSaturated(src, n, ch, exposure, saturation, curve, dst);
    });
}

template <class Curve>
Image mapLuminance(const Image& in, float exposure, float saturation, const Curve& curve) {
    DisplayOutput out;
    mapLuminance(in, exposure, saturation, curve, nullptr, out);
    return std::move(out.display);
}

namespace detail {
// A span of packed RGB through a per-channel curve: constant stride, no selects, so GCC
// vectorises it when the curve is built from glsl.h's arithmetic (see glsl.h).
template <class Curve>
[[gnu::always_inline]] inline void mapChannelsSpan(const float* rgb, int n, float exposure,
                                                   const Curve& curve, float* dst) {
    for (int x = 0; x < n; ++x) {
        const glm::vec3 c = curve(glm::vec3(rgb[3 * x], rgb[3 * x + 1], rgb[3 * x + 2]) * exposure);
        dst[3 * x] = c.x, dst[3 * x + 1] = c.y, dst[3 * x + 2] = c.z;
    }
}

// `n` pixels of `ch` channels through spanFn(packedRgb, count, dst): RGB rows as they are,
// others repacked to RGB 256 pixels at a time.
template <class SpanFn>
[[gnu::always_inline]] inline void forPackedRgb(const float* src, int n, int ch, float* dst,
                                                SpanFn&& spanFn) {
    if (ch == 3) {
        spanFn(src, n, dst);
        return;
    }
    for (int x0s = 0; x0s < n; x0s += 256) {
        float packed[3 * 256];
        const int m = std::min(256, n - x0s);
        for (int x = 0; x < m; ++x)
            for (int c = 0; c < 3; ++c) packed[3 * x + c] = src[std::size_t(x0s + x) * ch + c];
        spanFn(packed, m, dst + 3 * x0s);
    }
}
} // namespace detail

} // namespace chiaro
