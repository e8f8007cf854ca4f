#pragma once
// `chiaro ao animate`: disk AO of a deforming mesh, recomputed every frame (elements, tree,
// passes), drawn per frame, with each frame's timings.
#include "command.h"

#include <CLI/CLI.hpp>
#include <memory>

namespace chiaro::cli {

class AoAnimateCommand final : public Command {
  public:
    /// Adds `animate` under the `ao` subcommand.
    explicit AoAnimateCommand(CLI::App& ao);
    ~AoAnimateCommand();
    bool selected() const override;
    int run(const Logger& log, bool quiet) const override;

    struct Options;

  private:
    std::unique_ptr<Options> m;
};

} // namespace chiaro::cli
