#include "chiaro/tonemap/segmented.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/fast_math.h"
#include "chiaro/core/parallel.h"
#include "chiaro/core/target_clones.h"
#include "chiaro/tonemap/sequence.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <tbb/enumerable_thread_specific.h>
#include <vector>

namespace chiaro {

void SegmentedParams::validate() const {
    if (layers < 1 || layers > 64)
        throw ParameterError("layers", fmt::format("must be within [1, 64] (got {})", layers));
    if (!(localWeight >= 0 && localWeight <= 1))
        throw ParameterError("local weight",
                             fmt::format("must be within [0, 1] (got {})", localWeight));
    if (!(minRegion >= 0 && minRegion <= 0.5))
        throw ParameterError("min region",
                             fmt::format("must be within [0, 0.5] (got {})", minRegion));
    if (analysisSize < 16 || analysisSize > 16384)
        throw ParameterError("analysis size",
                             fmt::format("must be within [16, 16384] (got {})", analysisSize));
    if (!(rangeSigma > 0 && std::isfinite(rangeSigma)))
        throw ParameterError("range sigma", fmt::format("must be positive (got {})", rangeSigma));
    validateKey(key);
}

namespace {

constexpr double kBinMin = 0.5, kBinMax = 2.0; // log10 units, the first and last layer's bins
constexpr int kAssimilationRounds = 8;
constexpr float kLog10E = 0.43429448190f, kLog2Of10 = 3.32192809489f;

/// dst = log10(max(luminance, floorL)) of a row (fastLog: about 2e-7 absolute).
CHIARO_AVX2_CLONES void logLuminanceRow(const float* src, int width, int ch, float floorL,
                                        float* dst) {
    for (int x = 0; x < width; ++x) dst[x] = luminanceOf(src + std::size_t(x) * ch);
    for (int x = 0; x < width; ++x) dst[x] = fastLog(std::max(dst[x], floorL)) * kLog10E;
}

/// The curve's factor per pixel, x / Lw = a 2^EV / La = ak 10^-(c A + g).
CHIARO_AVX2_CLONES void inverseAdaptationRow(const float* A, int n, float c, float g, float ak,
                                             float* dst) {
    for (int i = 0; i < n; ++i) dst[i] = ak * fastExp2(-(c * A[i] + g) * kLog2Of10);
}

/// Union-find whose roots are the smallest index of their set, so that the labelling does
/// not depend on the order of the unions. Works in a caller's buffer (reused per layer).
struct DisjointSets {
    std::vector<std::int32_t>& parent;
    DisjointSets(std::vector<std::int32_t>& buffer, std::size_t n) : parent(buffer) {
        parent.resize(n);
        for (std::size_t i = 0; i < n; ++i) parent[i] = std::int32_t(i);
    }
    std::int32_t find(std::int32_t i) {
        while (parent[std::size_t(i)] != i) {
            parent[std::size_t(i)] = parent[std::size_t(parent[std::size_t(i)])]; // halving
            i = parent[std::size_t(i)];
        }
        return i;
    }
    bool unite(std::int32_t a, std::int32_t b) {
        a = find(a), b = find(b);
        if (a == b) return false;
        if (a < b)
            parent[std::size_t(b)] = a;
        else
            parent[std::size_t(a)] = b;
        return true;
    }
};

/// One layer's groups: a compact label per pixel, and per label its size and the sum of
/// its log luminance; with the scratch buffers of the segmentation, kept per thread.
struct Groups {
    std::vector<std::int32_t> label, parent, id, best;
    std::vector<std::int64_t> size, newSize;
    std::vector<double> sum, newSum, bestDiff;
    std::vector<float> means;
    double mean(std::int32_t k) const { return sum[std::size_t(k)] / double(size[std::size_t(k)]); }
    std::size_t count() const { return size.size(); }
};

/// Steps 2 and 3 of segmented.h for one layer: groups of one category, then small groups
/// assimilated into their most similar neighbour. Returns the group count before
/// assimilation; `g` holds the regions after it.
std::size_t segmentLayer(const std::vector<float>& logL, int w, int h, float logMin, float bin,
                         std::int64_t minArea, Groups& g) {
    const std::size_t n = logL.size();
    // The category of each pixel goes into `label` first.
    g.label.resize(n);
    const float invBin = 1.0f / bin;
    for (std::size_t i = 0; i < n; ++i)
        g.label[i] = std::int32_t((logL[i] - logMin) * invBin + 0.5f); // >= 0: rounds
    {
        DisjointSets sets(g.parent, n);
        for (int y = 0; y < h; ++y) {
            const std::size_t r = std::size_t(y) * std::size_t(w);
            for (int x = 1; x < w; ++x)
                if (g.label[r + x] == g.label[r + x - 1])
                    sets.unite(std::int32_t(r + x), std::int32_t(r + x - 1));
            if (y > 0)
                for (int x = 0; x < w; ++x)
                    if (g.label[r + x] == g.label[r + x - w])
                        sets.unite(std::int32_t(r + x), std::int32_t(r + x - w));
        }
        // Compact labels in scan order (a root is its set's first pixel).
        g.size.clear(), g.sum.clear();
        for (std::size_t i = 0; i < n; ++i) {
            const auto root = std::size_t(sets.find(std::int32_t(i)));
            std::int32_t k;
            if (root == i) {
                k = std::int32_t(g.size.size());
                g.size.push_back(0), g.sum.push_back(0.0);
            } else {
                k = g.label[root];
            }
            g.label[i] = k; // the root's label is final before any later pixel reads it
            ++g.size[std::size_t(k)];
            g.sum[std::size_t(k)] += double(logL[i]);
        }
    }
    const std::size_t groups = g.count();

    for (int round = 0; round < kAssimilationRounds; ++round) {
        const std::size_t k = g.count();
        bool anySmall = false;
        for (std::size_t j = 0; j < k; ++j) anySmall |= g.size[j] < minArea;
        if (!anySmall || k == 1) break;
        g.best.assign(k, -1);
        g.bestDiff.assign(k, std::numeric_limits<double>::infinity());
        // Each small group's closest neighbour in mean log luminance (ties: the lower label,
        // so the result does not depend on the scan order).
        auto consider = [&](std::int32_t a, std::int32_t b) {
            if (g.size[std::size_t(a)] >= minArea) return;
            const double d = std::fabs(g.mean(b) - g.mean(a));
            auto& bd = g.bestDiff[std::size_t(a)];
            auto& bb = g.best[std::size_t(a)];
            if (d < bd || (d == bd && b < bb)) bd = d, bb = b;
        };
        for (int y = 0; y < h; ++y) {
            const std::int32_t* row = g.label.data() + std::size_t(y) * std::size_t(w);
            for (int x = 0; x + 1 < w; ++x)
                if (row[x] != row[x + 1])
                    consider(row[x], row[x + 1]), consider(row[x + 1], row[x]);
            if (y + 1 < h)
                for (int x = 0; x < w; ++x)
                    if (row[x] != row[x + w])
                        consider(row[x], row[x + w]), consider(row[x + w], row[x]);
        }
        DisjointSets merge(g.parent, k);
        bool merged = false;
        for (std::size_t j = 0; j < k; ++j)
            if (g.best[j] >= 0) merged |= merge.unite(std::int32_t(j), g.best[j]);
        if (!merged) break;
        // New compact labels per group (roots are the smallest label of their set), then the
        // sizes and sums are added up per group and the pixels relabelled in one pass.
        g.id.assign(k, -1);
        g.newSize.clear(), g.newSum.clear();
        for (std::size_t j = 0; j < k; ++j) {
            const auto r = std::size_t(merge.find(std::int32_t(j)));
            if (g.id[r] < 0) {
                g.id[r] = std::int32_t(g.newSize.size());
                g.newSize.push_back(0), g.newSum.push_back(0.0);
            }
            g.id[j] = g.id[r];
            g.newSize[std::size_t(g.id[j])] += g.size[j];
            g.newSum[std::size_t(g.id[j])] += g.sum[j];
        }
        for (std::size_t i = 0; i < n; ++i) g.label[i] = g.id[std::size_t(g.label[i])];
        std::swap(g.size, g.newSize);
        std::swap(g.sum, g.newSum);
    }
    return groups;
}

} // namespace

Image segmentedAdaptation(const Image& scene, const SegmentedParams& params,
                          const LuminanceStats& stats, SegmentedReport* report) {
    params.validate();
    const int W = scene.width(), H = scene.height(), ch = scene.channels();
    const float floorL = stats.min > 0 ? float(stats.min) : 1.0f;
    const int f = std::max(1, (std::max(W, H) + params.analysisSize - 1) / params.analysisSize);
    const int w = (W + f - 1) / f, h = (H + f - 1) / f;
    const std::size_t n = std::size_t(w) * std::size_t(h);

    // The full-resolution log luminance, and its box average over f x f cells.
    Image logFull = Image::uninitialised(W, H, 1);
    parallelRows(H, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) logLuminanceRow(scene.row(y), W, ch, floorL, logFull.row(y));
    });
    std::vector<float> logL(n);
    parallelRows(h, [&](int y0, int y1) {
        for (int cy = y0; cy < y1; ++cy)
            for (int cx = 0; cx < w; ++cx) {
                double s = 0;
                int count = 0;
                for (int y = cy * f; y < std::min(H, cy * f + f); ++y)
                    for (int x = cx * f; x < std::min(W, cx * f + f); ++x)
                        s += double(logFull.row(y)[x]), ++count;
                logL[std::size_t(cy) * std::size_t(w) + std::size_t(cx)] = float(s / count);
            }
    });
    const float logMin = *std::min_element(logL.begin(), logL.end());
    const auto minArea = std::int64_t(std::floor(params.minRegion * double(n)));

    // Layers run in parallel in batches, each writing its adaptation into its own plane;
    // the planes are summed in layer order, so the result does not depend on which thread
    // ran which layer.
    const auto layers = std::size_t(params.layers);
    constexpr std::size_t kBatch = 4;
    std::vector<float> planes(std::min(layers, kBatch) * n);
    std::vector<std::size_t> groupCounts(layers), regionCounts(layers);
    tbb::enumerable_thread_specific<Groups> workspaces;
    std::vector<float> adapt(n, 0.0f);
    for (std::size_t first = 0; first < layers; first += kBatch) {
        const std::size_t count = std::min(kBatch, layers - first);
        parallelFor(count, [&](std::size_t j) {
            const std::size_t i = first + j;
            const double t = layers > 1 ? double(i) / double(layers - 1) : 0.0;
            const float bin = float(kBinMin + t * (kBinMax - kBinMin));
            Groups& g = workspaces.local();
            groupCounts[i] = segmentLayer(logL, w, h, logMin, bin, minArea, g);
            regionCounts[i] = g.count();
            g.means.resize(g.count());
            for (std::size_t k = 0; k < g.count(); ++k) g.means[k] = float(g.mean(std::int32_t(k)));
            float* plane = planes.data() + j * n;
            for (std::size_t p = 0; p < n; ++p) plane[p] = g.means[std::size_t(g.label[p])];
        });
        parallelFor((n + 4095) / 4096, [&](std::size_t b) {
            for (std::size_t p = b * 4096; p < std::min(n, b * 4096 + 4096); ++p)
                for (std::size_t j = 0; j < count; ++j) adapt[p] += planes[j * n + p];
        });
    }
    for (float& a : adapt) a /= float(layers);
    if (report) {
        report->analysisWidth = w, report->analysisHeight = h, report->factor = f;
        double g = 0, r = 0;
        for (std::size_t i = 0; i < layers; ++i)
            g += double(groupCounts[i]), r += double(regionCounts[i]);
        report->groupsPerLayer = g / double(layers);
        report->regionsPerLayer = r / double(layers);
    }

    // Back to full resolution (joint bilateral upsampling, see the header). Away from
    // luminance edges (the 3 x 3 cells around the nearest one span less than 2 sigma_r) the
    // range weights are all near 1 and A is interpolated bilinearly; at edges each pixel
    // weighs the 3 x 3 cells, a tent of radius 1.5 cells times the range weight (from a
    // table) relative to the closest cell.
    Image out = Image::uninitialised(W, H, 1);
    if (f == 1) {
        for (int y = 0; y < H; ++y)
            std::copy_n(adapt.data() + std::size_t(y) * std::size_t(w), W, out.row(y));
        return out;
    }
    const float edgeSpan = float(2.0 * params.rangeSigma);
    std::vector<std::uint8_t> edge(n);
    parallelRows(h, [&](int y0, int y1) {
        for (int cy = y0; cy < y1; ++cy)
            for (int cx = 0; cx < w; ++cx) {
                float lo = std::numeric_limits<float>::infinity(), hi = -lo;
                for (int sy = std::max(0, cy - 1); sy <= std::min(h - 1, cy + 1); ++sy)
                    for (int sx = std::max(0, cx - 1); sx <= std::min(w - 1, cx + 1); ++sx) {
                        const float v = logL[std::size_t(sy) * w + sx];
                        lo = std::min(lo, v), hi = std::max(hi, v);
                    }
                edge[std::size_t(cy) * w + cx] = hi - lo > edgeSpan;
            }
    });
    constexpr int kSteps = 64, kMaxT = 12; // exp(-t) for t in [0, 12), 64 steps per unit
    std::vector<float> rangeWeight(kSteps * kMaxT + 1);
    for (std::size_t i = 0; i < rangeWeight.size(); ++i)
        rangeWeight[i] = i + 1 < rangeWeight.size() ? float(std::exp(-double(i) / kSteps)) : 0.0f;
    const float inv2s2 = float(0.5 / (params.rangeSigma * params.rangeSigma));
    // Per column: the nearest cell, the bilinear pair and weight, the tent weights.
    struct Column {
        int nearest, x0, x1;
        float fx, tent[3];
    };
    auto place = [&](int i, int cells) {
        const float u = (float(i) + 0.5f) / float(f) - 0.5f;
        Column c{};
        c.nearest = std::clamp(int(u + 0.5f), 0, cells - 1);
        const float uc = std::clamp(u, 0.0f, float(cells - 1));
        c.x0 = int(uc), c.x1 = std::min(cells - 1, c.x0 + 1), c.fx = uc - float(c.x0);
        for (int d = -1; d <= 1; ++d) {
            const int sx = c.nearest + d;
            c.tent[d + 1] = sx < 0 || sx >= cells
                                ? 0.0f
                                : std::max(0.0f, 1.0f - std::fabs(float(sx) - u) / 1.5f);
        }
        return c;
    };
    std::vector<Column> columns(static_cast<std::size_t>(W));
    for (int x = 0; x < W; ++x) columns[std::size_t(x)] = place(x, w);
    parallelRows(H, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y) {
            const Column r = place(y, h); // the row's cells, the same way
            const float* l = logFull.row(y);
            float* dst = out.row(y);
            const float* a0 = adapt.data() + std::size_t(r.x0) * w;
            const float* a1 = adapt.data() + std::size_t(r.x1) * w;
            const std::uint8_t* edgeRow = edge.data() + std::size_t(r.nearest) * w;
            for (int x = 0; x < W; ++x) {
                const Column& c = columns[std::size_t(x)];
                if (!edgeRow[c.nearest]) {
                    const float top = a0[c.x0] + c.fx * (a0[c.x1] - a0[c.x0]);
                    const float bottom = a1[c.x0] + c.fx * (a1[c.x1] - a1[c.x0]);
                    dst[x] = top + r.fx * (bottom - top);
                    continue;
                }
                float ws[9], d2[9], d2min = std::numeric_limits<float>::infinity();
                std::size_t idx[9];
                for (int k = 0; k < 9; ++k) {
                    ws[k] = c.tent[k % 3] * r.tent[k / 3];
                    if (ws[k] <= 0) continue;
                    idx[k] =
                        std::size_t(r.nearest + k / 3 - 1) * w + std::size_t(c.nearest + k % 3 - 1);
                    const float d = l[x] - logL[idx[k]];
                    d2[k] = d * d;
                    d2min = std::min(d2min, d2[k]);
                }
                float sw = 0, sa = 0;
                for (int k = 0; k < 9; ++k) {
                    if (ws[k] <= 0) continue;
                    const float t = std::min((d2[k] - d2min) * inv2s2, float(kMaxT));
                    const float wk = ws[k] * rangeWeight[std::size_t(t * kSteps)];
                    sw += wk, sa += wk * adapt[idx[k]];
                }
                dst[x] = sa / sw;
            }
        }
    });
    return out;
}

void segmented(const Image& scene, const SegmentedParams& params, const LuminanceStats& stats,
               float exposure, float saturation, SegmentedReport* report,
               const DisplayEncoder* encoder, DisplayOutput& out, ToneMapSequence* sequence) {
    params.validate();
    ReinhardParams global;
    global.key = params.key;
    ReinhardResolved resolved = resolveReinhard(global, stats);
    if (sequence && sequence->adaptedLogAverage() > 0)
        resolved.logAverage = sequence->adaptedLogAverage();
    if (report) report->resolved = resolved;
    const int W = scene.width(), H = scene.height(), ch = scene.channels();
    if (stats.positive == 0) { // black in, black out (no log luminance to segment)
        produceRows(W, H, encoder, out,
                    [&](int, int, int count, float* rgb) { std::fill_n(rgb, 3 * count, 0.0f); });
        return;
    }
    Image A = segmentedAdaptation(scene, params, stats, report);
    if (sequence) sequence->adaptMap(A);
    const float c = float(params.localWeight);
    const float globalTerm = float((1.0 - params.localWeight) * std::log10(resolved.logAverage));
    const float ak = float(resolved.key) * exposure;
    produceRows(W, H, encoder, out, [&](int y, int x0, int count, float* rgb) {
        const float* src = scene.row(y) + std::size_t(x0) * ch;
        float factor[256]; // produceRows' spans are at most 256 pixels
        for (int i0 = 0; i0 < count; i0 += 256) {
            const int m = std::min(256, count - i0);
            inverseAdaptationRow(A.row(y) + x0 + i0, m, c, globalTerm, ak, factor);
            for (int i = 0; i < m; ++i) {
                const float* p = src + std::size_t(i0 + i) * ch;
                const float Lw = luminanceOf(p);
                const float xs = factor[i] * Lw;
                scaleColour(p, Lw, xs / (1.0f + xs), saturation, rgb + 3 * (i0 + i));
            }
        }
    });
}

Image segmented(const Image& scene, const SegmentedParams& params, const LuminanceStats& stats,
                float exposure, float saturation, SegmentedReport* report) {
    DisplayOutput out;
    segmented(scene, params, stats, exposure, saturation, report, nullptr, out);
    return std::move(out.display);
}

} // namespace chiaro
