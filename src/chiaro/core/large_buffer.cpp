#include "chiaro/core/large_buffer.h"

#include <cstdint>
#include <new>
#include <sys/mman.h>

namespace chiaro {

namespace {
// Every buffer keeps malloc's own pointer just below the one it hands out.
constexpr std::size_t kHeader = 16;
} // namespace

void* allocateLargeBytes(std::size_t bytes) {
    constexpr std::size_t kHuge = std::size_t(2) << 20, kThreshold = std::size_t(4) << 20;
    if (bytes == 0) bytes = 1;
    // Large buffers are aligned by hand inside one malloc block with room for the
    // alignment, not by aligned_alloc: glibc's memalign frees the slack before the aligned
    // block, small allocations then settle there, and a frame freed next to them no longer
    // merges into one free block; each new frame then grew the heap and met fresh pages
    // (a benchmark's heap grew by one 26 MB frame per Ward --human frame).
    if (bytes > SIZE_MAX - 2 * kHuge - kHeader) throw std::bad_alloc(); // the sums below wrap
    const bool large = bytes >= kThreshold;
    const std::size_t rounded = large ? (bytes + kHuge - 1) / kHuge * kHuge : bytes;
    void* raw = std::malloc(rounded + kHeader + (large ? kHuge : 0));
    if (!raw) throw std::bad_alloc();
    auto p = reinterpret_cast<std::uintptr_t>(raw) + kHeader;
    if (large) {
        p = (p + kHuge - 1) / kHuge * kHuge;
        // A hint: where the kernel has no huge pages to give, the pages are ordinary ones.
        madvise(reinterpret_cast<void*>(p), rounded, MADV_HUGEPAGE);
    }
    reinterpret_cast<void**>(p)[-1] = raw;
    return reinterpret_cast<void*>(p);
}

void freeLargeBytes(void* p) noexcept {
    if (p) std::free(static_cast<void**>(p)[-1]);
}

} // namespace chiaro
