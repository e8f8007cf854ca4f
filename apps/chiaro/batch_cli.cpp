#include "batch_cli.h"

#include "chiaro/core/error.h"

#include <fmt/format.h>
#include <map>

namespace chiaro::cli {

namespace fs = std::filesystem;

BatchPlan planBatch(const std::vector<std::string>& inputs, const fs::path& dir,
                    const std::string& suffix, const std::string& format, bool skipExisting,
                    const std::function<std::string(const std::string&)>& stemOf) {
    BatchPlan plan;
    std::map<fs::path, std::string> byOutput;
    for (const std::string& in : inputs) {
        const fs::path out = dir / (stemOf(in) + suffix + "." + format);
        if (auto [at, fresh] = byOutput.emplace(out.lexically_normal(), in); !fresh)
            throw UsageError(fmt::format("{} and {} would both write {} (add --suffix, or batch "
                                         "them separately)",
                                         at->second, in, out.string()));
        std::error_code ec;
        if (skipExisting && fs::exists(out, ec))
            plan.skipped.push_back(in);
        else
            plan.items.push_back({in, out});
    }
    return plan;
}

std::string batchFailureMessage(const std::string& input, std::exception_ptr e,
                                const std::function<std::string(const std::string&)>& option) {
    try {
        std::rethrow_exception(e);
    } catch (const IoError& x) {
        return x.what(); // names the file: the input, or the output it could not write
    } catch (const ParameterError& x) {
        return fmt::format("{}: {} {}", input, option(x.parameter()), x.problem());
    } catch (const std::exception& x) {
        return fmt::format("{}: {}", input, x.what());
    } catch (...) {
        return fmt::format("{}: unknown error", input);
    }
}

void throwIfBatchFailed(const BatchReport& report, const std::vector<BatchItem>& items,
                        std::size_t total, const std::string& what) {
    if (report.failures.empty()) return;
    std::string names;
    for (const BatchFailure& f : report.failures)
        names += (names.empty() ? "" : ", ") + items[f.index].input;
    throw Error(fmt::format("{} of {} {} failed: {}", report.failures.size(), total, what, names));
}

} // namespace chiaro::cli
