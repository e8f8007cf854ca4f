#include "chiaro/tonemap/mantiuk08.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/fast_math.h"
#include "chiaro/core/parallel.h"
#include "chiaro/core/simplex_qp.h"
#include "chiaro/core/target_clones.h"
#include "chiaro/tonemap/sequence.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace chiaro {

// ---------------------------------------------------------------- display model

double DisplayModel::offset() const {
    return black + reflectivity / std::numbers::pi * ambientLux;
}

double DisplayModel::luminance(double v) const {
    return std::pow(std::clamp(v, 0.0, 1.0), gamma) * (peak - black) + offset();
}

double DisplayModel::dynamicRange() const {
    return std::log10(luminance(1) / luminance(0));
}

void DisplayModel::validate() const {
    if (!(gamma >= 1 && gamma <= 5))
        throw ParameterError("display gamma", fmt::format("must be within [1, 5] (got {})", gamma));
    if (!(black >= 0 && black < 1e5))
        throw ParameterError("display black",
                             fmt::format("must be within [0, 1e5) cd/m² (got {})", black));
    if (!(peak > black && peak <= 1e5))
        throw ParameterError("display peak",
                             fmt::format("must be above the black level ({}) and at most 1e5 "
                                         "cd/m² (got {})",
                                         black, peak));
    if (!(reflectivity >= 0 && reflectivity <= 1))
        throw ParameterError("display reflectivity",
                             fmt::format("must be within [0, 1] (got {})", reflectivity));
    if (!(ambientLux >= 0 && ambientLux <= 1e6))
        throw ParameterError("display ambient",
                             fmt::format("must be within [0, 1e6] lux (got {})", ambientLux));
    if (!(offset() > 0))
        throw ParameterError("display black",
                             "black level and ambient light are both 0: the display's dynamic "
                             "range would be infinite");
}

DisplayModel DisplayModel::parse(std::string_view spec) {
    // pfstmo's presets (display_function.cpp).
    if (spec == "lcd") return {2.2, 200, 0.8, 0.01, 60};
    if (spec == "lcd_office") return {2.2, 100, 0.8, 0.01, 400};
    if (spec == "lcd_bright") return {2.6, 500, 0.5, 0.01, 10};
    if (spec == "crt") return {2.2, 80, 1, 0.02, 60};
    DisplayModel m;
    auto bad = [&](std::string_view why) {
        return UsageError(fmt::format("--display-model '{}': {} (a preset lcd, lcd_office, "
                                      "lcd_bright, crt, or g=2.2:l=200:b=0.8:k=0.01:a=60)",
                                      spec, why));
    };
    std::string_view rest = spec;
    if (rest.empty()) throw bad("empty");
    while (!rest.empty()) {
        const std::size_t colon = rest.find(':');
        const std::string_view item = rest.substr(0, colon);
        rest = colon == std::string_view::npos ? std::string_view() : rest.substr(colon + 1);
        const std::size_t eq = item.find('=');
        if (eq == std::string_view::npos || eq == 0)
            throw bad(fmt::format("'{}' is not key=value", item));
        const std::string_view key = item.substr(0, eq), value = item.substr(eq + 1);
        double v = 0;
        const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
        if (ec != std::errc() || end != value.data() + value.size())
            throw bad(fmt::format("'{}' is not a number", value));
        if (key == "g")
            m.gamma = v;
        else if (key == "l")
            m.peak = v;
        else if (key == "b")
            m.black = v;
        else if (key == "k")
            m.reflectivity = v;
        else if (key == "a")
            m.ambientLux = v;
        else
            throw bad(fmt::format("unknown key '{}' (g, l, b, k, a)", key));
    }
    return m;
}

std::string DisplayModel::describe() const {
    return fmt::format("g={:g}:l={:g}:b={:g}:k={:g}:a={:g}", gamma, peak, black, reflectivity,
                       ambientLux);
}

void Mantiuk08Params::validate() const {
    display.validate();
    if (!(contrastEnhancement > 0 && contrastEnhancement <= 10))
        throw ParameterError("contrast enhancement",
                             fmt::format("must be within (0, 10] (got {})", contrastEnhancement));
    if (sceneAdaptation && !(*sceneAdaptation > 0 && *sceneAdaptation <= 1e8))
        throw ParameterError(
            "scene adaptation",
            fmt::format("must be within (0, 1e8] cd/m² (got {})", *sceneAdaptation));
    if (!(nitsPerUnit > 0 && std::isfinite(nitsPerUnit)))
        throw ParameterError("nits per unit", fmt::format("must be > 0 (got {})", nitsPerUnit));
    if (!(pixelsPerDegree > 0 && pixelsPerDegree <= 1000))
        throw ParameterError("pixels per degree",
                             fmt::format("must be within (0, 1000] (got {})", pixelsPerDegree));
}

// ---------------------------------------------------------------- vision model

double dalyCsf(double rho, double La) {
    if (rho <= 0) return 0; // the CSF's singularity at 0 cycles
    // Daly 1993 ("The visible differences predictor") with the image size 1 deg², viewing
    // distance 0.5 m, eccentricity 0 and orientation 0, as Mantiuk's implementation calls it.
    constexpr double P = 250, eps = 0.9, imageSize = 1, viewingDistance = 0.5;
    const double A = 0.801 * std::pow(1 + 0.7 / La, -0.2);
    const double B = 0.3 * std::pow(1 + 100 / La, 0.15);
    auto S = [&](double r) {
        const double b1 = B * eps * r;
        return std::pow(std::pow(3.23 * std::pow(r * r * imageSize, -0.3), 5.0) + 1.0, -0.2) * A *
               eps * r * std::exp(-b1) * std::sqrt(1 + 0.06 * std::exp(b1));
    };
    const double ra = 0.856 * std::pow(viewingDistance, 0.14); // accommodation
    return std::min(S(rho), S(rho / ra)) * P;
}

double contrastTransducer(double G, double sensitivity) {
    // Mantiuk, Myszkowski & Seidel 2006 ("A perceptual framework for contrast processing"),
    // the fit of the transducer of Wilson's model with W the Weber fraction of G.
    constexpr double Q = 3, A = 3.291, Bc = 3.433, E = 0.8, k = 0.2599;
    const double W = std::pow(10.0, std::fabs(G)) - 1;
    const double SC = sensitivity * W;
    const double T = A * (std::cbrt(1 + std::pow(SC, Q)) - 1) / (k * std::pow(Bc + SC, E));
    return G < 0 ? -T : T;
}

// ---------------------------------------------------------------- contrast histogram

namespace {

constexpr float kLogFloor = -8, kLogCeil = 8; // pfstmo's MIN_PHVAL, MAX_PHVAL (log10)
constexpr float kInvLn10 = 0.434294481903f;

/// Mirror index into [0, n): -1 -> 1, n -> n - 2, any distance (small images).
inline int mirror(int i, int n) {
    if (n == 1) return 0;
    const int period = 2 * n - 2;
    i %= period;
    if (i < 0) i += period;
    return i < n ? i : period - i;
}

constexpr float kKernelA = 0.4f;
constexpr float kKernel[5] = {0.25f - kKernelA / 2, 0.25f, kKernelA, 0.25f, 0.25f - kKernelA / 2};

/// The rows pass of one pyramid level: the 5-tap kernel with taps `step` apart.
void atrousRows(const Image& in, Image& out, int step) {
    const int W = in.width();
    parallelRows(in.height(), [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            const float* src = in.row(y);
            float* dst = out.row(y);
            const int inner0 = std::min(W, 2 * step), inner1 = std::max(inner0, W - 2 * step);
            auto edge = [&](int x) {
                float s = 0;
                for (int j = 0; j < 5; ++j) s += src[mirror(x + (j - 2) * step, W)] * kKernel[j];
                dst[x] = s;
            };
            for (int x = 0; x < inner0; ++x) edge(x);
            for (int x = inner0; x < inner1; ++x) {
                float s = 0;
                for (int j = 0; j < 5; ++j) s += src[x + (j - 2) * step] * kKernel[j];
                dst[x] = s;
            }
            for (int x = inner1; x < W; ++x) edge(x);
        }
    });
}

constexpr int kCells = ContrastHistogram::kContrasts * ContrastHistogram::kNodes;
/// Four interleaved copies of the histogram (pixel x counts into copy x mod 4) and a spill
/// cell: neighbouring pixels mostly fall into the same cell, and one copy would make every
/// increment wait for the previous one.
using Counts = std::array<std::uint32_t, 4 * (kCells + 1)>;
struct Partial {
    Counts c{};
    bool out = false;
};

/// Bins one row: background `low`, band-pass `high - low`. The cell indices are computed in
/// a branch-free loop (vectorised), then counted.
CHIARO_AVX2_CLONES void binRow(const float* high, const float* low, int W, Partial& p) {
    using CH = ContrastHistogram;
    constexpr float thr = 0.0043f; // about the discrimination threshold, log10
    constexpr int gCentre = CH::kContrasts / 2;
    constexpr float invStep = float(1 / CH::kStep);
    std::int32_t cell[256];
    for (int x0 = 0; x0 < W; x0 += 256) {
        const int n = std::min(256, W - x0);
        int outside = 0;
        for (int i = 0; i < n; ++i) {
            const float g = high[x0 + i] - low[x0 + i];
            // pfstmo's rounding, int(v + 0.5) (towards zero), kept so the bins are its bins.
            const float u = (low[x0 + i] - float(CH::kLowest)) * invStep + 0.5f;
            const float v = (g + 0.7f) * invStep + 0.5f;
            const int xOk = int(u > -1.0f) & int(u < float(CH::kNodes));
            const int gOk = int(v > -1.0f) & int(v < float(CH::kContrasts));
            outside |= 1 - xOk;
            const int xi = xOk ? int(u) : 0;
            int gi = gOk ? int(v) : 0;
            // A visible contrast below half a bin counts as one bin.
            gi = (g > thr && g < 0.05f) ? gCentre + 1 : gi;
            gi = (g < -thr && g > -0.05f) ? gCentre - 1 : gi;
            const int c = (xOk & gOk) ? gi * CH::kNodes + xi : kCells;
            cell[i] = c + (i & 3) * (kCells + 1);
        }
        for (int i = 0; i < n; ++i) ++p.c[std::size_t(cell[i])];
        p.out = p.out || outside != 0;
    }
}

} // namespace

ContrastHistogram contrastHistogram(const Image& scene, double scale, double pixelsPerDegree) {
    using CH = ContrastHistogram;
    const int W = scene.width(), H = scene.height(), ch = scene.channels();
    CH h;
    // Bands down to the first at or below 3 cycles per degree.
    int f = 0;
    for (; f < 8; ++f)
        if (0.5 * pixelsPerDegree / double(1 << f) <= 3) break;
    h.bands = f + 1;
    for (int b = 0; b < h.bands; ++b)
        h.bandFrequency.push_back(0.5 * pixelsPerDegree / double(1 << b));
    h.count.assign(std::size_t(h.bands) * CH::kContrasts * CH::kNodes, 0.0);
    if (scene.pixelCount() == 0) return h;

    // log10 luminance; black pixels take the darkest positive value (at least 1e-8).
    Image high = Image::uninitialised(W, H, 1), low = Image::uninitialised(W, H, 1);
    Image tmp = Image::uninitialised(W, H, 1);
    const float fscale = float(scale);
    struct Range {
        float lo, hi;
    };
    const Range range = deterministicReduceRows(
        H, Range{std::numeric_limits<float>::infinity(), 0.0f},
        [&](int y0, int y1) {
            Range r{std::numeric_limits<float>::infinity(), 0.0f};
            for (int y = y0; y < y1; ++y) {
                const float* row = scene.row(y);
                float* dst = high.row(y);
                for (int x = 0; x < W; ++x) {
                    const float L = luminanceOf(row + std::size_t(x) * ch) * fscale;
                    dst[x] = L;
                    if (L > 0 && L < r.lo) r.lo = L;
                    if (L > r.hi) r.hi = L;
                }
            }
            return r;
        },
        [](Range a, const Range& b) {
            return Range{std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
        });
    const float minPositive = range.lo;
    if (range.hi > 0) h.minLuminance = range.lo, h.maxLuminance = range.hi;
    const float floorLog =
        std::isfinite(minPositive) ? std::max(std::log10(minPositive), kLogFloor) : kLogFloor;
    const float floorL = std::pow(10.0f, floorLog), ceilL = std::pow(10.0f, kLogCeil);
    parallelRows(H, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            float* row = high.row(y);
            for (int x = 0; x < W; ++x) {
                float L = row[x];
                L = L < floorL ? floorL : L; // also black and the clamped negatives
                L = L > ceilL ? ceilL : L;
                row[x] = fastLog(L) * kInvLn10;
            }
        }
    });

    for (int band = 0; band < h.bands; ++band) {
        const int step = 1 << band;
        atrousRows(high, tmp, step);
        // The columns pass, fused with the binning; integer counts sum exactly, in any order.
        const Partial sum = deterministicReduceRows(
            H, Partial{},
            [&](int y0, int y1) {
                Partial p;
                for (int y = y0; y < y1; ++y) {
                    const float* rows[5];
                    for (int j = 0; j < 5; ++j) rows[j] = tmp.row(mirror(y + (j - 2) * step, H));
                    float* dst = low.row(y);
                    for (int x = 0; x < W; ++x) {
                        float v = 0;
                        for (int j = 0; j < 5; ++j) v += rows[j][x] * kKernel[j];
                        dst[x] = v;
                    }
                    binRow(high.row(y), dst, W, p);
                }
                return p;
            },
            [](Partial a, const Partial& b) {
                for (std::size_t k = 0; k < a.c.size(); ++k) a.c[k] += b.c[k];
                a.out = a.out || b.out;
                return a;
            });
        h.outOfRange = h.outOfRange || sum.out;
        constexpr int gCentre = CH::kContrasts / 2;
        for (int gi = 0; gi < CH::kContrasts; ++gi)
            for (int xi = 0; xi < CH::kNodes; ++xi)
                for (int copy = 0; copy < 4; ++copy)
                    h.at(band, gi, xi) +=
                        double(sum.c[std::size_t(copy * (kCells + 1) + gi * CH::kNodes + xi)]);
        for (int xi = 0; xi < CH::kNodes; ++xi) {
            if (h.at(band, gCentre, xi) == 0) continue;
            // pfstmo adds one count either side of every background with flat pixels (its
            // test `~gradient_exist` is always true), which keeps flat fields in the problem.
            h.at(band, gCentre + 1, xi) += 1;
            h.at(band, gCentre - 1, xi) += 1;
            for (int gi = 0; gi < CH::kContrasts; ++gi)
                if (gi != gCentre) h.total += h.at(band, gi, xi);
        }
        std::swap(high, low);
    }
    return h;
}

// ---------------------------------------------------------------- the curve

double Mantiuk08Curve::displayLuminance(double x) const {
    const double t = (x - ContrastHistogram::kLowest) / ContrastHistogram::kStep;
    if (t <= 0) return y.front();
    if (t >= double(y.size() - 1)) return y.back();
    const int i = int(t);
    const double a = std::pow(10.0, y[std::size_t(i)]), b = std::pow(10.0, y[std::size_t(i) + 1]);
    return std::log10(a + (b - a) * (t - double(i)));
}

namespace {

/// Tabulated CSF over the node luminances, interpolated linearly in log10 L (pfstmo's LUT).
struct CsfTable {
    std::array<double, ContrastHistogram::kNodes> s{};
    CsfTable(double rho) {
        for (int i = 0; i < ContrastHistogram::kNodes; ++i)
            s[std::size_t(i)] = dalyCsf(
                rho, std::pow(10.0, ContrastHistogram::kLowest + ContrastHistogram::kStep * i));
    }
    double operator()(double log10L) const {
        const double t = (log10L - ContrastHistogram::kLowest) / ContrastHistogram::kStep;
        if (t < 0) return s.front();
        const auto lo = std::size_t(t);
        const auto hi = std::size_t(std::ceil(t));
        if (hi >= s.size()) return s.back();
        if (lo == hi) return s[lo];
        return s[lo] + (s[hi] - s[lo]) * (t - double(lo));
    }
};

/// One row of the least-squares problem: the display contrast over steps [first, last) of
/// the optimised variables should be B (transducer units), weight N.
struct Equation {
    int first = 0, last = 0;
    double B = 0, N = 0;
    int band = 0, background = 0;
};

} // namespace

Mantiuk08Curve mantiuk08Curve(const ContrastHistogram& h, const Mantiuk08Params& params) {
    params.validate();
    using CH = ContrastHistogram;
    constexpr int nodes = CH::kNodes, steps = CH::kNodes - 1;
    constexpr int reach = (CH::kContrasts - 1) / 2; // 7 bins either way
    const DisplayModel& dm = params.display;
    const double dr = dm.dynamicRange();
    const double yMin = std::log10(dm.luminance(0)), yMax = std::log10(dm.luminance(1));
    auto xScale = [](int i) { return CH::kLowest + CH::kStep * i; };
    const double e = params.contrastEnhancement;

    std::vector<CsfTable> csf;
    for (int b = 0; b < h.bands; ++b) csf.emplace_back(h.bandFrequency[std::size_t(b)]);
    auto sceneSensitivity = [&](int band, int fromNode) {
        return params.sceneAdaptation
                   ? dalyCsf(h.bandFrequency[std::size_t(band)], *params.sceneAdaptation)
                   : csf[std::size_t(band)](xScale(fromNode));
    };

    // Which steps any cell spans; the range they cover.
    std::array<char, steps> used{};
    int lo = steps, hi = 0;
    auto forEachCell = [&](auto&& fn) {
        for (int b = 0; b < h.bands; ++b)
            for (int i = 0; i < nodes; ++i)
                for (int j = std::max(0, i - reach); j < std::min(steps, i + reach); ++j) {
                    if (i == j) continue;
                    const double N = h.at(b, j - i + reach, i);
                    if (N == 0) continue;
                    fn(b, i, j, N);
                }
    };
    forEachCell([&](int, int i, int j, double) {
        const int from = std::min(i, j), to = std::max(i, j);
        for (int l = from; l < to; ++l) used[std::size_t(l)] = 1;
        lo = std::min(lo, from), hi = std::max(hi, to - 1);
    });

    Mantiuk08Curve curve;
    if (lo > hi) { // nothing to preserve: the whole curve at the peak
        curve.y.fill(yMax);
        curve.converged = true;
        return curve;
    }
    // Variables: every used step, and the first step of each gap of unused ones (which then
    // stands for the whole gap); steps outside [lo, hi] are not variables.
    std::array<int, steps> var{};
    int L = 0;
    for (int l = 0; l < steps; ++l) {
        if (l < lo || l > hi || (!used[std::size_t(l)] && l > 0 && !used[std::size_t(l) - 1])) {
            var[std::size_t(l)] = -1;
            continue;
        }
        var[std::size_t(l)] = L++;
    }
    // The variables over steps [from, to): contiguous, as var is increasing where defined.
    auto span = [&](int from, int to, Equation& q) {
        q.first = L, q.last = 0;
        for (int l = from; l < to; ++l)
            if (var[std::size_t(l)] >= 0)
                q.first = std::min(q.first, var[std::size_t(l)]),
                q.last = std::max(q.last, var[std::size_t(l)] + 1);
        if (q.first >= q.last) q.first = q.last = 0;
    };
    std::vector<Equation> eqs;
    forEachCell([&](int b, int i, int j, double N) {
        Equation q;
        const int from = std::min(i, j), to = std::max(i, j);
        span(from, to, q);
        q.B = contrastTransducer((xScale(to) - xScale(from)) * e, sceneSensitivity(b, from));
        q.N = N, q.band = b, q.background = i;
        eqs.push_back(q);
    });
    // Join the frameworks: a gap of unused steps gets one cell of 10% of the total.
    for (int i = lo; i <= hi; ++i) {
        if (used[std::size_t(i)]) continue;
        int to = i + 1;
        while (!used[std::size_t(to)]) ++to;
        Equation q;
        span(i, to, q);
        const int band = h.bands - 1;
        q.B = contrastTransducer((xScale(to) - xScale(i)) * e, sceneSensitivity(band, i));
        q.N = h.total * 0.1, q.band = band, q.background = to;
        eqs.push_back(q);
        i = to;
    }
    curve.variables = L;
    curve.equations = int(eqs.size());

    // y at the nodes from the steps: the top at the display's peak, leftover range at the
    // bottom; a variable spanning a gap is spread linearly over it.
    auto nodeValues = [&](const std::vector<double>& d) {
        double sum = 0;
        for (double v : d) sum += v;
        double cy = yMin + (dr - sum), dy = 0;
        curve.y[0] = cy;
        for (int i = 0; i < steps; ++i) {
            if (var[std::size_t(i)] >= 0) {
                int j = i + 1;
                while (j < steps && var[std::size_t(j)] < 0) ++j;
                if (j == steps) { // the last variable: one step
                    curve.y[std::size_t(i)] = cy;
                    cy += d[std::size_t(var[std::size_t(i)])];
                    dy = 0;
                    continue;
                }
                dy = d[std::size_t(var[std::size_t(i)])] / double(j - i);
            }
            curve.y[std::size_t(i)] = cy;
            cy += dy;
        }
        curve.y[nodes - 1] = cy;
    };

    const auto nL = std::size_t(L);
    std::vector<double> d(nL, dr / L), prev, prefix(nL + 1), Hm(nL * nL), fv(nL);
    for (int it = 0; it < 200; ++it) {
        nodeValues(d);
        prefix[0] = 0;
        for (int v = 0; v < L; ++v)
            prefix[std::size_t(v) + 1] = prefix[std::size_t(v)] + d[std::size_t(v)];
        std::fill(Hm.begin(), Hm.end(), 0.0);
        std::fill(fv.begin(), fv.end(), 0.0);
        for (const Equation& q : eqs) {
            if (q.first == q.last) continue;
            const double Ax = prefix[std::size_t(q.last)] - prefix[std::size_t(q.first)];
            const double S = csf[std::size_t(q.band)](curve.y[std::size_t(q.background)]);
            // The transducer linearised at the current contrast (pfstmo: no division for a
            // contrast under 1e-4).
            const double K = contrastTransducer(Ax, S) / (std::fabs(Ax) < 1e-4 ? 1.0 : Ax);
            const double w = q.N * K * K, c = -q.N * K * q.B;
            for (int r = q.first; r < q.last; ++r) {
                double* row = &Hm[std::size_t(r) * std::size_t(L)];
                for (int cidx = q.first; cidx < q.last; ++cidx) row[cidx] += w;
                fv[std::size_t(r)] += c;
            }
        }
        prev = d;
        solveSimplexQp(Hm, fv, dr, d);
        ++curve.iterations;
        double change = 0;
        for (int v = 0; v < L; ++v)
            change = std::max(change, std::fabs(d[std::size_t(v)] - prev[std::size_t(v)]));
        if (change <= CH::kStep / 10) {
            curve.converged = true;
            break;
        }
    }
    nodeValues(d);
    return curve;
}

// ---------------------------------------------------------------- temporal filter

Mantiuk08TemporalFilter::Mantiuk08TemporalFilter(double fps, const DisplayModel& display) {
    if (!(fps > 1 && fps <= 1000))
        throw ParameterError("fps", fmt::format("must be within (1, 1000] (got {})", fps));
    // Third-order Butterworth, cut-off fc = 0.5 Hz, by the bilinear transform with the
    // cut-off prewarped: K = tan(pi fc / fps). pfstmo's tabulated coefficients for 25, 30
    // and 60 fps are this design (mantiuk08_test.cpp).
    const double K = std::tan(std::numbers::pi * 0.5 / fps), K2 = K * K, K3 = K2 * K;
    const double a0 = 1 + 2 * K + 2 * K2 + K3;
    a_ = {1, (-3 - 2 * K + 2 * K2 + 3 * K3) / a0, (3 - 2 * K - 2 * K2 + 3 * K3) / a0,
          (-1 + 2 * K - 2 * K2 + K3) / a0};
    b_ = {K3 / a0, 3 * K3 / a0, 3 * K3 / a0, K3 / a0};
    yMin_ = std::log10(display.luminance(0));
    yMax_ = std::log10(display.luminance(1));
}

Mantiuk08Curve Mantiuk08TemporalFilter::filter(const Mantiuk08Curve& raw) {
    x_.insert(x_.begin(), raw.y);
    if (x_.size() > 4) x_.pop_back();
    // Missing history is the oldest raw curve, input and output alike (pfstmo's start).
    auto xs = [&](std::size_t t) -> const auto& {
        return x_[std::min(t, x_.size() - 1)];
    };
    auto ys = [&](std::size_t t) -> const auto& {
        return t - 1 < y_.size() ? y_[t - 1] : x_.back();
    };
    std::array<double, ContrastHistogram::kNodes> out{};
    for (std::size_t i = 0; i < out.size(); ++i) {
        double v = 0;
        for (std::size_t t = 0; t < 4; ++t) {
            v += b_[t] * xs(t)[i];
            if (t > 0) v -= a_[t] * ys(t)[i];
        }
        out[i] = v;
    }
    y_.insert(y_.begin(), out);
    if (y_.size() > 3) y_.pop_back();
    Mantiuk08Curve c = raw;
    // Clamped for use, not in the history (clamping there would make the IIR ring).
    for (std::size_t i = 0; i < out.size(); ++i) c.y[i] = std::clamp(out[i], yMin_, yMax_);
    return c;
}

// ---------------------------------------------------------------- the operator

namespace {

constexpr float kK1 = 1.48f, kK2 = 0.82f; // Mantiuk et al. 2009's saturation fit
constexpr float kLog2E = 1.44269504089f;

struct ApplyTables {
    std::array<float, ContrastHistogram::kNodes + 1> Ld{}, s{}; ///< +1: the top, repeated
    float scale = 1;                                            ///< input units -> cd/m²
    float offset = 0, invGain = 1;
};

/// `n` pixels (n <= 256) of the operator's output; plain loops over the span, masks as
/// products (see apply.h) so that GCC vectorises what it can.
template <int ch>
CHIARO_AVX2_CLONES void mapRow(const float* src, int n, const ApplyTables& t, float* rgb) {
    float planes[3][256], logL[256], Ld[256], s[256], lit[256];
    for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) planes[c][i] = src[std::size_t(i) * ch + c];
    for (int i = 0; i < n; ++i) {
        float L = glsl::luminance(glsl::vec3(planes[0][i], planes[1][i], planes[2][i])) * t.scale;
        lit[i] = float(L > 0.0f);               // black stays black (pfstmo maps it as 1e-8 cd/m²)
        L = L + float(L < 1e-8f) * (1e-8f - L); // pfstmo's floor
        logL[i] = fastLog(L);
    }
    constexpr float last = float(ContrastHistogram::kNodes - 1);
    for (int i = 0; i < n; ++i) {
        float u = (logL[i] * kInvLn10 + 8.0f) * 10.0f; // node coordinate
        u = u > 0.0f ? u : 0.0f;
        u = u < last ? u : last;
        const int k = int(u);
        const float fr = u - float(k);
        Ld[i] = t.Ld[std::size_t(k)] + fr * (t.Ld[std::size_t(k) + 1] - t.Ld[std::size_t(k)]);
        s[i] = t.s[std::size_t(k)] + fr * (t.s[std::size_t(k) + 1] - t.s[std::size_t(k)]);
    }
    // Each loop kept to one select: more stop GCC from vectorising it.
    const float scale = t.scale, offset = t.offset, invGain = t.invGain;
    for (int c = 0; c < 3; ++c)
        for (int i = 0; i < n; ++i) {
            // (C / L)^s Ld. A black channel is 1e-30: black unless s = 0, where the curve
            // is flat and takes the colour with it (as pfstmo's floor of 1e-8 does).
            const float C = planes[c][i] * scale;
            const float ratio = fastExp2(s[i] * kLog2E * (fastLog(C + 1e-30f) - logL[i]));
            planes[c][i] = (ratio * Ld[i] - offset) * invGain;
        }
    for (int c = 0; c < 3; ++c)
        for (int i = 0; i < n; ++i) {
            const float v = planes[c][i] * lit[i];
            planes[c][i] = v > 0.0f ? v : 0.0f;
        }
    for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) {
            const float v = planes[c][i];
            rgb[3 * i + c] = v < 1.0f ? v : 1.0f;
        }
}

} // namespace

void mantiuk08(const Image& scene, const Mantiuk08Params& params, float exposure, float saturation,
               Mantiuk08Report* report, const DisplayEncoder* encoder, DisplayOutput& out,
               ToneMapSequence* sequence) {
    params.validate();
    const int W = scene.width(), H = scene.height(), ch = scene.channels();
    const double scale = params.nitsPerUnit * double(exposure);
    const ContrastHistogram h = contrastHistogram(scene, scale, params.pixelsPerDegree);
    Mantiuk08Curve curve = mantiuk08Curve(h, params);
    if (sequence) curve = sequence->filterCurve(curve, params.display);

    const DisplayModel& dm = params.display;
    ApplyTables t;
    t.scale = float(scale);
    t.offset = float(dm.offset());
    t.invGain = float(1.0 / (dm.peak - dm.black));
    constexpr int nodes = ContrastHistogram::kNodes;
    for (int i = 0; i < nodes; ++i) {
        t.Ld[std::size_t(i)] = float(std::pow(10.0, curve.y[std::size_t(i)]));
        if (i + 1 < nodes) {
            const double c = std::max((curve.y[std::size_t(i) + 1] - curve.y[std::size_t(i)]) /
                                          ContrastHistogram::kStep,
                                      0.0);
            const double p = std::pow(c, double(kK2));
            t.s[std::size_t(i)] = float((1 + kK1) * p / (1 + kK1 * p) * saturation);
        } else {
            t.s[std::size_t(i)] = 1; // pfstmo's last node (beyond any image it maps)
        }
    }
    t.Ld[nodes] = t.Ld[nodes - 1];
    t.s[nodes] = t.s[nodes - 1];

    produceRows(W, H, encoder, out, [&](int y, int x0, int count, float* rgb) {
        for (int i = 0; i < count; i += 256) {
            const int m = std::min(256, count - i);
            const float* src = scene.row(y) + std::size_t(x0 + i) * ch;
            if (ch == 3)
                mapRow<3>(src, m, t, rgb + 3 * i);
            else
                mapRow<4>(src, m, t, rgb + 3 * i);
        }
    });

    if (report) {
        report->curve = curve;
        report->display = dm;
        report->outOfRange = h.outOfRange;
        report->table.clear();
        if (h.maxLuminance > 0) { // the range the histogram's pass measured, in cd/m²
            const double wlo = h.minLuminance, whi = std::max(h.maxLuminance, wlo * 2);
            report->worldMin = std::log10(wlo), report->worldMax = std::log10(whi);
            for (int i = 0; i < 256; ++i) {
                const double Lw = wlo * std::pow(whi / wlo, i / 255.0);
                const double Ld = std::pow(10.0, curve.displayLuminance(std::log10(Lw)));
                const double v = std::clamp((Ld - dm.offset()) / (dm.peak - dm.black), 0.0, 1.0);
                report->table.push_back({Lw, v, Ld});
            }
        }
    }
}

Image mantiuk08(const Image& scene, const Mantiuk08Params& params, float exposure, float saturation,
                Mantiuk08Report* report) {
    DisplayOutput out;
    mantiuk08(scene, params, exposure, saturation, report, nullptr, out);
    return std::move(out.display);
}

} // namespace chiaro
