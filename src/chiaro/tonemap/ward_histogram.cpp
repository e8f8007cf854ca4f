#include "chiaro/tonemap/ward_histogram.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"
#include "chiaro/core/target_clones.h"
#include "chiaro/tonemap/apply.h"
#include "chiaro/tonemap/luminance_kernels.h"
#include "chiaro/tonemap/tone_curves.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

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

namespace {
constexpr double kPcondMin = 1e-7, kPcondMax = 1e7; // pcond.h LMIN, LMAX: visible luminance
constexpr double kPcondTiny = 1e-6;                 // Radiance's FTINY

// pcond's histogram (WardSamples::Pcond): see the header. Fills m.bmin/bmax and returns the
// bins' weights; `total` gets the histogram's weight, `adaptation` its weighted log-average.
std::vector<double> pcondHistogram(const std::vector<float>& foveal,
                                   const std::vector<float>& points, int bins, WardMapping& m,
                                   double& lo, double& hi, double& total, double& adaptation) {
    lo = std::numeric_limits<double>::infinity();
    hi = 0;
    for (const auto* set : {&foveal, &points})
        for (float v : *set) lo = std::min(lo, double(v)), hi = std::max(hi, double(v));
    double lwmax = std::min(hi * 1.01, kPcondMax), lwmin = lo;
    m.bmax = std::log(lwmax);
    if (lwmin < kPcondMin) {
        lwmin = kPcondMin;
        m.bmin = std::log(kPcondMin);
    } else { // the bottom bin duplicated below the minimum
        m.bmin = m.bmax - (m.bmax - std::log(lwmin)) * bins / (bins - 1);
        lwmin = std::exp(m.bmin);
    }
    std::vector<double> hist(std::size_t(bins), 0.0);
    total = 0;
    double logSum = 0;
    const auto count = [&](float v, double w) {
        const double l = v;
        if (l < lwmin + kPcondTiny || l >= lwmax - kPcondTiny) return;
        const double b = std::log(l);
        const int i = std::clamp(int(bins * (b - m.bmin) / (m.bmax - m.bmin)), 0, bins - 1);
        hist[std::size_t(i)] += w;
        total += w;
        logSum += w * b;
    };
    for (float v : foveal) count(v, 1.0);
    // Each point sample weighs the foveal total over their count: the two sets count equally.
    const double w = points.empty() ? 0.0 : total / double(points.size());
    for (float v : points) count(v, w);
    adaptation = total > 0 ? std::exp(logSum / total) : 0.0;
    if (lwmin > kPcondMin + kPcondTiny) { // "false samples" at the bottom
        hist[1] *= 0.5;
        hist[0] += hist[1];
    }
    return hist;
}
} // namespace

WardMapping fitWardMapping(const std::vector<float>& foveal, const std::vector<float>& points,
                           const WardHistogramParams& p, WardHistogramReport* report) {
    if (report) *report = WardHistogramReport{}; // nothing left over from a previous fit
    WardMapping m;
    m.ldmax = p.ldmax;
    m.ldmin = p.ldmax / p.contrast;
    double lo = std::numeric_limits<double>::infinity(), hi = 0, logSum = 0;
    std::size_t n = 0;
    for (float v : foveal)
        if (v > kMinNits)
            lo = std::min(lo, double(v)), hi = std::max(hi, double(v)),
            logSum += std::log(double(v)), ++n;
    double adaptation = n ? std::exp(logSum / double(n)) : 0.0;
    const bool pcond = p.samples == WardSamples::Pcond;
    const int bins = p.bins;
    std::vector<double> hist;
    double originalTotal = double(n);
    if (pcond) {
        hist = pcondHistogram(foveal, points, bins, m, lo, hi, originalTotal, adaptation);
        n = originalTotal > 0 ? 1 : 0;
    }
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
    if (!pcond) {
        m.bmin = std::log(lo);
        m.bmax = std::log(hi);
        hist.assign(std::size_t(bins), 0.0);
        const double step = (m.bmax - m.bmin) / bins;
        for (float v : foveal)
            if (v > kMinNits)
                hist[std::size_t(
                    std::clamp(int((std::log(double(v)) - m.bmin) / step), 0, bins - 1))] += 1;
    }
    const double db = (m.bmax - m.bmin) / bins;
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
    double trimmings = 0, total = 0;
    int iterations = 0;
    do {
        total = syncCumulative();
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
    } while (trimmings > (pcond ? total : originalTotal) * p.tolerance && iterations < 1000);
    double remaining = syncCumulative();
    if (report) {
        report->iterations = iterations;
        report->trimmedFraction = 1.0 - remaining / originalTotal;
    }
    return m;
}

namespace {} // namespace

void WardHistogramParams::validate() const {
    if (!(nitsPerUnit > 0)) throw ParameterError("nits per unit", "must be positive");
    if (!(ldmax > 0)) throw ParameterError("ldmax", "must be positive");
    if (!(contrast > 1)) throw ParameterError("contrast", "must be greater than 1");
    if (!(fovDegrees > 0 && fovDegrees < 180)) throw ParameterError("fov", "must be in (0, 180)");
    if (bins < 10 || bins > 10000) throw ParameterError("histogram bins", "must be in [10, 10000]");
    if (!(tolerance > 0 && tolerance < 1)) throw ParameterError("tolerance", "must be in (0, 1)");
}

namespace {

// The foveal grid: about one sample a degree, never finer than the pixels. An image with
// fewer pixels than degrees along a side (1 × 1000 at a 40° field: 40° a pixel) gets one
// sample a pixel there; without the clamp it had 40 × 40 000 samples, and the veil, which
// is quadratic in them, did not finish.
struct FovealGrid {
    int width = 1, height = 1;
    double spacingX = 1, spacingY = 1; ///< degrees between samples (1, or more where clamped)
};
FovealGrid fovealGrid(int W, int H, double pixelsPerDegree) {
    FovealGrid g;
    g.width = std::clamp(int(std::lround(W / pixelsPerDegree)), 1, W);
    g.height = std::clamp(int(std::lround(H / pixelsPerDegree)), 1, H);
    g.spacingX = std::max(1.0, double(W) / g.width / pixelsPerDegree);
    g.spacingY = std::max(1.0, double(H) / g.height / pixelsPerDegree);
    return g;
}

// `count` point luminances (times `toNits`) of the image, at most one a pixel, uniformly
// without replacement as pcond's getlumsamp draws them: one pixel in each of `count` equal
// runs of the pixels in scan order, at a jittered place (a fixed hash: the same image gives
// the same samples).
std::vector<float> pointSamples(const Image& img, float toNits, std::size_t count) {
    const std::size_t N = img.pixelCount();
    count = std::min(count, N);
    std::vector<float> out(count);
    for (std::size_t i = 0; i < count; ++i) {
        std::uint64_t z = (i + 1) * 0x9e3779b97f4a7c15ull; // splitmix64
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
        z ^= z >> 31;
        const double u = double(z >> 11) * 0x1.0p-53;
        const std::size_t k =
            std::min(N - 1, std::size_t((double(i) + u) * double(N) / double(count)));
        const int x = int(k % std::size_t(img.width())), y = int(k / std::size_t(img.width()));
        out[i] = toNits * luminanceOf(img.row(y) + std::size_t(x) * img.channels());
    }
    return out;
}

// Box average of the luminance (times `toNits`) over the foveal grid's blocks.
// The pixels [first, last) of block i of `blocks` equal blocks over n pixels (never empty).
struct BlockRange {
    int first, last;
};
BlockRange blockRange(int i, int blocks, int n) {
    const int first = int(std::int64_t(i) * n / blocks);
    return {first, std::max(first + 1, int(std::int64_t(i + 1) * n / blocks))};
}

Image fovealImage(const Image& nits, const FovealGrid& grid, float toNits) {
    const int fw = grid.width, fh = grid.height;
    Image fov(fw, fh, 1);
    const int W = nits.width(), H = nits.height();
    std::vector<BlockRange> columns;
    for (int fx = 0; fx < fw; ++fx) columns.push_back(blockRange(fx, fw, W));
    parallelRows(fh, [&](int y0, int y1) {
        // Per image row: its luminance once (a SIMD kernel), then each block's run of it.
        std::vector<float> lum(static_cast<std::size_t>(W));
        std::vector<double> sums(static_cast<std::size_t>(fw));
        for (int fy = y0; fy < y1; ++fy) {
            const BlockRange rows = blockRange(fy, fh, H);
            std::fill(sums.begin(), sums.end(), 0.0);
            for (int y = rows.first; y < rows.last; ++y) {
                kernels::luminanceSpan(nits.row(y), W, nits.channels(), lum.data());
                for (int fx = 0; fx < fw; ++fx) {
                    float rowSum = 0;
                    for (int x = columns[std::size_t(fx)].first; x < columns[std::size_t(fx)].last;
                         ++x)
                        rowSum += lum[std::size_t(x)];
                    sums[std::size_t(fx)] += rowSum;
                }
            }
            for (int fx = 0; fx < fw; ++fx) {
                const BlockRange c = columns[std::size_t(fx)];
                fov.at(fx, fy) = float(toNits * sums[std::size_t(fx)] /
                                       double((c.last - c.first) * (rows.last - rows.first)));
            }
        }
    });
    return fov;
}

// Veil at each foveal sample: the cos/theta^2-weighted mean of the others (theta in
// degrees, on a planar approximation of the view, samples the grid's spacing apart), over
// those within 90°: beyond, cos theta would weigh them negatively. Within 90° the loops
// also stay short for a long thin grid.
Image veilImage(const Image& fov, const FovealGrid& grid) {
    const int fw = fov.width(), fh = fov.height();
    const int reachX = int(90.0 / grid.spacingX), reachY = int(90.0 / grid.spacingY);
    Image veil(fw, fh, 1);
    parallelRows(fh, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < fw; ++x) {
                double sum = 0, weight = 0;
                for (int j = std::max(0, y - reachY); j <= std::min(fh - 1, y + reachY); ++j)
                    for (int i = std::max(0, x - reachX); i <= std::min(fw - 1, x + reachX); ++i) {
                        if (i == x && j == y) continue;
                        const double dx = (i - x) * grid.spacingX, dy = (j - y) * grid.spacingY;
                        const double theta2 = dx * dx + dy * dy;
                        if (theta2 >= 90.0 * 90.0) continue;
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
// Bilinear upsampling of a small image (foveal samples, a pyramid level) to W x H, one
// output row at a time: the row pair is blended once, then each output pixel blends two
// precomputed neighbours. Pixel centres are aligned: x_low = (x + 0.5) w / W - 0.5.
class RowUpsampler {
  public:
    RowUpsampler(const Image& low, int width, int height)
        : m_low(low), m_height(height), m_x0(std::size_t(width)), m_x1(std::size_t(width)),
          m_t(std::size_t(width)), m_blend(std::size_t(low.width()) * std::size_t(low.channels())) {
        const float sx = float(low.width()) / float(width);
        for (int x = 0; x < width; ++x) {
            const float u = std::clamp((float(x) + 0.5f) * sx - 0.5f, 0.0f, float(low.width() - 1));
            m_x0[std::size_t(x)] = int(u);
            m_x1[std::size_t(x)] = std::min(int(u) + 1, low.width() - 1);
            m_t[std::size_t(x)] = u - float(int(u));
        }
    }
    /// Row y, `channels` floats per pixel, into out. Not thread-safe: one per thread.
    void row(int y, float* out) {
        blendRows(y);
        const int ch = m_low.channels();
        for (std::size_t x = 0; x < m_x0.size(); ++x) sample(x, out + x * ch);
    }
    /// Prepares sample() for row y: the two low rows blended.
    void blendRows(int y) {
        const float v =
            std::clamp((float(y) + 0.5f) * float(m_low.height()) / float(m_height) - 0.5f, 0.0f,
                       float(m_low.height() - 1));
        const int y0 = int(v), y1 = std::min(y0 + 1, m_low.height() - 1);
        const float ty = v - float(y0);
        const float* a = m_low.row(y0);
        const float* b = m_low.row(y1);
        for (std::size_t i = 0; i < m_blend.size(); ++i) m_blend[i] = a[i] + ty * (b[i] - a[i]);
    }
    /// Pixel x of the row that blendRows prepared, `channels` floats into out.
    void sample(std::size_t x, float* out) const {
        const int ch = m_low.channels();
        const float* p = m_blend.data() + std::size_t(m_x0[x]) * ch;
        const float* q = m_blend.data() + std::size_t(m_x1[x]) * ch;
        for (int c = 0; c < ch; ++c) out[c] = p[c] + m_t[x] * (q[c] - p[c]);
    }

  private:
    const Image& m_low;
    int m_height;
    std::vector<int> m_x0, m_x1;
    std::vector<float> m_t, m_blend;
};

// One row of the next pyramid level: dst (packed RGB, w pixels) = the mean of each 2 x 2
// block of rows r0 and r1 (`ch` floats a pixel, `width` pixels, the last column repeated
// where width is odd), each sample times k, summed in the block's reading order.
CHIARO_AVX2_CLONES void boxDownRow(const float* r0, const float* r1, int width, int ch, float k,
                                   int w, float* dst) {
    for (int x = 0; x < w; ++x) {
        const std::size_t a = std::size_t(2 * x) * ch,
                          b = std::size_t(std::min(2 * x + 1, width - 1)) * ch;
        for (int c = 0; c < 3; ++c) {
            float s = 0;
            s += r0[a + c] * k;
            s += r0[b + c] * k;
            s += r1[a + c] * k;
            s += r1[b + c] * k;
            dst[3 * x + c] = s * 0.25f;
        }
    }
}

// Acuity loss: each pixel reads the 2x2-box pyramid at the level whose cell is half a
// cycle of the finest frequency resolvable at its adaptation luminance. Level 0 is the
// pixel itself; the levels above are the image in cd/m^2 box-filtered.
struct AcuityPyramid {
    std::vector<Image> levels; ///< pyramid levels 1, 2, ... (RGB, cd/m^2)
    Image levelOfSample;       ///< the level to read, per foveal sample
};

AcuityPyramid acuityPyramid(const Image& scene, float toNits, const Image& fov,
                            double pixelsPerDegree) {
    AcuityPyramid a;
    for (const Image* prev = &scene; prev->width() > 1 || prev->height() > 1;) {
        const int w = std::max(1, prev->width() / 2), h = std::max(1, prev->height() / 2);
        // Level 1 scales the scene's samples to cd/m^2 as it reads them.
        const float k = prev == &scene ? toNits : 1.0f;
        Image next = Image::uninitialised(w, h, 3);
        parallelRows(h, [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y)
                boxDownRow(prev->row(2 * y), prev->row(std::min(2 * y + 1, prev->height() - 1)),
                           prev->width(), prev->channels(), k, w, next.row(y));
        });
        a.levels.push_back(std::move(next));
        prev = &a.levels.back();
    }
    // The pyramid level is a function of the adaptation luminance, which is a foveal
    // quantity: evaluate it per foveal sample and interpolate the level per pixel.
    const auto maxLevel = double(a.levels.size());
    a.levelOfSample = Image(fov.width(), fov.height(), 1);
    for (int y = 0; y < fov.height(); ++y)
        for (int x = 0; x < fov.width(); ++x) {
            const double cycles = std::max(0.5, visualAcuity(fov.at(x, y)));
            a.levelOfSample.at(x, y) =
                float(std::clamp(std::log2(pixelsPerDegree / (2 * cycles)), 0.0, maxLevel));
        }
    return a;
}

// Applies the acuity loss to rows of the image in cd/m^2, one thread's rows at a time.
class AcuityRows {
  public:
    AcuityRows(const AcuityPyramid& a, int width, int height)
        : m_levelRows(a.levelOfSample, width, height), m_level(std::size_t(width)) {
        for (const Image& p : a.levels) m_levelImages.emplace_back(p, width, height);
    }
    /// row (packed RGB, cd/m^2, row y) = the pyramid read at each pixel's level.
    void apply(int y, float* row) {
        const std::size_t W = m_level.size();
        m_levelRows.row(y, m_level.data());
        float top = 0;
        for (float l : m_level) top = std::max(top, l);
        if (top <= 0.0f) return; // the whole row is resolved at full resolution
        const int levels = int(m_levelImages.size());
        const int needed = std::min(levels, int(top) + 1);
        for (int l = 1; l <= needed; ++l) m_levelImages[std::size_t(l - 1)].blendRows(y);
        // Linear interpolation between the two levels around the pixel's, with the tent
        // weights max(0, 1 - |level - l|); each pixel samples only those two.
        for (std::size_t x = 0; x < W; ++x) {
            const float level = m_level[x];
            const int lo = int(level);
            if (!(level > 0.0f)) continue; // level 0: the pixel itself (and NaN: no level)
            float* px = row + 3 * x;
            float a[3], b[3] = {0, 0, 0};
            if (lo == 0)
                std::copy_n(px, 3, a);
            else
                m_levelImages[std::size_t(lo - 1)].sample(x, a);
            const float wa = std::max(0.0f, 1.0f - std::fabs(level - float(lo)));
            const float wb = std::max(0.0f, 1.0f - std::fabs(level - float(lo + 1)));
            if (lo < levels) m_levelImages[std::size_t(lo)].sample(x, b);
            for (int c = 0; c < 3; ++c) px[c] = wa * a[c] + wb * b[c];
        }
    }

  private:
    RowUpsampler m_levelRows;
    std::vector<RowUpsampler> m_levelImages;
    std::vector<float> m_level;
};

// row = keep * row + add * veil, per pixel (3 channels): the veil replaces a fraction of
// each pixel by the glare of the others.
CHIARO_AVX2_CLONES void addVeil(float* row, const float* veil, int width, float keep, float add) {
    for (int x = 0; x < width; ++x)
        for (int c = 0; c < 3; ++c) row[3 * x + c] = row[3 * x + c] * keep + veil[x] * add;
}

// Scotopic colour loss (pcond): below the top of the mesopic range the colour fades into
// the scotopic luminance, completely below its bottom. Photopic pixels (most of a lit
// scene) are left as they are; the rest in float, so the loop vectorises.
CHIARO_AVX2_CLONES void scotopicColourLoss(float* row, int width) {
    const float bottom = float(kBottomMesopic), top = float(kTopMesopic);
    const float perNit = float(1 / (kTopMesopic - kBottomMesopic));
    for (int x = 0; x < width; ++x) {
        const glm::vec3 c(row[3 * x], row[3 * x + 1], row[3 * x + 2]);
        const float Lw = luminance(c);
        if (Lw >= top) continue;
        const glm::vec3 xyz = rec709ToXyz(c);
        // Scotopic luminance from XYZ (Larson's approximation, used by pcond).
        const float scot =
            xyz.x > 0 ? std::max(0.0f, xyz.y * (1.33f * (1.0f + (xyz.y + xyz.z) / xyz.x) - 1.68f))
                      : 0.0f;
        const float inColour = Lw <= bottom ? 0.0f : (Lw - bottom) * perNit;
        const glm::vec3 out = c * inColour + glm::vec3((1 - inColour) * scot);
        row[3 * x] = out.x, row[3 * x + 1] = out.y, row[3 * x + 2] = out.z;
    }
}

// dst (packed RGB) = the pixels' R, G, B times k.
CHIARO_AVX2_CLONES void scaleToRgb(const float* src, int width, int ch, float k, float* dst) {
    for (int x = 0; x < width; ++x)
        for (int c = 0; c < 3; ++c) dst[3 * x + c] = src[std::size_t(x) * ch + c] * k;
}

} // namespace

namespace {

// The fitted mapping tabulated against log2 of world luminance (4096 steps over the foveal
// range and two stops either side), so a pixel costs a fast log2 and a lookup instead of
// a log and an exp. Below the table the value scales proportionally (0 in histogram mode;
// linear mode stays linear); above it, the last value (white).
struct WardCurve {
    std::vector<float> table;
    float u0 = 0, perStep = 1; // table index = (log2 Lw - u0) * perStep
    // Branch-free (arithmetic clamps, a gather), so mapLuminance's span loop vectorises.
    [[gnu::always_inline]] float operator()(float worldNits) const {
        const float t = (fastLog2(worldNits) - u0) * perStep;
        const float tc = glsl::min(glsl::max(t, 0.0f), float(table.size()) - 1.001f);
        const int i = int(tc);
        const float f = tc - float(i);
        const float* p = table.data();
        const float v = p[i] + f * (p[i + 1] - p[i]);
        return v * fastExp2(glsl::min(t, 0.0f) / perStep); // proportional below the table
    }
};

WardCurve tabulate(const WardMapping& mapping, double lo, double hi) {
    constexpr int kSteps = 4096;
    WardCurve c;
    c.u0 = float(std::log2(lo) - 2);
    const float u1 = float(std::log2(hi) + 2);
    c.perStep = float(kSteps - 1) / (u1 - c.u0);
    c.table.resize(kSteps);
    for (int i = 0; i < kSteps; ++i)
        c.table[std::size_t(i)] =
            float(mapping.displayValue(std::exp2(c.u0 + double(i) / c.perStep)));
    return c;
}

} // namespace

Image wardHistogram(const Image& scene, const WardHistogramParams& params, float exposure,
                    float saturation, WardHistogramReport* report) {
    DisplayOutput out;
    wardHistogram(scene, params, exposure, saturation, report, nullptr, out);
    return std::move(out.display);
}

void wardHistogram(const Image& scene, const WardHistogramParams& params, float exposure,
                   float saturation, WardHistogramReport* report, const DisplayEncoder* encoder,
                   DisplayOutput& out) {
    params.validate();
    const int W = scene.width(), H = scene.height(), ch = scene.channels();
    const float toNits = float(params.nitsPerUnit);
    const double ppd = double(W) / params.fovDegrees;
    const bool modifiesImage = params.acuity || params.veil || params.scotopic;
    const FovealGrid grid = fovealGrid(W, H, ppd);
    Image fov = fovealImage(scene, grid, toNits);
    // pcond's point samples, of the image as it is (before acuity and veil), as pcond reads
    // them from its input.
    const std::vector<float> points =
        params.samples == WardSamples::Pcond
            ? pointSamples(scene, toNits, 16 * std::size_t(grid.width) * std::size_t(grid.height))
            : std::vector<float>();
    // The human-vision options change the image before it is mapped: acuity, then the veil,
    // then scotopic colour loss (pcond's order). They are applied row by row as the rows are
    // mapped, from what they need of the whole image (the pyramid, the veil), which comes
    // from the foveal samples before the veil is added to them.
    const AcuityPyramid acuity =
        params.acuity ? acuityPyramid(scene, toNits, fov, ppd) : AcuityPyramid();
    const float keep = float(1 - kVeilFraction), add = float(kVeilFraction);
    const Image veil = params.veil ? veilImage(fov, grid) : Image();
    if (params.veil)
        for (int y = 0; y < fov.height(); ++y)
            for (int x = 0; x < fov.width(); ++x)
                fov.at(x, y) = keep * fov.at(x, y) + add * veil.at(x, y);
    std::vector<float> samples(fov.data(), fov.data() + fov.pixelCount());
    const WardMapping mapping = fitWardMapping(samples, points, params, report);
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
    // Exposure is applied to the fitted mapping's input: the curve is fitted on the scene
    // as it is, and a brighter exposure pushes it up that curve.
    const double lo = std::max(report ? report->worldMin : 0.0, kMinNits);
    double hi = 0;
    for (float v : samples) hi = std::max(hi, double(v));
    const double tableLo = mapping.linear ? kMinNits : std::exp(mapping.bmin);
    const double tableHi =
        std::max({hi, lo * 2, tableLo * 2, mapping.linear ? 0.0 : std::exp(mapping.bmax)});
    const WardCurve curve = tabulate(mapping, tableLo, tableHi);
    if (!modifiesImage)
        return mapLuminance(scene, toNits * exposure, saturation, curve, encoder, out);
    if (encoder)
        out.encoded = encoder->allocate(W, H);
    else
        out.display = Image::uninitialised(W, H, 3);
    parallelRows(
        H,
        [&](int y0, int y1) {
            // Per block of 64 rows: the upsamplers' set-up is O(W).
            std::optional<AcuityRows> acuityRows;
            if (params.acuity) acuityRows.emplace(acuity, W, H);
            std::optional<RowUpsampler> veilRows;
            if (params.veil) veilRows.emplace(veil, W, H);
            const auto w = static_cast<std::size_t>(W);
            std::vector<float> row(3 * w), v(w), mapped(encoder ? 3 * w : 0);
            for (int y = y0; y < y1; ++y) {
                const float* src = scene.row(y);
                scaleToRgb(src, W, ch, toNits, row.data());
                if (acuityRows) acuityRows->apply(y, row.data());
                if (veilRows) {
                    veilRows->row(y, v.data());
                    addVeil(row.data(), v.data(), W, keep, add);
                }
                if (params.scotopic) scotopicColourLoss(row.data(), W);
                float* dst = encoder ? mapped.data() : out.display.row(y);
                if (saturation == 1.0f)
                    detail::mapLuminanceRowPlain(row.data(), W, 3, exposure, curve, dst);
                else
                    detail::mapLuminanceRowSaturated(row.data(), W, 3, exposure, saturation, curve,
                                                     dst);
                if (encoder) encoder->encodeRowInto(dst, W, 3, y, out.encoded);
            }
        },
        64);
}
} // namespace chiaro
