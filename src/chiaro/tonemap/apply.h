#pragma once
// Applying a global tone curve to every pixel, in parallel over rows.
//
// Luminance-based operators map world luminance Lw to display luminance Ld and scale the
// colour with it; with a saturation exponent s (Schlick 1994, as used by Reinhard and
// pfstmo): C_d = (C_w / L_w)^s * L_d. s = 1 keeps the world chromaticity; s < 1
// desaturates. Channel-based operators (the filmic curves) map each channel.
// Output: linear display RGB clamped to [0,1].
#include "chiaro/core/color.h"
#include "chiaro/core/image.h"
#include "chiaro/core/parallel.h"

#include <cmath>

namespace chiaro {

/// Writes C_d = (C_w / L_w)^s * L_d for one pixel, clamped to [0,1].
inline void scaleColour(const float* p, float Lw, float Ld, float saturation, float* dst) {
    const float invL = Lw > 0.0f ? 1.0f / Lw : 0.0f;
    for (int c = 0; c < 3; ++c) {
        const float ratio = p[c] * invL;
        const float v = (saturation == 1.0f ? ratio : std::pow(ratio, saturation)) * Ld;
        dst[c] = v < 1.0f ? (v > 0.0f ? v : 0.0f) : 1.0f;
    }
}

/// curve(exposedLw) -> Ld in [0,1]; `exposure` multiplies Lw before the curve.
template <class Curve>
Image mapLuminance(const Image& in, float exposure, float saturation, const Curve& curve) {
    Image out = Image::uninitialised(in.width(), in.height(), 3);
    const int ch = in.channels();
    parallelRows(in.height(), [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            const float* src = in.row(y);
            float* dst = out.row(y);
            for (int x = 0; x < in.width(); ++x) {
                const float* p = src + std::size_t(x) * ch;
                const float L = luminanceOf(p);
                const float Ld = L > 0.0f ? curve(L * exposure) : 0.0f;
                scaleColour(p, L, Ld, saturation, dst + 3 * x);
            }
        }
    });
    return out;
}

/// curve(vec3 exposed scene RGB) -> vec3 display RGB.
template <class Curve>
Image mapChannels(const Image& in, float exposure, const Curve& curve) {
    Image out = Image::uninitialised(in.width(), in.height(), 3);
    const int ch = in.channels();
    parallelRows(in.height(), [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            const float* src = in.row(y);
            float* dst = out.row(y);
            for (int x = 0; x < in.width(); ++x) {
                const float* p = src + std::size_t(x) * ch;
                const glm::vec3 c = curve(glm::vec3(p[0], p[1], p[2]) * exposure);
                dst[3 * x + 0] = c.x, dst[3 * x + 1] = c.y, dst[3 * x + 2] = c.z;
            }
        }
    });
    return out;
}

} // namespace chiaro
