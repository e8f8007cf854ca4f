#pragma once
// `chiaro ao eval`: the screen-space AO methods against ray-traced ground truth.
#include "command.h"

#include <CLI/CLI.hpp>
#include <memory>

namespace chiaro::cli {

class AoEvalCommand final : public Command {
  public:
    /// Adds `eval` under the `ao` subcommand.
    explicit AoEvalCommand(CLI::App& ao);
    ~AoEvalCommand();
    bool selected() const override;
    int run(const Logger& log, bool quiet) const override;
    std::string option(const std::string& parameter) const override;

    struct Options;

  private:
    std::unique_ptr<Options> m;
};

} // namespace chiaro::cli
