// Sizes checked before allocating: the available memory is plausible, and a request past it
// is a one-line UsageError that says what it needs, what there is and what to change.
#include "chiaro/core/error.h"
#include "chiaro/core/memory.h"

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
