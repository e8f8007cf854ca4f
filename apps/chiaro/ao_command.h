#pragma once
// `chiaro ao bake` and `chiaro ao render`: ray-traced ambient occlusion from the command line.
#include "chiaro/core/log.h"

#include <CLI/CLI.hpp>
#include <memory>

namespace chiaro::cli {

class AoCommand {
  public:
    /// Adds the `ao` subcommand (with `bake` and `render`) to `app`.
    explicit AoCommand(CLI::App& app);
    ~AoCommand();
    /// True when the user asked for `ao`.
    bool selected() const;
    /// Runs it; throws chiaro::Error on failure. Returns the exit code.
    int run(const Logger& log, bool quiet) const;

    struct Options; ///< defined in ao_command.cpp

  private:
    std::unique_ptr<Options> m;
};

} // namespace chiaro::cli
