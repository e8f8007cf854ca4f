#pragma once
// `chiaro view`: the interactive viewer (apps/viewer) with render's scene and options.
#include "command.h"

#include <CLI/CLI.hpp>
#include <memory>

namespace chiaro::cli {

class ViewCommand final : public Command {
  public:
    explicit ViewCommand(CLI::App& app);
    ~ViewCommand();
    bool selected() const override;
    int run(const Logger& log, bool quiet) const override;
    std::string option(const std::string& parameter) const override;
    struct Options; ///< defined in view_command.cpp

  private:
    std::unique_ptr<Options> m;
};

} // namespace chiaro::cli
