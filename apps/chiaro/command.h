#pragma once
// The shape every subcommand of the chiaro tool has: it adds itself (its options, help and
// examples) to the application in its constructor, says whether the user chose it, and
// runs. Commands parse and report; the work and every check of a value are the library's.
#include "chiaro/core/log.h"

#include <CLI/CLI.hpp>
#include <string>
#include <string_view>

namespace chiaro::cli {

/// "--" and the parameter's name with '-' for each space: "max distance" -> "--max-distance".
std::string optionFor(std::string_view parameter);

class Command {
  public:
    virtual ~Command() = default;
    /// True when the user asked for this command.
    virtual bool selected() const = 0;
    /// Runs it; throws chiaro::Error on failure. Returns the exit code.
    virtual int run(const Logger& log, bool quiet) const = 0;
    /// The option that sets a library parameter (ParameterError::parameter()), so that a
    /// message names what the user typed. Default: optionFor().
    virtual std::string option(const std::string& parameter) const { return optionFor(parameter); }
};

} // namespace chiaro::cli
