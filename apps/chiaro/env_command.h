#pragma once
// `chiaro env IN -o DIR`: an environment map's image-based-lighting data on the CPU — the
// cube (as a cross), the exact irradiance map, the GGX-prefiltered levels, the DFG table, a
// preview sheet and, with --irradiance-json, the irradiance at ±Y (exact and SH9) with the
// nine coefficients. `chiaro env sky …`: Preetham's sky as an equirect in cd/m².
#include "command.h"

#include <memory>

namespace chiaro::cli {

class EnvCommand final : public Command {
  public:
    explicit EnvCommand(CLI::App& app);
    ~EnvCommand() override;
    bool selected() const override;
    int run(const Logger& log, bool quiet) const override;
    std::string option(const std::string& parameter) const override;

  private:
    struct Options;
    std::unique_ptr<Options> m;
    int runSky(const Logger& log) const;
};

} // namespace chiaro::cli
