#pragma once
// The volume readers' JSON files (the raw sidecar, transfer functions): nlohmann's message
// without its "[json.exception.parse_error.101] " prefix, for chiaro's one-line errors.
#include <nlohmann/json.hpp>
#include <string>

namespace chiaro {

inline std::string jsonProblem(const nlohmann::json::exception& e) {
    std::string what = e.what();
    if (const auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    return what;
}

} // namespace chiaro
