#pragma once
// `chiaro render`: the GPU renderer from the command line (headless EGL).
#include "chiaro/core/log.h"

#include <CLI/CLI.hpp>
#include <memory>

namespace chiaro::cli {

class RenderCommand {
  public:
    explicit RenderCommand(CLI::App& app);
    ~RenderCommand();
    bool selected() const;
    int run(const Logger& log, bool quiet) const;
    struct Options; ///< defined in render_command.cpp

  private:
    std::unique_ptr<Options> m;
};

} // namespace chiaro::cli
