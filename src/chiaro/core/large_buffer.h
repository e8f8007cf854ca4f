#pragma once
// Buffers for frames: uninitialised arrays that ask the kernel for transparent huge pages
// when they are large. Why: first touch of a fresh 4 KiB page costs about 10 µs on the dev
// VM (DESIGN.md), so a new 100 MB float frame spends 70–140 ms in page faults before any
// work; backed by 2 MiB pages (Linux's THP in its default `madvise` mode) the same first
// touch takes 11–12 ms. Small buffers are plain allocations. Each buffer keeps the
// allocator's pointer in the 16 bytes below it, so free them with freeLargeBytes (the
// deleter of LargeBuffer).
#include <cstddef>
#include <cstdlib>
#include <memory>
#include <new>
#include <utility>

namespace chiaro {

/// Frees what allocateLargeBytes returned (nullptr is allowed).
void freeLargeBytes(void* p) noexcept;

struct LargeBufferFree {
    void operator()(void* p) const noexcept { freeLargeBytes(p); }
};

/// An owned, uninitialised array of T from allocateLarge().
template <class T>
using LargeBuffer = std::unique_ptr<T[], LargeBufferFree>;

/// At least `bytes` bytes; 2 MiB-aligned with MADV_HUGEPAGE from 4 MiB up. Throws
/// std::bad_alloc.
void* allocateLargeBytes(std::size_t bytes);

/// `count` uninitialised elements of a trivial type T.
template <class T>
LargeBuffer<T> allocateLarge(std::size_t count) {
    return LargeBuffer<T>(static_cast<T*>(allocateLargeBytes(count * sizeof(T))));
}

/// A std::allocator for big vectors of trivial samples (a volume's): the memory of
/// allocateLargeBytes (huge pages from 4 MiB), and elements default-initialised, so that
/// resize(n) leaves them for their writer instead of zeroing them first.
template <class T>
struct LargeAllocator {
    using value_type = T;
    LargeAllocator() = default;
    template <class U>
    LargeAllocator(const LargeAllocator<U>&) noexcept {}
    T* allocate(std::size_t n) { return static_cast<T*>(allocateLargeBytes(n * sizeof(T))); }
    void deallocate(T* p, std::size_t) noexcept { freeLargeBytes(p); }
    template <class U>
    void construct(U* p) noexcept {
        ::new (static_cast<void*>(p)) U; // default-initialised: no zeroing
    }
    template <class U, class... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
    template <class U>
    bool operator==(const LargeAllocator<U>&) const noexcept {
        return true;
    }
};

} // namespace chiaro
