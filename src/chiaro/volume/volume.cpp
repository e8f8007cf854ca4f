#include "chiaro/volume/volume.h"

#include "chiaro/core/parallel.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

namespace chiaro {

std::size_t voxelBytes(VoxelType t) {
    switch (t) {
    case VoxelType::Int8:
    case VoxelType::UInt8:
        return 1;
    case VoxelType::Int16:
    case VoxelType::UInt16:
        return 2;
    case VoxelType::Int32:
    case VoxelType::UInt32:
    case VoxelType::Float32:
        return 4;
    case VoxelType::Int64:
    case VoxelType::UInt64:
    case VoxelType::Float64:
        return 8;
    }
    return 4;
}

std::string_view voxelTypeName(VoxelType t) {
    switch (t) {
    case VoxelType::Int8:
        return "int8";
    case VoxelType::UInt8:
        return "uint8";
    case VoxelType::Int16:
        return "int16";
    case VoxelType::UInt16:
        return "uint16";
    case VoxelType::Int32:
        return "int32";
    case VoxelType::UInt32:
        return "uint32";
    case VoxelType::Int64:
        return "int64";
    case VoxelType::UInt64:
        return "uint64";
    case VoxelType::Float32:
        return "float";
    case VoxelType::Float64:
        return "double";
    }
    return "float";
}

glm::dvec3 VoxelToWorld::spacing() const {
    return {glm::length(axes[0]), glm::length(axes[1]), glm::length(axes[2])};
}

Bounds volumeBounds(const Volume& v, double scale) {
    Bounds b;
    for (int c = 0; c < 8; ++c) {
        const glm::dvec3 index((c & 1) * (v.size.x - 1), ((c >> 1) & 1) * (v.size.y - 1),
                               (c >> 2) * (v.size.z - 1));
        const glm::vec3 p(v.toWorld.apply(index) * scale);
        b.lo = glm::min(b.lo, p);
        b.hi = glm::max(b.hi, p);
    }
    return b;
}

namespace {

struct Partial {
    float lo = std::numeric_limits<float>::max(), hi = -std::numeric_limits<float>::max();
    double sum = 0;
    std::size_t finite = 0, nonFinite = 0;
};

constexpr std::size_t kBlock = 1 << 16;
constexpr int kBins = 65536;

} // namespace

VolumeStats volumeStats(const Volume& v) {
    const std::size_t n = v.values.size();
    const std::size_t blocks = (n + kBlock - 1) / kBlock;
    std::vector<Partial> parts(blocks);
    parallelFor(blocks, [&](std::size_t b) {
        Partial p;
        const std::size_t e = std::min(n, (b + 1) * kBlock);
        for (std::size_t i = b * kBlock; i < e; ++i) {
            const float x = v.values[i];
            if (!std::isfinite(x)) {
                ++p.nonFinite;
                continue;
            }
            p.lo = std::min(p.lo, x);
            p.hi = std::max(p.hi, x);
            p.sum += x;
            ++p.finite;
        }
        parts[b] = p;
    });
    Partial all;
    for (const Partial& p : parts) { // in block order: the same sum on any thread count
        all.lo = std::min(all.lo, p.lo);
        all.hi = std::max(all.hi, p.hi);
        all.sum += p.sum;
        all.finite += p.finite;
        all.nonFinite += p.nonFinite;
    }
    VolumeStats s;
    s.nonFinite = all.nonFinite;
    if (all.finite == 0) return s;
    s.min = all.lo;
    s.max = all.hi;
    s.mean = all.sum / double(all.finite);
    // The percentiles from a histogram over [min, max].
    const double range = double(s.max) - double(s.min);
    const double scale = range > 0 ? kBins / range : 0.0;
    const std::size_t groups = std::min<std::size_t>(blocks, 16);
    std::vector<std::vector<std::uint64_t>> hist(groups, std::vector<std::uint64_t>(kBins, 0));
    parallelFor(groups, [&](std::size_t g) {
        auto& h = hist[g];
        const std::size_t b0 = blocks * g / groups, b1 = blocks * (g + 1) / groups;
        for (std::size_t i = b0 * kBlock, e = std::min(n, b1 * kBlock); i < e; ++i) {
            const float x = v.values[i];
            if (!std::isfinite(x)) continue;
            const int bin = std::min(kBins - 1, int((double(x) - s.min) * scale));
            ++h[std::size_t(bin)];
        }
    });
    std::vector<std::uint64_t> total(kBins, 0);
    for (const auto& h : hist)
        for (int b = 0; b < kBins; ++b) total[std::size_t(b)] += h[std::size_t(b)];
    // Each percentile's sample: the bin holding its rank, then the exact order statistic
    // among that bin's samples (a second pass gathers them).
    struct Target {
        double p;
        std::size_t rank; ///< within the bin
        int bin;
    };
    std::vector<Target> targets;
    for (const double p : {1.0, 5.0, 25.0, 50.0, 75.0, 95.0, 99.0}) {
        const auto rank = std::size_t(std::llround(p / 100.0 * double(all.finite - 1)));
        std::size_t below = 0;
        int bin = 0;
        while (bin < kBins - 1 && below + total[std::size_t(bin)] <= rank)
            below += total[std::size_t(bin++)];
        targets.push_back({p, rank - below, bin});
    }
    std::vector<int> slot(kBins, -1);
    std::vector<std::vector<float>> inBin;
    for (const Target& t : targets)
        if (slot[std::size_t(t.bin)] < 0) {
            slot[std::size_t(t.bin)] = int(inBin.size());
            inBin.emplace_back();
            inBin.back().reserve(total[std::size_t(t.bin)]);
        }
    for (std::size_t i = 0; i < n; ++i) {
        const float x = v.values[i];
        if (!std::isfinite(x)) continue;
        const int bin = std::min(kBins - 1, int((double(x) - s.min) * scale));
        if (const int k = slot[std::size_t(bin)]; k >= 0) inBin[std::size_t(k)].push_back(x);
    }
    for (const Target& t : targets) {
        auto& values = inBin[std::size_t(slot[std::size_t(t.bin)])];
        const std::size_t r = std::min(t.rank, values.size() - 1);
        std::nth_element(values.begin(), values.begin() + std::ptrdiff_t(r), values.end());
        s.percentiles.push_back({t.p, values[r]});
    }
    return s;
}

} // namespace chiaro
