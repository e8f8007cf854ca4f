#include "chiaro/tonemap/durand.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/fast_math.h"
#include "chiaro/core/glsl.h"
#include "chiaro/core/parallel.h"
#include "chiaro/core/target_clones.h"
#include "chiaro/tonemap/gaussian.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace chiaro {
namespace glsl {
#include "common/durand.glsl"
} // namespace glsl

void DurandParams::validate() const {
    if (sigmaS && !(*sigmaS > 0 && *sigmaS <= 1e4))
        throw ParameterError("sigma s",
                             fmt::format("must be within (0, 10000] px (got {})", *sigmaS));
    if (!(sigmaR > 0 && sigmaR <= 100))
        throw ParameterError("sigma r", fmt::format("must be within (0, 100] (got {})", sigmaR));
    if (!(baseContrast > 0 && baseContrast <= 100))
        throw ParameterError("base contrast",
                             fmt::format("must be within (0, 100] (got {})", baseContrast));
}

namespace {

constexpr float kLog2E = 1.44269504089f;

/// Durand's input intensity (20 R + 40 G + B) / 61, as on his web page and in pfstmo.
inline float intensityOf(const float* p) {
    return glsl::durandIntensity(p[0], p[1], p[2]);
}

/// dst = ln(max(intensity, floorL)) of a row.
CHIARO_AVX2_CLONES void lnIntensityRow(const float* src, int width, int ch, float floorL,
                                       float* dst) {
    for (int x = 0; x < width; ++x) dst[x] = intensityOf(src + std::size_t(x) * ch);
    for (int x = 0; x < width; ++x) dst[x] = fastLog(std::max(dst[x], floorL));
}

/// The output of `n` pixels (n <= 256): ln Id = (cf - 1) B + ln I + offset, then each
/// channel (C / I)^s Id = 2^(s log2 C + durandLog2Scale), clamped to [0, 1]; a black
/// channel stays exactly 0. Plain loops over the span, masks as products rather than
/// selects, so that GCC vectorises them (see apply.h).
template <int ch>
CHIARO_AVX2_CLONES void mapRow(const float* src, const float* B, int n, float floorL, float cf,
                               float offset, float s, float* rgb) {
    float q[256], planes[3][256];
    for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) planes[c][i] = src[std::size_t(i) * ch + c];
    for (int i = 0; i < n; ++i) {
        const float I = glsl::durandIntensity(planes[0][i], planes[1][i], planes[2][i]);
        const float If = I + float(I < floorL) * (floorL - I); // max(I, floor) without a select
        q[i] = glsl::durandLog2Scale(fastLog(If), B[i], cf, s, offset);
    }
    const float sl = s * kLog2E;
    for (int c = 0; c < 3; ++c)
        for (int i = 0; i < n; ++i) {
            const float C = planes[c][i];
            const float v = float(C > 0.0f) * fastExp2(sl * fastLog(C + 1e-30f) + q[i]);
            planes[c][i] = v < 1.0f ? v : 1.0f;
        }
    for (int i = 0; i < n; ++i)
        for (int c = 0; c < 3; ++c) rgb[3 * i + c] = planes[c][i];
}

/// The bilateral grid: [y][x][z] with z fastest, each cell holding the splatted sum of ln I
/// and the weight side by side (a trilinear read touches four pairs of adjacent cells).
struct Cell {
    float v = 0, w = 0;
};
struct Grid {
    int w = 0, h = 0, d = 0;
    std::vector<Cell> cells;
    std::size_t at(int y, int x, int z) const {
        return (std::size_t(y) * std::size_t(w) + std::size_t(x)) * std::size_t(d) + std::size_t(z);
    }
};

/// Blurs the grid along one axis: `lines` lines of `len` cells `step` apart, line i
/// starting at start(i); zero outside (empty cells weigh nothing).
template <class Start>
void blurLines(std::vector<Cell>& a, std::size_t lines, int len, std::size_t step,
               const std::vector<float>& k, Start&& start) {
    const int r = int(k.size() / 2);
    parallelFor(lines, [&](std::size_t i) {
        thread_local std::vector<Cell> line;
        line.assign(std::size_t(len), Cell{});
        const std::size_t s = start(i);
        for (int j = 0; j < len; ++j) line[std::size_t(j)] = a[s + std::size_t(j) * step];
        for (int j = 0; j < len; ++j) {
            Cell acc;
            for (int t = std::max(-r, -j); t <= std::min(r, len - 1 - j); ++t) {
                const float kt = k[std::size_t(t + r)];
                acc.v += kt * line[std::size_t(j + t)].v, acc.w += kt * line[std::size_t(j + t)].w;
            }
            a[s + std::size_t(j) * step] = acc;
        }
    });
}

void blurGrid(Grid& g, const std::vector<float>& kSpace, const std::vector<float>& kRange) {
    const std::size_t W = std::size_t(g.w), H = std::size_t(g.h), D = std::size_t(g.d);
    blurLines(g.cells, H * W, g.d, 1, kRange, [&](std::size_t i) { return i * D; });
    blurLines(g.cells, H * D, g.w, D, kSpace,
              [&](std::size_t i) { return (i / D) * W * D + i % D; });
    blurLines(g.cells, W * D, g.h, W * D, kSpace, [&](std::size_t i) { return i; });
}

} // namespace

DurandGridGeometry durandGridGeometry(int width, int height, const DurandParams& params) {
    DurandGridGeometry g;
    g.sigmaS = params.sigmaS.value_or(0.02 * std::max(width, height));
    g.cell = float(std::max(1.0, g.sigmaS / 2));
    g.invCell = 1.0f / g.cell;
    g.width = int(std::ceil(float(width) * g.invCell));
    g.height = int(std::ceil(float(height) * g.invCell));
    g.cellRange = float(params.sigmaR / 2);
    g.invCellRange = 1.0f / g.cellRange;
    // Sigma of 2 cells in each axis (fewer where sigma_s is under 2 px: the cells are 1 px).
    g.spatialSigmaCells = float(g.sigmaS / double(g.cell));
    g.rangeSigmaCells = 2.0f;
    return g;
}

Image durandBase(const Image& scene, const DurandParams& params, DurandReport* report) {
    params.validate();
    const int W = scene.width(), H = scene.height(), ch = scene.channels();
    // The intensity's range (its darkest positive value is also the floor for black).
    struct Range {
        float lo = std::numeric_limits<float>::infinity(), hi = 0;
    };
    const Range range = deterministicReduceRows(
        H, Range{},
        [&](int y0, int y1) {
            Range r;
            for (int y = y0; y < y1; ++y)
                for (int x = 0; x < W; ++x) {
                    const float v = intensityOf(scene.row(y) + std::size_t(x) * ch);
                    if (v > 0) r.lo = std::min(r.lo, v);
                    r.hi = std::max(r.hi, v);
                }
            return r;
        },
        [](Range a, const Range& b) {
            a.lo = std::min(a.lo, b.lo), a.hi = std::max(a.hi, b.hi);
            return a;
        });
    const float floorL = std::isfinite(range.lo) ? range.lo : 1.0f;
    const float lmin = fastLog(floorL);
    const float lmax = fastLog(std::max(range.hi, floorL));

    const DurandGridGeometry geo = durandGridGeometry(W, H, params);
    Grid g;
    g.w = geo.width, g.h = geo.height;
    g.d = glsl::durandDepth(lmin, lmax, geo.invCellRange);
    const std::size_t cells = std::size_t(g.w) * std::size_t(g.h) * std::size_t(g.d);
    g.cells.assign(cells, Cell{});

    // Splat, in parallel over the grid's rows (each owns a band of image rows).
    Image l = Image::uninitialised(W, H, 1);
    const float invRs = geo.invCellRange;
    parallelFor(std::size_t(g.h), [&](std::size_t gy) {
        // The image rows whose cell is gy.
        auto firstRow = [&](int cell) {
            return glsl::durandFirstPixel(cell, H, geo.cell, geo.invCell, g.h);
        };
        const int y0 = firstRow(int(gy)), y1 = firstRow(int(gy) + 1);
        for (int y = y0; y < y1; ++y) {
            float* lr = l.row(y);
            lnIntensityRow(scene.row(y), W, ch, floorL, lr);
            for (int x = 0; x < W; ++x) {
                const int gx = glsl::durandCellOf(x, geo.invCell, g.w);
                const float z = (lr[x] - lmin) * invRs;
                const int z0 = std::clamp(int(z), 0, g.d - 2);
                const float fz = std::clamp(z - float(z0), 0.0f, 1.0f);
                Cell* c = &g.cells[g.at(int(gy), gx, z0)];
                c[0].v += (1 - fz) * lr[x], c[0].w += 1 - fz;
                c[1].v += fz * lr[x], c[1].w += fz;
            }
        }
    });
    blurGrid(g, gaussianKernel(geo.spatialSigmaCells), gaussianKernel(geo.rangeSigmaCells));

    // Slice: trilinear in the grid, value over weight.
    Image base = Image::uninitialised(W, H, 1);
    std::vector<glsl::DurandBetween> columns(static_cast<std::size_t>(W));
    for (int x = 0; x < W; ++x) columns[std::size_t(x)] = glsl::durandBetween(x, geo.invCell, g.w);
    const std::size_t D = std::size_t(g.d);
    parallelRows(H, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            const glsl::DurandBetween r = glsl::durandBetween(y, geo.invCell, g.h);
            const Cell* row0 = &g.cells[g.at(r.c0, 0, 0)];
            const Cell* row1 = &g.cells[g.at(r.c1, 0, 0)];
            const float* lr = l.row(y);
            float* dst = base.row(y);
            for (int x = 0; x < W; ++x) {
                const glsl::DurandBetween& c = columns[std::size_t(x)];
                const float z = (lr[x] - lmin) * invRs;
                const int z0 = std::min(int(z), g.d - 2); // l >= lmin: z >= 0
                const float fz = std::min(z - float(z0), 1.0f);
                const std::size_t o0 = std::size_t(c.c0) * D + std::size_t(z0);
                const std::size_t o1 = std::size_t(c.c1) * D + std::size_t(z0);
                const float w00 = (1 - c.f) * (1 - r.f), w01 = c.f * (1 - r.f);
                const float w10 = (1 - c.f) * r.f, w11 = c.f * r.f;
                auto lerpZ = [&](const Cell* p) {
                    return Cell{p[0].v + fz * (p[1].v - p[0].v), p[0].w + fz * (p[1].w - p[0].w)};
                };
                const Cell a = lerpZ(row0 + o0), b = lerpZ(row0 + o1);
                const Cell e = lerpZ(row1 + o0), f = lerpZ(row1 + o1);
                const float v = w00 * a.v + w01 * b.v + w10 * e.v + w11 * f.v;
                const float wsum = w00 * a.w + w01 * b.w + w10 * e.w + w11 * f.w;
                // The pixel's own splat is in these cells, so wsum > 0 unless the blur
                // underflowed; then the pixel is its own base.
                dst[x] = wsum > 1e-20f ? v / wsum : lr[x];
            }
        }
    });
    if (report) {
        report->intensityFloor = floorL;
        report->sigmaS = geo.sigmaS;
        report->gridWidth = g.w, report->gridHeight = g.h, report->gridDepth = g.d;
    }
    return base;
}

void durand(const Image& scene, const DurandParams& params, const LuminanceStats& stats,
            float exposure, float saturation, DurandReport* report, const DisplayEncoder* encoder,
            DisplayOutput& out, double anchor) {
    params.validate();
    const int W = scene.width(), H = scene.height(), ch = scene.channels();
    if (stats.positive == 0) { // black in, black out
        produceRows(W, H, encoder, out,
                    [&](int, int, int count, float* rgb) { std::fill_n(rgb, 3 * count, 0.0f); });
        return;
    }
    DurandReport rep;
    const Image B = durandBase(scene, params, &rep);

    // B_1 and B_99 from at most about a million samples (every k-th pixel).
    const std::size_t n = scene.pixelCount();
    const std::size_t stride = std::max<std::size_t>(1, n / 1000000);
    std::vector<float> samples;
    samples.reserve(n / stride + 1);
    for (std::size_t i = 0; i < n; i += stride)
        samples.push_back(B.row(int(i / std::size_t(W)))[i % std::size_t(W)]);
    auto percentile = [&](double p) {
        const auto k = std::size_t(p * double(samples.size() - 1));
        std::nth_element(samples.begin(), samples.begin() + std::ptrdiff_t(k), samples.end());
        return double(samples[k]);
    };
    rep.baseLow = percentile(0.01);
    rep.baseHigh = percentile(0.99);
    const glsl::DurandCompression dc = glsl::durandCompression(
        float(rep.baseLow), float(rep.baseHigh), float(params.baseContrast), saturation);
    rep.compression = dc.cf;
    rep.saturation = dc.s;
    if (report) *report = rep;

    const float cf = dc.cf, s = dc.s;
    // ln Ld = cf (B - B99) + (l - B) + ln 2^EV.
    const float offset = float(std::log(double(exposure)) - double(cf) * (rep.baseHigh + anchor));
    const float floorL = float(rep.intensityFloor);
    produceRows(W, H, encoder, out, [&](int y, int x0, int count, float* rgb) {
        for (int i = 0; i < count; i += 256) { // whole rows without an encoder
            const int n = std::min(256, count - i);
            const float* src = scene.row(y) + std::size_t(x0 + i) * ch;
            const float* b = B.row(y) + x0 + i;
            if (ch == 3)
                mapRow<3>(src, b, n, floorL, cf, offset, s, rgb + 3 * i);
            else
                mapRow<4>(src, b, n, floorL, cf, offset, s, rgb + 3 * i);
        }
    });
}

Image durand(const Image& scene, const DurandParams& params, const LuminanceStats& stats,
             float exposure, float saturation, DurandReport* report) {
    DisplayOutput out;
    durand(scene, params, stats, exposure, saturation, report, nullptr, out);
    return std::move(out.display);
}

} // namespace chiaro
