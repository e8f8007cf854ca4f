#pragma once
// `chiaro volume info` and `chiaro volume iso`: scan and simulation volumes from the command
// line (chiaro/volume/: the readers, the statistics, Flying Edges).
#include "command.h"

#include <CLI/CLI.hpp>
#include <memory>

namespace chiaro::cli {

class VolumeCommand final : public Command {
  public:
    /// Adds the `volume` subcommand (with `info` and `iso`) to `app`.
    explicit VolumeCommand(CLI::App& app);
    ~VolumeCommand();
    bool selected() const override;
    int run(const Logger& log, bool quiet) const override;

    struct Options; ///< defined in volume_command.cpp

  private:
    void addSplat();
    std::unique_ptr<Options> m;
};

} // namespace chiaro::cli
