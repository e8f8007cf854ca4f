#pragma once
// Parallel loops over image rows (oneTBB). Work is split into fixed row blocks so that
// any per-block partial result (a sum, a histogram) is the same whatever the thread
// count: combine partials in block order to stay deterministic.
#include <algorithm>
#include <cstddef>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <vector>

namespace chiaro {

/// Calls f(y0, y1) on disjoint row ranges [y0, y1) covering [0, height), in parallel.
template <class F>
void parallelRows(int height, F&& f, int grain = 8) {
    tbb::parallel_for(tbb::blocked_range<int>(0, height, std::max(1, grain)),
                      [&](const tbb::blocked_range<int>& r) { f(r.begin(), r.end()); });
}

/// Calls f(i) for i in [0, n) in parallel.
template <class F>
void parallelFor(std::size_t n, F&& f) {
    tbb::parallel_for(std::size_t(0), n, [&](std::size_t i) { f(i); });
}

/// Rows per deterministic block.
inline constexpr int kRowsPerBlock = 16;

/// Deterministic parallel reduction over rows: `blockFn(y0, y1)` returns a partial of
/// type T for a fixed block of rows; the partials are combined left to right with
/// `combine`, so the result does not depend on scheduling.
template <class T, class BlockFn, class Combine>
T deterministicReduceRows(int height, T identity, BlockFn&& blockFn, Combine&& combine) {
    const int blocks = (height + kRowsPerBlock - 1) / kRowsPerBlock;
    std::vector<T> partials(std::size_t(blocks), identity);
    tbb::parallel_for(0, blocks, [&](int b) {
        const int y0 = b * kRowsPerBlock;
        partials[std::size_t(b)] = blockFn(y0, std::min(height, y0 + kRowsPerBlock));
    });
    T result = identity;
    for (auto& p : partials) result = combine(result, p);
    return result;
}

} // namespace chiaro
