#pragma once
// `chiaro info IMAGE`: size, format and luminance statistics of an image, as text or JSON.
#include "command.h"

#include <cstdint>

namespace chiaro::cli {

class InfoCommand final : public Command {
  public:
    explicit InfoCommand(CLI::App& app);
    bool selected() const override { return bool(*m_cmd); }
    int run(const Logger& log, bool quiet) const override;

  private:
    CLI::App* m_cmd;
    std::string m_path;
    bool m_json = false;
    std::uint64_t m_maxPixels = std::uint64_t(1) << 28;
};

} // namespace chiaro::cli
