#pragma once
// A progress bar with ETA on stderr. Drawn only when stderr is a terminal, unless forced
// (`--progress`); silent otherwise so logs and CI output stay clean. Thread-safe `add`.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace chiaro {

enum class ProgressMode { Auto, Always, Never };

class ProgressBar {
  public:
    ProgressBar(std::string label, std::uint64_t total, ProgressMode mode = ProgressMode::Auto);
    ~ProgressBar(); ///< finishes the line if anything was drawn
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;

    void add(std::uint64_t n = 1);
    /// Sets the total when it is known only once work starts; call before any add().
    void setTotal(std::uint64_t total) { m_total = total == 0 ? 1 : total; }
    void finish();
    /// Prints `line` (and a newline) on stderr above the bar, which is drawn again below it.
    void print(const std::string& line);
    bool enabled() const { return m_enabled; }

  private:
    void draw(std::uint64_t done, bool final);
    std::string m_label;
    std::uint64_t m_total;
    bool m_enabled;
    bool m_finished = false;
    std::atomic<std::uint64_t> m_done{0};
    std::chrono::steady_clock::time_point m_start;
    std::mutex m_drawMutex;
    std::chrono::steady_clock::time_point m_lastDraw;
};

} // namespace chiaro
