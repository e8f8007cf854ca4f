#include "operators_command.h"

#include "chiaro/tonemap/operators.h"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

namespace chiaro::cli {

OperatorsCommand::OperatorsCommand(CLI::App& app)
    : m_cmd(app.add_subcommand(
          "operators", "List the tone-mapping operators: name, paper, GPU curve, parameters")) {
    m_cmd->add_flag("--json", m_json, "Print JSON instead of text");
    m_cmd->add_flag("--names", m_names, "Print only the names, one a line (for scripts)");
    m_cmd->add_flag("--gpu", m_gpu,
                    "Only those the GPU renderer has (the global curves and reinhard-local)");
}

int OperatorsCommand::run(const Logger&, bool) const {
    nlohmann::json list = nlohmann::json::array();
    for (const OperatorInfo& info : operatorRegistry()) {
        if (m_gpu && !info.rendered()) continue;
        if (m_names) {
            std::printf("%s\n", std::string(info.name).c_str());
            continue;
        }
        if (!m_json) {
            std::printf("%-15s %s%s\n", std::string(info.name).c_str(),
                        std::string(info.summary).c_str(), info.rendered() ? " [GPU]" : "");
            for (const OperatorParameter& p : info.parameters)
                std::printf("    %-16s %-10g %s%s%s\n", optionFor(p.name).c_str(), p.defaultValue,
                            std::string(p.help).c_str(), p.unit.empty() ? "" : ", ",
                            std::string(p.unit).c_str());
            continue;
        }
        nlohmann::json params = nlohmann::json::array();
        for (const OperatorParameter& p : info.parameters)
            params.push_back({{"name", p.name},
                              {"option", optionFor(p.name)},
                              {"default", p.defaultValue},
                              {"min", p.min},
                              {"max", std::isfinite(p.max) ? nlohmann::json(p.max) : "inf"},
                              {"unit", p.unit},
                              {"help", p.help}});
        list.push_back({{"name", info.name},
                        {"summary", info.summary},
                        {"gpu", info.rendered()},
                        {"parameters", params}});
    }
    if (m_json && !m_names) std::printf("%s\n", list.dump(2).c_str());
    return 0;
}

} // namespace chiaro::cli
