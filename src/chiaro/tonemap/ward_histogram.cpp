#include "chiaro/tonemap/ward_histogram.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"
#include "chiaro/tonemap/apply.h"
#include "chiaro/tonemap/tone_curves.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace chiaro {

namespace {
constexpr double kMinNits = 1e-6;         // below this a sample is treated as black
constexpr double kVeilFraction = 0.08;    // Ward et al. 1997: 8% of adaptation is veil
constexpr double kBottomMesopic = 0.0056; // cd/m^2, fully scotopic below
constexpr double kTopMesopic = 5.62;      // cd/m^2, fully photopic above
} // namespace

double thresholdVersusIntensity(double La) {
    // Ferwerda et al. 1996, as tabulated by Ward et al. 1997 (log10 of cd/m^2).
    if (La < 1.148e-4) return 1.38e-3;
    const double l = std::log10(La);
    double dl;
    if (l < -1.44)
        dl = std::pow(0.405 * l + 1.6, 2.18) - 2.86; // rods
    else if (l < -0.0184)
        dl = l - 0.395;
    else if (l < 1.9)
        dl = std::pow(0.249 * l + 0.65, 2.7) - 0.72; // cones
    else
        dl = l - 1.255;
    return std::pow(10.0, dl);
}

double visualAcuity(double La) {
    return 17.25 * std::atan(1.4 * std::log10(std::max(La, 1e-9)) + 0.35) + 25.72;
}

double WardMapping::displayLuminance(double Lw) const {
    if (linear) return std::min(ldmax, linearScale * Lw);
    if (!(Lw > kMinNits)) return ldmin;
    const double b = std::log(Lw);
    const double lnMin = std::log(ldmin), lnMax = std::log(ldmax);
    if (b <= bmin) return ldmin;
    if (b >= bmax) return ldmax;
    const int n = int(cumulative.size()) - 1;
    const double t = (b - bmin) / (bmax - bmin) * n;
    const int j = std::min(n - 1, int(t));
    const double c = cumulative[std::size_t(j)] +
                     (t - j) * (cumulative[std::size_t(j + 1)] - cumulative[std::size_t(j)]);
    return std::exp(lnMin + c * (lnMax - lnMin));
}

double WardMapping::displayValue(double Lw) const {
    // Linear means proportional: no black-level offset.
    if (linear) return std::clamp(displayLuminance(Lw) / ldmax, 0.0, 1.0);
    const double v = (displayLuminance(Lw) - ldmin) / (ldmax - ldmin);
    return std::clamp(v, 0.0, 1.0);
}

WardMapping fitWardMapping(const std::vector<float>& foveal, const WardHistogramParams& p,
                           WardHistogramReport* report) {
    WardMapping m;
    m.ldmax = p.ldmax;
    m.ldmin = p.ldmax / p.contrast;
    double lo = std::numeric_limits<double>::infinity(), hi = 0, logSum = 0;
    std::size_t n = 0;
    for (float v : foveal)
        if (v > kMinNits)
            lo = std::min(lo, double(v)), hi = std::max(hi, double(v)),
            logSum += std::log(double(v)), ++n;
    const double adaptation = n ? std::exp(logSum / double(n)) : 0.0;
    if (report)
        report->worldMin = n ? lo : 0, report->worldMax = hi, report->adaptation = adaptation;
    auto fallBackToLinear = [&] {
        m.linear = true;
        // pcond: with human sensitivity, Ward 1994's visibility-preserving scale factor;
        // otherwise the brightest foveal sample goes to Ldmax.
        m.linearScale = p.sensitivity && adaptation > 0
                            ? double(wardContrastScale(float(adaptation), float(p.ldmax)))
                            : (hi > 0 ? p.ldmax / hi : 1.0);
        if (report) report->linear = true;
        return m;
    };
    if (n == 0 || hi <= lo) return fallBackToLinear();
    m.bmin = std::log(lo);
    m.bmax = std::log(hi);
    const int bins = p.bins;
    const double db = (m.bmax - m.bmin) / bins;
    std::vector<double> hist(std::size_t(bins), 0.0);
    for (float v : foveal)
        if (v > kMinNits)
            hist[std::size_t(std::clamp(int((std::log(double(v)) - m.bmin) / db), 0, bins - 1))] +=
                1;
    const double originalTotal = double(n);
    const double lnRange = std::log(m.ldmax) - std::log(m.ldmin);
    m.cumulative.assign(std::size_t(bins + 1), 0.0);
    auto syncCumulative = [&] {
        double total = 0;
        for (double h : hist) total += h;
        double run = 0;
        for (int i = 0; i < bins; ++i) {
            m.cumulative[std::size_t(i)] = total > 0 ? run / total : 0;
            run += hist[std::size_t(i)];
        }
        m.cumulative[std::size_t(bins)] = 1.0;
        return total;
    };
    double trimmings = 0;
    int iterations = 0;
    do {
        const double total = syncCumulative();
        if (total <= originalTotal * p.tolerance) return fallBackToLinear(); // range fits
        trimmings = 0;
        for (int i = 0; i < bins; ++i) {
            const double Lw = std::exp(m.bmin + (i + 0.5) * db);
            const double Ld = m.displayLuminance(Lw);
            const double ratio = p.sensitivity
                                     ? thresholdVersusIntensity(Ld) / thresholdVersusIntensity(Lw)
                                     : Ld / Lw;
            const double ceiling = total * db * ratio * Lw / (Ld * lnRange);
            if (hist[std::size_t(i)] > ceiling) {
                trimmings += hist[std::size_t(i)] - ceiling;
                hist[std::size_t(i)] = ceiling;
            }
        }
        ++iterations;
    } while (trimmings > originalTotal * p.tolerance && iterations < 1000);
    double remaining = syncCumulative();
    if (report) {
        report->iterations = iterations;
        report->trimmedFraction = 1.0 - remaining / originalTotal;
    }
    return m;
}

namespace {

void validate(const WardHistogramParams& p) {
    if (!(p.nitsPerUnit > 0)) throw UsageError("--nits-per-unit must be positive");
    if (!(p.ldmax > 0)) throw UsageError("--ldmax must be positive");
    if (!(p.contrast > 1)) throw UsageError("--contrast must be greater than 1");
    if (!(p.fovDegrees > 0 && p.fovDegrees < 180)) throw UsageError("--fov must be in (0, 180)");
    if (p.bins < 10 || p.bins > 10000) throw UsageError("histogram bins must be in [10, 10000]");
    if (!(p.tolerance > 0 && p.tolerance < 1)) throw UsageError("tolerance must be in (0, 1)");
}

// Bilinear lookup of a one-channel image at continuous pixel coordinates (centres at +0.5).
float sampleBilinear(const Image& img, float u, float v) {
    u = std::clamp(u - 0.5f, 0.0f, float(img.width() - 1));
    v = std::clamp(v - 0.5f, 0.0f, float(img.height() - 1));
    const int x0 = int(u), y0 = int(v);
    const int x1 = std::min(x0 + 1, img.width() - 1), y1 = std::min(y0 + 1, img.height() - 1);
    const float fx = u - x0, fy = v - y0;
    const float a = img.at(x0, y0) + fx * (img.at(x1, y0) - img.at(x0, y0));
    const float b = img.at(x0, y1) + fx * (img.at(x1, y1) - img.at(x0, y1));
    return a + fy * (b - a);
}

glm::vec3 sampleBilinearRgb(const Image& img, float u, float v) {
    u = std::clamp(u - 0.5f, 0.0f, float(img.width() - 1));
    v = std::clamp(v - 0.5f, 0.0f, float(img.height() - 1));
    const int x0 = int(u), y0 = int(v);
    const int x1 = std::min(x0 + 1, img.width() - 1), y1 = std::min(y0 + 1, img.height() - 1);
    const float fx = u - x0, fy = v - y0;
    const glm::vec3 a = glm::mix(img.rgb(x0, y0), img.rgb(x1, y0), fx);
    const glm::vec3 b = glm::mix(img.rgb(x0, y1), img.rgb(x1, y1), fx);
    return glm::mix(a, b, fy);
}

// Box average of the luminance over blocks of about one degree.
Image fovealImage(const Image& nits, double pixelsPerDegree) {
    const int fw = std::max(1, int(std::lround(nits.width() / pixelsPerDegree)));
    const int fh = std::max(1, int(std::lround(nits.height() / pixelsPerDegree)));
    Image fov(fw, fh, 1);
    parallelRows(fh, [&](int y0, int y1) {
        for (int fy = y0; fy < y1; ++fy)
            for (int fx = 0; fx < fw; ++fx) {
                const int xa = int(std::int64_t(fx) * nits.width() / fw);
                const int xb = std::max(xa + 1, int(std::int64_t(fx + 1) * nits.width() / fw));
                const int ya = int(std::int64_t(fy) * nits.height() / fh);
                const int yb = std::max(ya + 1, int(std::int64_t(fy + 1) * nits.height() / fh));
                double sum = 0;
                for (int y = ya; y < yb; ++y)
                    for (int x = xa; x < xb; ++x)
                        sum += luminanceOf(nits.row(y) + std::size_t(x) * 3);
                fov.at(fx, fy) = float(sum / double((xb - xa) * (yb - ya)));
            }
    });
    return fov;
}

// Veil at each foveal sample: the cos/theta^2-weighted mean of the others (theta in
// degrees, samples one degree apart on a planar approximation of the view).
Image veilImage(const Image& fov) {
    const int fw = fov.width(), fh = fov.height();
    Image veil(fw, fh, 1);
    parallelRows(fh, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < fw; ++x) {
                double sum = 0, weight = 0;
                for (int j = 0; j < fh; ++j)
                    for (int i = 0; i < fw; ++i) {
                        if (i == x && j == y) continue;
                        const double theta2 = double((i - x) * (i - x) + (j - y) * (j - y));
                        const double w =
                            std::cos(std::sqrt(theta2) * std::numbers::pi / 180) / theta2;
                        sum += w * fov.at(i, j);
                        weight += w;
                    }
                veil.at(x, y) = weight > 0 ? float(sum / weight) : fov.at(x, y);
            }
    });
    return veil;
}

// Acuity loss: each pixel reads the 2x2-box pyramid at the level whose cell is half a
// cycle of the finest frequency resolvable at its adaptation luminance.
void applyAcuity(Image& nits, const Image& fov, double pixelsPerDegree) {
    std::vector<Image> pyramid;
    pyramid.push_back(nits.clone());
    while (pyramid.back().width() > 1 || pyramid.back().height() > 1) {
        const Image& prev = pyramid.back();
        const int w = std::max(1, prev.width() / 2), h = std::max(1, prev.height() / 2);
        Image next(w, h, 3);
        parallelRows(h, [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = 0; x < w; ++x) {
                    glm::vec3 s(0);
                    for (int dy = 0; dy < 2; ++dy)
                        for (int dx = 0; dx < 2; ++dx)
                            s += prev.rgb(std::min(2 * x + dx, prev.width() - 1),
                                          std::min(2 * y + dy, prev.height() - 1));
                    next.setRgb(x, y, s * 0.25f);
                }
        });
        pyramid.push_back(std::move(next));
    }
    const int maxLevel = int(pyramid.size()) - 1;
    const float fx = float(fov.width()) / float(nits.width());
    const float fy = float(fov.height()) / float(nits.height());
    parallelRows(nits.height(), [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < nits.width(); ++x) {
                const float La = sampleBilinear(fov, (x + 0.5f) * fx, (y + 0.5f) * fy);
                const double cycles = std::max(0.5, visualAcuity(La));
                const double level =
                    std::clamp(std::log2(pixelsPerDegree / (2 * cycles)), 0.0, double(maxLevel));
                if (level <= 0) continue;
                const int l0 = int(level), l1 = std::min(l0 + 1, maxLevel);
                auto at = [&](int l) {
                    const float s = 1.0f / float(1 << l);
                    return sampleBilinearRgb(pyramid[std::size_t(l)], (x + 0.5f) * s,
                                             (y + 0.5f) * s);
                };
                nits.setRgb(x, y, glm::mix(at(l0), at(l1), float(level - l0)));
            }
    });
}

} // namespace

Image wardHistogram(const Image& scene, const WardHistogramParams& params, float exposure,
                    float saturation, WardHistogramReport* report) {
    validate(params);
    const int W = scene.width(), H = scene.height(), ch = scene.channels();
    // Working copy in cd/m^2: the human-vision options change it before mapping.
    Image nits = Image::uninitialised(W, H, 3);
    const float toNits = float(params.nitsPerUnit);
    parallelRows(H, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < W; ++x)
                for (int c = 0; c < 3; ++c)
                    nits.row(y)[3 * x + c] = scene.row(y)[std::size_t(x) * ch + c] * toNits;
    });
    const double ppd = double(W) / params.fovDegrees;
    Image fov = fovealImage(nits, ppd);
    if (params.acuity) applyAcuity(nits, fov, ppd);
    if (params.veil) {
        const Image veil = veilImage(fov);
        const float keep = float(1 - kVeilFraction), add = float(kVeilFraction);
        const float fx = float(fov.width()) / float(W), fy = float(fov.height()) / float(H);
        parallelRows(H, [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = 0; x < W; ++x) {
                    const float v = sampleBilinear(veil, (x + 0.5f) * fx, (y + 0.5f) * fy);
                    nits.setRgb(x, y, nits.rgb(x, y) * keep + glm::vec3(v * add));
                }
        });
        for (int y = 0; y < fov.height(); ++y)
            for (int x = 0; x < fov.width(); ++x)
                fov.at(x, y) = keep * fov.at(x, y) + add * veil.at(x, y);
    }
    if (params.scotopic) {
        parallelRows(H, [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                for (int x = 0; x < W; ++x) {
                    const glm::vec3 c = nits.rgb(x, y);
                    const float Lw = luminance(c);
                    if (Lw >= kTopMesopic) continue;
                    const glm::vec3 xyz = rec709ToXyz(c);
                    // Scotopic luminance from XYZ (Larson's approximation, used by pcond).
                    const float scot =
                        xyz.x > 0
                            ? std::max(0.0f,
                                       xyz.y * (1.33f * (1.0f + (xyz.y + xyz.z) / xyz.x) - 1.68f))
                            : 0.0f;
                    const float inColour =
                        Lw <= kBottomMesopic
                            ? 0.0f
                            : float((Lw - kBottomMesopic) / (kTopMesopic - kBottomMesopic));
                    nits.setRgb(x, y, c * inColour + glm::vec3((1 - inColour) * scot));
                }
        });
    }
    std::vector<float> samples(fov.data(), fov.data() + fov.pixelCount());
    const WardMapping mapping = fitWardMapping(samples, params, report);
    if (report) {
        report->fovealWidth = fov.width();
        report->fovealHeight = fov.height();
        report->curve.clear();
        const double lo = std::max(report->worldMin, kMinNits),
                     hi = std::max(report->worldMax, lo * 2);
        constexpr int kSamples = 256;
        for (int i = 0; i < kSamples; ++i) {
            const double Lw = lo * std::pow(hi / lo, double(i) / (kSamples - 1));
            report->curve.push_back({Lw, mapping.displayValue(Lw), mapping.displayLuminance(Lw)});
        }
    }
    Image out = Image::uninitialised(W, H, 3);
    parallelRows(H, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            const float* src = nits.row(y);
            float* dst = out.row(y);
            for (int x = 0; x < W; ++x) {
                // Exposure is applied to the fitted mapping's input: the curve is fitted on
                // the scene as it is, and a brighter exposure pushes it up that curve.
                const float Lw = luminanceOf(src + 3 * x);
                const float Ld = Lw > 0 ? float(mapping.displayValue(Lw * exposure)) : 0.0f;
                scaleColour(src + 3 * x, Lw, Ld, saturation, dst + 3 * x);
            }
        }
    });
    return out;
}

} // namespace chiaro
