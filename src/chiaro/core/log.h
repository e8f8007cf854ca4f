#pragma once
// Minimal leveled logging to stderr for the command-line tools. Library code does not
// log: it returns what it noticed (warnings, counts) in its result structs, and the
// caller decides what to print.
#include <cstdio>
#include <fmt/format.h>

namespace chiaro {

enum class LogLevel { Quiet = 0, Warning = 1, Info = 2, Debug = 3 };

class Logger {
  public:
    explicit Logger(LogLevel level = LogLevel::Warning) : m_level(level) {}
    LogLevel level() const { return m_level; }

    template <class... Args>
    void warn(fmt::format_string<Args...> f, Args&&... args) const {
        write(LogLevel::Warning, "warning: ", fmt::format(f, std::forward<Args>(args)...));
    }
    template <class... Args>
    void info(fmt::format_string<Args...> f, Args&&... args) const {
        write(LogLevel::Info, "", fmt::format(f, std::forward<Args>(args)...));
    }
    template <class... Args>
    void debug(fmt::format_string<Args...> f, Args&&... args) const {
        write(LogLevel::Debug, "debug: ", fmt::format(f, std::forward<Args>(args)...));
    }

  private:
    void write(LogLevel at, const char* prefix, const std::string& text) const {
        if (int(m_level) >= int(at)) std::fprintf(stderr, "%s%s\n", prefix, text.c_str());
    }
    LogLevel m_level;
};

} // namespace chiaro
