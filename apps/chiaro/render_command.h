#pragma once
// `chiaro render`: the GPU renderer from the command line (headless EGL).
#include "command.h"

#include <CLI/CLI.hpp>
#include <memory>

namespace chiaro::cli {

class RenderCommand final : public Command {
  public:
    explicit RenderCommand(CLI::App& app);
    ~RenderCommand();
    bool selected() const override;
    int run(const Logger& log, bool quiet) const override;
    std::string option(const std::string& parameter) const override;
    struct Options; ///< defined in render_command.cpp

  private:
    std::unique_ptr<Options> m;
};

} // namespace chiaro::cli
