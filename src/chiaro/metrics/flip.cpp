#include "chiaro/metrics/flip.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace chiaro {

void FlipParams::validate() const {
    if (!(pixelsPerDegree > 0 && pixelsPerDegree <= 1000))
        throw ParameterError("ppd",
                             fmt::format("must be within (0, 1000] (got {})", pixelsPerDegree));
}

double flipPixelsPerDegree(double distance, double pixels, double widthMetres) {
    return distance * (pixels / widthMetres) * (3.14159265358979323846 / 180.0);
}

namespace {

constexpr float kPi = 3.14159265358979f;
constexpr float kQc = 0.7f, kPc = 0.4f, kPt = 0.95f, kGw = 0.082f, kQf = 0.5f;
// D65 white of the RGB -> XYZ matrix (its row sums) and the reciprocals the reference stores.
constexpr float kWhite[3] = {0.950428545f, 1.0f, 1.088900371f};
constexpr float kInvWhite[3] = {1.052156925f, 1.0f, 0.918357670f};

inline void linearToXyz(const float* c, float* o) {
    o[0] = 0.412386563f * c[0] + 0.357591491f * c[1] + 0.180450491f * c[2];
    o[1] = 0.212636822f * c[0] + 0.715182982f * c[1] + 0.072180196f * c[2];
    o[2] = 0.019330620f * c[0] + 0.119197164f * c[1] + 0.950372587f * c[2];
}
inline void xyzToLinear(const float* c, float* o) {
    o[0] = 3.241003275f * c[0] - 1.537398934f * c[1] - 0.498615861f * c[2];
    o[1] = -0.969224334f * c[0] + 1.875930071f * c[1] + 0.041554224f * c[2];
    o[2] = 0.055639423f * c[0] - 0.204011202f * c[1] + 1.057148933f * c[2];
}
inline void xyzToYcxcz(const float* c, float* o) {
    const float x = c[0] * kInvWhite[0], y = c[1] * kInvWhite[1], z = c[2] * kInvWhite[2];
    o[0] = 116.0f * y - 16.0f;
    o[1] = 500.0f * (x - y);
    o[2] = 200.0f * (y - z);
}
inline void ycxczToXyz(const float* c, float* o) {
    const float y = (c[0] + 16.0f) / 116.0f;
    o[0] = (y + c[1] / 500.0f) * kWhite[0];
    o[1] = y * kWhite[1];
    o[2] = (y - c[2] / 200.0f) * kWhite[2];
}
inline float labF(float t) {
    constexpr float d = 6.0f / 29.0f;
    return t > d * d * d ? std::cbrt(t) : t / (3.0f * d * d) + 4.0f / 29.0f;
}
/// Linear RGB -> Hunt-adjusted CIELAB.
inline void huntLab(const float* rgb, float* o) {
    float xyz[3];
    linearToXyz(rgb, xyz);
    const float fx = labF(xyz[0] * kInvWhite[0]), fy = labF(xyz[1] * kInvWhite[1]),
                fz = labF(xyz[2] * kInvWhite[2]);
    const float L = 116.0f * fy - 16.0f;
    o[0] = L;
    o[1] = 0.01f * L * 500.0f * (fx - fy);
    o[2] = 0.01f * L * 200.0f * (fy - fz);
}
inline float hyab(const float* a, const float* b) {
    const float da = a[1] - b[1], db = a[2] - b[2];
    return std::fabs(a[0] - b[0]) + std::sqrt(da * da + db * db);
}

/// A one-dimensional kernel over offsets -r..r.
struct Kernel {
    int r = 0;
    std::vector<float> w;
    float operator[](int i) const { return w[std::size_t(i + r)]; }
};

/// Filters `n` planes of a W x H image with row kernels then column kernels (edges clamped):
/// out[k] = colK[k] applied to (rowK[k] applied to in[src[k]]), summed over k into out[dst[k]].
struct Pass {
    int src, dst;
    const Kernel* row;
    const Kernel* col;
};
void separable(const std::vector<std::vector<float>>& in, const std::vector<Pass>& passes, int W,
               int H, std::vector<std::vector<float>>& out) {
    const std::size_t n = std::size_t(W) * std::size_t(H);
    std::vector<std::vector<float>> tmp(passes.size(), std::vector<float>(n));
    parallelRows(H, [&](int y0, int y1) {
        for (std::size_t p = 0; p < passes.size(); ++p) {
            const Kernel& k = *passes[p].row;
            const std::vector<float>& src = in[std::size_t(passes[p].src)];
            for (int y = y0; y < y1; ++y) {
                const float* s = &src[std::size_t(y) * std::size_t(W)];
                float* d = &tmp[p][std::size_t(y) * std::size_t(W)];
                for (int x = 0; x < W; ++x) {
                    float acc = 0;
                    for (int i = -k.r; i <= k.r; ++i) acc += k[i] * s[std::clamp(x + i, 0, W - 1)];
                    d[x] = acc;
                }
            }
        }
    });
    for (auto& o : out) o.assign(n, 0.0f);
    parallelRows(H, [&](int y0, int y1) {
        for (std::size_t p = 0; p < passes.size(); ++p) {
            const Kernel& k = *passes[p].col;
            std::vector<float>& dst = out[std::size_t(passes[p].dst)];
            for (int y = y0; y < y1; ++y) {
                float* d = &dst[std::size_t(y) * std::size_t(W)];
                for (int i = -k.r; i <= k.r; ++i) {
                    const float* s =
                        &tmp[p][std::size_t(std::clamp(y + i, 0, H - 1)) * std::size_t(W)];
                    const float w = k[i];
                    for (int x = 0; x < W; ++x) d[x] += w * s[x];
                }
            }
        }
    });
}

struct Filters {
    Kernel y, cx, cz1, cz2; // the contrast sensitivity (positions in degrees)
    Kernel g, d1, d2;       // the feature detectors (positions in pixels)
};

Filters makeFilters(double ppd) {
    Filters f;
    const float dx = float(1.0 / ppd);
    const int r = int(std::ceil(3.0f * std::sqrt(0.04f / (2.0f * kPi * kPi)) * float(ppd)));
    auto gauss = [&](float a, float b, bool sqrtForm) {
        Kernel k{r, {}};
        for (int i = -r; i <= r; ++i) {
            const float x = float(i) * dx;
            const float amp = sqrtForm ? std::sqrt(a * std::sqrt(kPi / b)) : a * std::sqrt(kPi / b);
            k.w.push_back(amp * std::exp(-kPi * kPi * x * x / b));
        }
        return k;
    };
    auto normalise = [](Kernel& k, float by) {
        for (float& v : k.w) v /= by;
    };
    auto sum = [](const Kernel& k) {
        float s = 0;
        for (float v : k.w) s += v;
        return s;
    };
    f.y = gauss(1, 0.0047f, false);
    normalise(f.y, sum(f.y));
    f.cx = gauss(1, 0.0053f, false);
    normalise(f.cx, sum(f.cx));
    // Cz is a sum of two Gaussians: each factorises into h(x) h(y); one normaliser for both
    // keeps the 2-D kernel's sum at 1.
    f.cz1 = gauss(34.1f, 0.04f, true);
    f.cz2 = gauss(13.5f, 0.025f, true);
    const float s1 = sum(f.cz1), s2 = sum(f.cz2), norm = std::sqrt(s1 * s1 + s2 * s2);
    normalise(f.cz1, norm);
    normalise(f.cz2, norm);

    const float sigma = 0.5f * kGw * float(ppd);
    const int R = int(std::ceil(3.0f * sigma));
    f.g = f.d1 = f.d2 = Kernel{R, {}};
    for (int i = -R; i <= R; ++i) {
        const float x = float(i), g = std::exp(-x * x / (2 * sigma * sigma));
        f.g.w.push_back(g);
        f.d1.w.push_back(-x * g);
        f.d2.w.push_back((x * x / (sigma * sigma) - 1) * g);
    }
    normalise(f.g, sum(f.g));
    for (Kernel* k : {&f.d1, &f.d2}) { // positive and negative lobes each to 1
        float pos = 0, neg = 0;
        for (float v : k->w) (v > 0 ? pos : neg) += std::fabs(v);
        for (float& v : k->w) v = v > 0 ? v / pos : (v < 0 ? v / neg : 0.0f);
    }
    return f;
}

/// The core of LDR-FLIP, on linear RGB already clamped to [0, 1].
Image flipCore(const Image& ref, const Image& test, const FlipParams& params) {
    params.validate();
    const int W = ref.width(), H = ref.height();
    const std::size_t n = std::size_t(W) * std::size_t(H);
    const Filters f = makeFilters(params.pixelsPerDegree);
    // Planes: 0-2 ref YCxCz, 3-5 test YCxCz, 6 ref luminance, 7 test luminance.
    std::vector<std::vector<float>> planes(8, std::vector<float>(n));
    parallelRows(H, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < W; ++x) {
                const std::size_t i = std::size_t(y) * std::size_t(W) + std::size_t(x);
                for (int im = 0; im < 2; ++im) {
                    const Image& img = im == 0 ? ref : test;
                    const float* p = img.row(y) + std::size_t(x) * img.channels();
                    float xyz[3], v[3];
                    linearToXyz(p, xyz);
                    xyzToYcxcz(xyz, v);
                    for (int c = 0; c < 3; ++c) planes[std::size_t(3 * im + c)][i] = v[c];
                    planes[std::size_t(6 + im)][i] = (v[0] + 16.0f) / 116.0f;
                }
            }
    });
    // Colour: the CSF per channel. Features: edge (d1) and point (d2) along x and y.
    std::vector<std::vector<float>> filtered(6), features(8);
    std::vector<Pass> colour;
    for (int im = 0; im < 2; ++im) {
        colour.push_back({3 * im + 0, 3 * im + 0, &f.y, &f.y});
        colour.push_back({3 * im + 1, 3 * im + 1, &f.cx, &f.cx});
        colour.push_back({3 * im + 2, 3 * im + 2, &f.cz1, &f.cz1});
        colour.push_back({3 * im + 2, 3 * im + 2, &f.cz2, &f.cz2});
    }
    separable(planes, colour, W, H, filtered);
    std::vector<Pass> feature;
    for (int im = 0; im < 2; ++im) {
        const int src = 6 + im, o = 4 * im;
        feature.push_back({src, o + 0, &f.d1, &f.g}); // d/dx
        feature.push_back({src, o + 1, &f.g, &f.d1}); // d/dy
        feature.push_back({src, o + 2, &f.d2, &f.g}); // d2/dx2
        feature.push_back({src, o + 3, &f.g, &f.d2}); // d2/dy2
    }
    separable(planes, feature, W, H, features);

    const float green[3] = {0, 1, 0}, blue[3] = {0, 0, 1};
    float lg[3], lb[3];
    huntLab(green, lg);
    huntLab(blue, lb);
    const float cmax = std::pow(hyab(lg, lb), kQc), pccmax = kPc * cmax;
    Image map(W, H, 1);
    parallelRows(H, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < W; ++x) {
                const std::size_t i = std::size_t(y) * std::size_t(W) + std::size_t(x);
                float lab[2][3];
                for (int im = 0; im < 2; ++im) {
                    const float v[3] = {filtered[std::size_t(3 * im)][i],
                                        filtered[std::size_t(3 * im + 1)][i],
                                        filtered[std::size_t(3 * im + 2)][i]};
                    float xyz[3], rgb[3];
                    ycxczToXyz(v, xyz);
                    xyzToLinear(xyz, rgb);
                    for (float& c : rgb) c = std::clamp(c, 0.0f, 1.0f);
                    huntLab(rgb, lab[im]);
                }
                const float d = std::pow(hyab(lab[0], lab[1]), kQc);
                const float dEc = d < pccmax ? kPt * d / pccmax
                                             : kPt + (d - pccmax) / (cmax - pccmax) * (1 - kPt);
                auto mag = [&](int a, int b) {
                    return std::sqrt(features[std::size_t(a)][i] * features[std::size_t(a)][i] +
                                     features[std::size_t(b)][i] * features[std::size_t(b)][i]);
                };
                const float edge = std::fabs(mag(0, 1) - mag(4, 5));
                const float point = std::fabs(mag(2, 3) - mag(6, 7));
                const float dEf = std::pow(std::max(edge, point) / std::sqrt(2.0f), kQf);
                map.at(x, y) = std::pow(dEc, 1.0f - dEf);
            }
    });
    return map;
}

void checkPair(const Image& a, const Image& b) {
    if (a.width() != b.width() || a.height() != b.height())
        throw UsageError(fmt::format("FLIP: the test image is {}x{}, the reference {}x{}",
                                     b.width(), b.height(), a.width(), a.height()));
    if (a.empty()) throw UsageError("FLIP: empty images");
}

/// RGB copy with f applied to each channel.
template <class F>
Image mapped(const Image& src, F&& f) {
    Image out(src.width(), src.height(), 3);
    parallelRows(src.height(), [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < src.width(); ++x)
                for (int c = 0; c < 3; ++c) out.at(x, y, c) = f(src.at(x, y, c));
    });
    return out;
}

/// ACES (Narkowicz's fit, with the 0.6 pre-exposure folded in), as HDR-FLIP uses it.
constexpr float kAces[6] = {0.6f * 0.6f * 2.51f, 0.6f * 0.03f, 0.0f,
                            0.6f * 0.6f * 2.43f, 0.6f * 0.59f, 0.14f};
inline float aces(float x) {
    const float v =
        (kAces[0] * x * x + kAces[1] * x + kAces[2]) / (kAces[3] * x * x + kAces[4] * x + kAces[5]);
    return std::clamp(v, 0.0f, 1.0f);
}

} // namespace

double flipHyab(const float* rgbA, const float* rgbB) {
    float a[3], b[3];
    huntLab(rgbA, a);
    huntLab(rgbB, b);
    return hyab(a, b);
}

Image flipLinear(const Image& reference, const Image& test, const FlipParams& params) {
    checkPair(reference, test);
    auto clamp01 = [](float c) { return std::clamp(c, 0.0f, 1.0f); };
    return flipCore(mapped(reference, clamp01), mapped(test, clamp01), params);
}

Image flipLdr(const Image& reference, const Image& test, const FlipParams& params) {
    checkPair(reference, test);
    auto decode = [](float c) { return std::clamp(srgbEotf(c), 0.0f, 1.0f); };
    return flipCore(mapped(reference, decode), mapped(test, decode), params);
}

HdrFlipResult flipHdr(const Image& reference, const Image& test, const FlipParams& params,
                      const HdrFlipOptions& options) {
    checkPair(reference, test);
    params.validate();
    HdrFlipResult r;
    // Where ACES reaches 0.85: the larger root of (k0 - t k3) x^2 + (k1 - t k4) x + (k2 - t k5).
    constexpr float t = 0.85f;
    const float a = kAces[0] - t * kAces[3], b = kAces[1] - t * kAces[4],
                c = kAces[2] - t * kAces[5];
    const float d1 = -0.5f * b / a, xMax = d1 + std::sqrt(d1 * d1 - c / a);
    if (!options.startExposure || !options.stopExposure) {
        std::vector<float> lum;
        lum.reserve(reference.pixelCount());
        float ymax = 0;
        for (int y = 0; y < reference.height(); ++y)
            for (int x = 0; x < reference.width(); ++x) {
                const float* p = reference.row(y) + std::size_t(x) * reference.channels();
                const float L = luminanceOf(p);
                lum.push_back(L);
                ymax = std::max(ymax, L);
            }
        const std::size_t mid = lum.size() / 2; // the upper median, as the reference
        std::nth_element(lum.begin(), lum.begin() + std::ptrdiff_t(mid), lum.end());
        const float ymedian = lum[mid];
        if (!(ymedian > 0) || !(ymax > 0))
            throw UsageError("HDR-FLIP: the reference's median luminance is 0, so it has no "
                             "automatic exposure range (give --start-exposure and "
                             "--stop-exposure)");
        r.startExposure = options.startExposure.value_or(std::log2(double(xMax) / double(ymax)));
        r.stopExposure = options.stopExposure.value_or(std::log2(double(xMax) / double(ymedian)));
    } else {
        r.startExposure = *options.startExposure, r.stopExposure = *options.stopExposure;
    }
    if (r.startExposure > r.stopExposure)
        throw UsageError(fmt::format("HDR-FLIP: start exposure {} is above the stop exposure {}",
                                     r.startExposure, r.stopExposure));
    r.exposures =
        options.exposures.value_or(std::max(2, int(std::ceil(r.stopExposure - r.startExposure))));
    if (r.exposures < 2) throw ParameterError("exposures", "must be at least 2");
    const double step = (r.stopExposure - r.startExposure) / double(r.exposures - 1);
    r.map = Image(reference.width(), reference.height(), 1);
    r.exposureIndex = Image(reference.width(), reference.height(), 1);
    for (int i = 0; i < r.exposures; ++i) {
        const float k = float(std::exp2(r.startExposure + double(i) * step));
        auto expose = [k](float v) { return aces(k * v); };
        const Image e = flipCore(mapped(reference, expose), mapped(test, expose), params);
        const float index = float(i) / float(r.exposures - 1);
        for (int y = 0; y < e.height(); ++y)
            for (int x = 0; x < e.width(); ++x)
                if (e.at(x, y) > r.map.at(x, y)) {
                    r.map.at(x, y) = e.at(x, y);
                    r.exposureIndex.at(x, y) = index;
                }
    }
    return r;
}

double flipMean(const Image& map) {
    float sum = 0;
    for (int y = 0; y < map.height(); ++y)
        for (int x = 0; x < map.width(); ++x) sum += map.at(x, y);
    return map.pixelCount() ? double(sum) / double(map.pixelCount()) : 0.0;
}

} // namespace chiaro
