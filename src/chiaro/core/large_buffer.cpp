#include "chiaro/core/large_buffer.h"

#include <new>
#include <sys/mman.h>

namespace chiaro {

void* allocateLargeBytes(std::size_t bytes) {
    constexpr std::size_t kHuge = std::size_t(2) << 20, kThreshold = std::size_t(4) << 20;
    if (bytes == 0) bytes = 1;
    void* p = nullptr;
    if (bytes >= kThreshold) {
        const std::size_t rounded = (bytes + kHuge - 1) / kHuge * kHuge;
        p = std::aligned_alloc(kHuge, rounded);
        // A hint: where the kernel has no huge pages to give, the pages are ordinary ones.
        if (p) madvise(p, rounded, MADV_HUGEPAGE);
    } else {
        p = std::malloc(bytes);
    }
    if (!p) throw std::bad_alloc();
    return p;
}

} // namespace chiaro
