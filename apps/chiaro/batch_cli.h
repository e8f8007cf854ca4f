#pragma once
// What the CLI's batches (`tonemap IN... -o DIR/`, `ao bake MESH... -o DIR/`) share around
// chiaro/core/batch.h: naming and checking the outputs before any work, the one-line message
// of a failed item, and the final error that lists the failures.
#include "chiaro/core/batch.h"

#include <exception>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace chiaro::cli {

struct BatchItem {
    std::string input;
    std::filesystem::path output; ///< DIR/<stem><suffix>.<format>
};

struct BatchPlan {
    std::vector<BatchItem> items;     ///< to do
    std::vector<std::string> skipped; ///< inputs whose output exists (--skip-existing)
};

/// Every input's output `dir/<stem(input)><suffix>.<format>`. UsageError when two inputs
/// would write one output. With `skipExisting`, inputs whose output exists are skipped.
BatchPlan planBatch(const std::vector<std::string>& inputs, const std::filesystem::path& dir,
                    const std::string& suffix, const std::string& format, bool skipExisting,
                    const std::function<std::string(const std::string&)>& stemOf);

/// A failed item's line: an IoError as it is (it names its file), a ParameterError with the
/// option the user typed (`option(parameter)`), anything else after the input's name.
std::string batchFailureMessage(const std::string& input, std::exception_ptr e,
                                const std::function<std::string(const std::string&)>& option);

/// Throws Error("N of M <what> failed: a, b …") when the batch had failures.
void throwIfBatchFailed(const BatchReport& report, const std::vector<BatchItem>& items,
                        std::size_t total, const std::string& what);

} // namespace chiaro::cli
