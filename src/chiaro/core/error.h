#pragma once
// Errors at chiaro's edges. Library code throws; `main` catches once and turns the
// exception into a one-line message and an exit code (0 ok, 1 usage, 2 input/output).
#include <fmt/format.h>
#include <stdexcept>
#include <string>
#include <utility>

namespace chiaro {

/// Exit codes of the command-line tools.
enum class ExitCode : int { Ok = 0, Usage = 1, InputOutput = 2 };

/// Base of every error chiaro throws on purpose.
class Error : public std::runtime_error {
  public:
    explicit Error(const std::string& message, ExitCode code = ExitCode::InputOutput)
        : std::runtime_error(message), m_code(code) {}
    ExitCode code() const { return m_code; }

  private:
    ExitCode m_code;
};

/// A wrong argument or option: the caller asked for something that cannot be done.
class UsageError : public Error {
  public:
    explicit UsageError(const std::string& message) : Error(message, ExitCode::Usage) {}
};

/// A parameter outside its domain, in the library's words: `parameter` is the name the
/// parameter's struct documents ("key", "max distance", "guard band"), `problem` what is
/// wrong with the value ("must be within (0, 1] (got 2)"). The message is the two joined;
/// a front end that spells the parameter otherwise (the CLI's "--max-distance") maps the
/// name and keeps the problem.
class ParameterError : public UsageError {
  public:
    ParameterError(std::string parameter, std::string problem)
        : UsageError(parameter + " " + problem), m_parameter(std::move(parameter)),
          m_problem(std::move(problem)) {}
    const std::string& parameter() const { return m_parameter; }
    const std::string& problem() const { return m_problem; }

  private:
    std::string m_parameter, m_problem;
};

/// A file that cannot be read or written, or whose content is invalid.
class IoError : public Error {
  public:
    IoError(const std::string& path, const std::string& problem)
        : Error(fmt::format("{}: {}", path, problem), ExitCode::InputOutput), m_path(path),
          m_problem(problem) {}
    const std::string& path() const { return m_path; }
    const std::string& problem() const { return m_problem; }

  private:
    std::string m_path, m_problem;
};

} // namespace chiaro
