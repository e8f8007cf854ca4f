#pragma once
// `chiaro ao bake` and `chiaro ao render`: ray-traced ambient occlusion from the command line.
#include "command.h"

#include <CLI/CLI.hpp>
#include <memory>

namespace chiaro::cli {

class AoCommand final : public Command {
  public:
    /// Adds the `ao` subcommand (with `bake` and `render`) to `app`.
    explicit AoCommand(CLI::App& app);
    ~AoCommand();
    bool selected() const override;
    int run(const Logger& log, bool quiet) const override;
    std::string option(const std::string& parameter) const override;

    struct Options; ///< defined in ao_command.cpp

  private:
    std::unique_ptr<Options> m;
};

} // namespace chiaro::cli
