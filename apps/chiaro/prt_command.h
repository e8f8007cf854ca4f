#pragma once
// `chiaro prt bake` and `chiaro prt render`: precomputed radiance transfer from the command
// line (chiaro/ao/prt.h bakes, chiaro/render/prt_render.h draws).
#include "command.h"

#include <CLI/CLI.hpp>
#include <memory>

namespace chiaro::cli {

class PrtCommand final : public Command {
  public:
    /// Adds the `prt` subcommand (with `bake`, `render` and `eval`) to `app`.
    explicit PrtCommand(CLI::App& app);
    ~PrtCommand();
    bool selected() const override;
    int run(const Logger& log, bool quiet) const override;

    struct Options; ///< defined in prt_command.cpp

  private:
    void addEval();
    std::unique_ptr<Options> m;
};

} // namespace chiaro::cli
