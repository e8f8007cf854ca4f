#pragma once
// `chiaro tonemap IN OUT`: one operator applied to an HDR image, written display-encoded
// (8/16-bit) or linear (float), with optional statistics JSON and tone-curve CSV. With a
// frame number in both names (`f_%04d.exr f_%04d.png`), a sequence: every frame in order,
// the eye's adaptation carried from one to the next (chiaro/tonemap/sequence.h).
#include "chiaro/tonemap/sequence.h"
#include "command.h"
#include "tonemap_options.h"

namespace chiaro::cli {

class TonemapCommand final : public Command {
  public:
    explicit TonemapCommand(CLI::App& app);
    bool selected() const override { return bool(*m_cmd); }
    int run(const Logger& log, bool quiet) const override;

  private:
    int runSequence(const Logger& log, Operator op, ToneMapSettings settings,
                    const WriteOptions& wo) const;
    CLI::App* m_cmd;
    CLI::Option* m_gammaOption = nullptr;
    CLI::Option* m_bitsOption = nullptr;
    std::string m_display = "sdr";
    double m_peakNits = 1000;
    std::string m_in, m_out, m_op = "reinhard", m_statsPath, m_curvePath, m_qualityPath,
                             m_dither = "none";
    double m_gamma = 0;
    bool m_srgbFloat = false, m_force = false, m_half = false;
    int m_bits = 8, m_pngLevel = 6, m_quality = 95;
    TemporalAdaptation m_temporal;
    int m_first = -1, m_last = -1;
    OperatorOptions m_operator;
};

} // namespace chiaro::cli
