#pragma once
// `chiaro ao eval`: the screen-space AO methods against ray-traced ground truth.
#include "chiaro/core/log.h"

#include <CLI/CLI.hpp>
#include <memory>

namespace chiaro::cli {

class AoEvalCommand {
  public:
    /// Adds `eval` under the `ao` subcommand.
    explicit AoEvalCommand(CLI::App& ao);
    ~AoEvalCommand();
    bool selected() const;
    int run(const Logger& log, bool quiet) const;

    struct Options;

  private:
    std::unique_ptr<Options> m;
};

} // namespace chiaro::cli
