#pragma once
// `chiaro flip REFERENCE TEST`: how different TEST looks from REFERENCE to a viewer flipping
// between them (NVIDIA's FLIP, chiaro/metrics/flip.h): LDR-FLIP for display images,
// HDR-FLIP for scene-referred ones; the mean, percentiles and a heat map.
#include "command.h"

#include <cstdint>
#include <optional>

namespace chiaro::cli {

class FlipCommand final : public Command {
  public:
    explicit FlipCommand(CLI::App& app);
    bool selected() const override { return bool(*m_cmd); }
    int run(const Logger& log, bool quiet) const override;

  private:
    CLI::App* m_cmd;
    std::string m_reference, m_test, m_map, m_json;
    double m_ppd = 0;
    std::optional<double> m_start, m_stop;
    std::optional<int> m_exposures;
    bool m_force = false;
    std::uint64_t m_maxPixels = std::uint64_t(1) << 28;
};

} // namespace chiaro::cli
