#pragma once
// `chiaro operators`: the tone-mapping operator registry as text, names (for scripts) or
// JSON, each operator with its summary, GPU curve and parameters.
#include "command.h"

namespace chiaro::cli {

class OperatorsCommand final : public Command {
  public:
    explicit OperatorsCommand(CLI::App& app);
    bool selected() const override { return bool(*m_cmd); }
    int run(const Logger& log, bool quiet) const override;

  private:
    CLI::App* m_cmd;
    bool m_json = false, m_names = false, m_gpu = false;
};

} // namespace chiaro::cli
