#include "chiaro/core/batch.h"

#include <atomic>
#include <gtest/gtest.h>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

using namespace chiaro;

namespace {

/// Counts the loaded items alive at once, the batch's memory.
struct Tracked {
    static inline std::atomic<int> alive{0}, peak{0};
    int value = 0;
    explicit Tracked(int v) : value(v) { note(++alive); }
    Tracked(Tracked&& o) noexcept : value(o.value) { note(++alive); }
    Tracked(const Tracked&) = delete;
    ~Tracked() { --alive; }
    static void note(int n) {
        int p = peak.load();
        while (n > p && !peak.compare_exchange_weak(p, n)) {
        }
    }
};

struct Events {
    std::mutex mutex;
    std::vector<std::string> log;
    void add(std::string s) {
        std::lock_guard lock(mutex);
        log.push_back(std::move(s));
    }
    std::size_t at(const std::string& s) const {
        for (std::size_t i = 0; i < log.size(); ++i)
            if (log[i] == s) return i;
        return log.size();
    }
};

} // namespace

TEST(Batch, EveryItemInOrderAndFailuresGoOn) {
    std::vector<int> written;
    std::vector<std::size_t> failed;
    BatchHooks hooks;
    hooks.onFailure = [&](const BatchFailure& f) { failed.push_back(f.index); };
    int items = 0;
    hooks.onItem = [&](std::size_t, bool) { ++items; };
    const BatchReport r = runBatch(
        7,
        [](std::size_t i) {
            if (i == 1) throw std::runtime_error("cannot read 1");
            return int(i) * 10;
        },
        [](std::size_t i, int v) {
            if (i == 3) throw std::runtime_error("cannot map 3");
            return v + 1;
        },
        [&](std::size_t i, int v) {
            if (i == 6) throw std::runtime_error("cannot write 6");
            written.push_back(v);
        },
        BatchOverlap::Write, hooks);
    EXPECT_EQ(r.count, 7u);
    EXPECT_EQ(r.done, 4u);
    EXPECT_EQ(written, (std::vector<int>{1, 21, 41, 51}));
    EXPECT_EQ(failed, (std::vector<std::size_t>{1, 3, 6}));
    ASSERT_EQ(r.failures.size(), 3u);
    EXPECT_EQ(r.failures[0].message, "cannot read 1");
    EXPECT_EQ(r.failures[1].message, "cannot map 3");
    EXPECT_EQ(r.failures[2].message, "cannot write 6");
    EXPECT_EQ(items, 7);
}

TEST(Batch, DescribeNamesTheFailure) {
    BatchHooks hooks;
    hooks.describe = [](std::size_t i, std::exception_ptr e) {
        return "item " + std::to_string(i) + ": " + exceptionMessage(e);
    };
    const BatchReport r = runBatch(
        2, [](std::size_t i) -> int { throw std::runtime_error("bad " + std::to_string(i)); },
        [](std::size_t, int v) { return v; }, [](std::size_t, int) {}, BatchOverlap::Write, hooks);
    ASSERT_EQ(r.failures.size(), 2u);
    EXPECT_EQ(r.failures[1].message, "item 1: bad 1");
    EXPECT_EQ(exceptionMessage(std::make_exception_ptr(42)), "unknown error");
}

TEST(Batch, WriteOverlapLoadsTheNextItemOnlyAfterThisOneIsConsumed) {
    Events ev;
    Tracked::alive = 0;
    Tracked::peak = 0;
    const BatchReport r = runBatch(
        5,
        [&](std::size_t i) {
            ev.add("load " + std::to_string(i));
            return Tracked(int(i));
        },
        [&](std::size_t i, Tracked t) {
            ev.add("process " + std::to_string(i));
            return t.value;
        },
        [&](std::size_t i, int) { ev.add("write " + std::to_string(i)); }, BatchOverlap::Write);
    EXPECT_EQ(r.done, 5u);
    for (int i = 0; i + 1 < 5; ++i)
        EXPECT_LT(ev.at("process " + std::to_string(i)), ev.at("load " + std::to_string(i + 1)));
    // One input in memory at a time (the moved-from copies live only within a stage).
    EXPECT_LE(Tracked::peak.load(), 3);
    EXPECT_EQ(Tracked::alive.load(), 0);
}

TEST(Batch, ProcessOverlapLoadsTheNextItemDuringThisOne) {
    std::atomic<bool> nextLoaded{false};
    std::atomic<int> overlapped{0};
    const BatchReport r = runBatch(
        4,
        [&](std::size_t i) {
            if (i > 0) nextLoaded = true;
            return int(i);
        },
        [&](std::size_t, int v) {
            // Wait (bounded) for the next item's load, which runs meanwhile.
            for (int k = 0; k < 2000 && !nextLoaded; ++k)
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
            if (nextLoaded.exchange(false)) ++overlapped;
            return v;
        },
        [](std::size_t, int) {}, BatchOverlap::Process);
    EXPECT_EQ(r.done, 4u);
    EXPECT_EQ(overlapped.load(), 3); // every item but the last had its successor loading
}

TEST(Batch, EmptyBatch) {
    const BatchReport r = runBatch(
        0, [](std::size_t) { return 0; }, [](std::size_t, int v) { return v; },
        [](std::size_t, int) {});
    EXPECT_EQ(r.count, 0u);
    EXPECT_EQ(r.done, 0u);
    EXPECT_TRUE(r.failures.empty());
}
