#pragma once
// `chiaro tonemap IN OUT`: one operator applied to an HDR image, written display-encoded
// (8/16-bit) or linear (float), with optional statistics JSON and tone-curve CSV. With a
// frame number in both names (`f_%04d.exr f_%04d.png`), a sequence: every frame in order,
// the eye's adaptation carried from one to the next (chiaro/tonemap/sequence.h). With
// `-o DIR`, a batch: every input on its own, in one process, the next file read while this
// one is written (chiaro/core/batch.h); a failed file is reported and the rest go on.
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
    int runSingle(const Logger& log, Operator op, ToneMapSettings settings, const WriteOptions& wo,
                  const std::string& input, const std::string& output) const;
    int runSequence(const Logger& log, Operator op, ToneMapSettings settings,
                    const WriteOptions& wo, const std::string& input,
                    const std::string& output) const;
    int runBatch(const Logger& log, bool quiet, Operator op, const ToneMapSettings& settings,
                 const WriteOptions& wo) const;
    CLI::App* m_cmd;
    CLI::Option* m_gammaOption = nullptr;
    CLI::Option* m_bitsOption = nullptr;
    CLI::Option *m_suffixOption = nullptr, *m_formatOption = nullptr, *m_skipOption = nullptr,
                *m_progressOption = nullptr;
    std::string m_display = "sdr";
    double m_peakNits = 1000;
    std::vector<std::string> m_files; ///< IN OUT, or a batch's inputs with -o
    std::string m_outDir, m_suffix, m_format = "png", m_plotPath;
    bool m_skipExisting = false, m_progress = false;
    std::string m_op = "reinhard", m_statsPath, m_curvePath, m_qualityPath, m_dither = "none";
    double m_gamma = 0;
    bool m_srgbFloat = false, m_force = false, m_half = false;
    int m_bits = 8, m_pngLevel = 6, m_quality = 95;
    TemporalAdaptation m_temporal;
    int m_first = -1, m_last = -1;
    OperatorOptions m_operator;
};

} // namespace chiaro::cli
