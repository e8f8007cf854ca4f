#pragma once
// `chiaro compare IN -o SHEET`: a contact sheet of operators over one image, with its
// histogram and the operators' tone curves; with --quality, each operator's TMQI.
#include "command.h"
#include "tonemap_options.h"

namespace chiaro::cli {

class CompareCommand final : public Command {
  public:
    explicit CompareCommand(CLI::App& app);
    bool selected() const override { return bool(*m_cmd); }
    int run(const Logger& log, bool quiet) const override;

  private:
    CLI::App* m_cmd;
    std::string m_in, m_out, m_plotPath, m_json;
    std::vector<std::string> m_ops;
    int m_tileWidth = 320, m_columns = 4;
    bool m_progress = false, m_force = false, m_quality = false;
    OperatorOptions m_operator;
};

} // namespace chiaro::cli
