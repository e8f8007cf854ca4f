#pragma once
// `chiaro shadow eval`: the renderer's shadow mask of every light against ray-traced
// visibility.
#include "command.h"

#include <CLI/CLI.hpp>
#include <memory>

namespace chiaro::cli {

class ShadowCommand final : public Command {
  public:
    explicit ShadowCommand(CLI::App& app);
    ~ShadowCommand();
    bool selected() const override;
    int run(const Logger& log, bool quiet) const override;
    std::string option(const std::string& parameter) const override;

    struct Options;

  private:
    std::unique_ptr<Options> m;
};

} // namespace chiaro::cli
