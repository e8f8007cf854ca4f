#pragma once
// Many files through one process: `chiaro tonemap IN... -o DIR/`, `chiaro ao bake MESH... -o
// DIR/`. Each item goes through three stages, load → process → write; the next item's load
// runs on a second thread while this one is processed or written, so reading a file hides
// behind the work (a 4K PNG takes ≈ 1.8 s to compress and ≈ 0.1 s to read as EXR).
//
// Memory is bounded: at most two items are in flight. With `Overlap::Write` (images: the
// decoded frame is the largest buffer) the next load starts only once `process` has
// consumed this item's input, so the peak is the larger of a single item's processing and
// its write plus the next input, whatever the batch's length; with `Overlap::Process`
// (meshes: the bake is long and the mesh small) it starts as soon as this item's load is
// done.
//
// A failing item (any exception from its load, process or write) is reported through
// `onFailure` and recorded, and the batch goes on with the next; the caller decides the exit
// code from the report. The items are processed in order, so results never depend on timing.
#include <chrono>
#include <cstddef>
#include <exception>
#include <functional>
#include <future>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace chiaro {

struct BatchFailure {
    std::size_t index = 0; ///< the item's index in [0, count)
    std::string message;   ///< the exception's message, as onFailure gave it
};

struct BatchReport {
    std::size_t count = 0; ///< items asked for
    std::size_t done = 0;  ///< items written
    std::vector<BatchFailure> failures;
    double seconds = 0; ///< wall time of the whole batch
};

enum class BatchOverlap {
    Write,  ///< the next load overlaps this item's write (after process consumed its input)
    Process ///< the next load overlaps this item's process and write
};

struct BatchHooks {
    /// The one-line message for a failed item; default: the exception's what().
    std::function<std::string(std::size_t index, std::exception_ptr)> describe;
    /// Called once per failed item, in order (e.g. to print its line at once).
    std::function<void(const BatchFailure&)> onFailure;
    /// Called after every item, done or failed (e.g. a progress bar).
    std::function<void(std::size_t index, bool ok)> onItem;
};

/// The message of an exception: its what(), or "unknown error".
std::string exceptionMessage(std::exception_ptr e);

/// Runs `write(i, process(i, load(i)))` for i in [0, count), in order, loading item i + 1
/// on a second thread as `overlap` says. `load` runs on that thread: it must not touch what
/// `process` and `write` use without its own synchronisation.
template <class Load, class Process, class Write>
BatchReport runBatch(std::size_t count, Load&& load, Process&& process, Write&& write,
                     BatchOverlap overlap = BatchOverlap::Write, const BatchHooks& hooks = {}) {
    using Loaded = std::invoke_result_t<Load&, std::size_t>;
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    BatchReport report;
    report.count = count;
    auto launch = [&](std::size_t i) {
        return i < count ? std::async(std::launch::async, [&load, i] { return load(i); })
                         : std::future<Loaded>();
    };
    auto fail = [&](std::size_t i, std::exception_ptr e) {
        BatchFailure f{i, hooks.describe ? hooks.describe(i, e) : exceptionMessage(e)};
        if (hooks.onFailure) hooks.onFailure(f);
        report.failures.push_back(std::move(f));
    };
    std::future<Loaded> next = launch(0);
    for (std::size_t i = 0; i < count; ++i) {
        bool launched = false;
        auto launchNext = [&] {
            if (!launched) next = launch(i + 1);
            launched = true;
        };
        bool ok = false;
        try {
            std::optional<Loaded> item;
            try {
                item.emplace(next.get());
            } catch (...) {
                launchNext();
                throw;
            }
            if (overlap == BatchOverlap::Process) launchNext();
            auto result = process(i, std::move(*item));
            item.reset(); // this item's input is freed before the next one is read
            launchNext();
            write(i, std::move(result));
            ok = true;
        } catch (...) {
            launchNext();
            fail(i, std::current_exception());
        }
        if (ok) ++report.done;
        if (hooks.onItem) hooks.onItem(i, ok);
    }
    report.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return report;
}

} // namespace chiaro
