// Sizes checked before allocating: the available memory is plausible, and a request past it
// is a one-line UsageError that says what it needs, what there is and what to change.
#include "chiaro/core/error.h"
#include "chiaro/core/large_buffer.h"
#include "chiaro/core/memory.h"

#include <cstdint>
#include <gtest/gtest.h>

using namespace chiaro;

TEST(Memory, RequestsPastTheAvailableMemoryAreRefusedInOneLine) {
    const double have = double(availableMemoryBytes());
    EXPECT_GT(have, double(1 << 26));
    EXPECT_NO_THROW(checkMemory(have / 4, "a small image", "n/a"));
    try {
        checkMemory(have * 4, "a 100000x100000 AO render", "render smaller (--size)");
        ADD_FAILURE() << "accepted";
    } catch (const UsageError& e) {
        const std::string m = e.what();
        EXPECT_EQ(m.rfind("a 100000x100000 AO render needs ", 0), 0u) << m;
        EXPECT_NE(m.find("GiB of memory available; render smaller (--size)"), std::string::npos);
        EXPECT_EQ(m.find('\n'), std::string::npos);
    }
}

TEST(LargeBuffer, FramesAreHugePageAlignedAndSmallBuffersPlain) {
    const std::size_t frame = std::size_t(3840) * 2160 * 3; // a 4K float RGB frame
    LargeBuffer<float> big = allocateLarge<float>(frame);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(big.get()) % (std::size_t(2) << 20), 0u);
    big[0] = 1.0f;
    big[frame - 1] = 2.0f; // the whole size is usable
    EXPECT_EQ(big[frame - 1], 2.0f);
    LargeBuffer<std::uint8_t> small = allocateLarge<std::uint8_t>(100);
    small[99] = 7;
    EXPECT_EQ(small[99], 7);
    LargeBuffer<std::uint16_t> none = allocateLarge<std::uint16_t>(0);
    EXPECT_NE(none.get(), nullptr);
}

TEST(LargeBuffer, SizesThatWouldWrapAreRefused) {
    // The block's size adds the alignment slack and the header: near SIZE_MAX that sum
    // wraps to a few bytes, which malloc grants.
    EXPECT_THROW(allocateLargeBytes(SIZE_MAX - (std::size_t(3) << 20)), std::bad_alloc);
    EXPECT_THROW(allocateLargeBytes(SIZE_MAX), std::bad_alloc);
}
