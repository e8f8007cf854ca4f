#include "chiaro/core/progress.h"

#include <cstdio>
#include <fmt/format.h>
#include <unistd.h>

namespace chiaro {

ProgressBar::ProgressBar(std::string label, std::uint64_t total, ProgressMode mode)
    : m_label(std::move(label)), m_total(total == 0 ? 1 : total),
      m_enabled(mode == ProgressMode::Always ||
                (mode == ProgressMode::Auto && isatty(STDERR_FILENO))),
      m_start(std::chrono::steady_clock::now()), m_lastDraw(m_start) {}

ProgressBar::~ProgressBar() {
    finish();
}

void ProgressBar::add(std::uint64_t n) {
    const std::uint64_t done = m_done.fetch_add(n) + n;
    if (!m_enabled) return;
    const auto now = std::chrono::steady_clock::now();
    std::unique_lock lock(m_drawMutex, std::try_to_lock);
    if (!lock.owns_lock() || now - m_lastDraw < std::chrono::milliseconds(100)) return;
    m_lastDraw = now;
    draw(done, false);
}

void ProgressBar::finish() {
    if (m_finished) return;
    m_finished = true;
    if (!m_enabled) return;
    std::lock_guard lock(m_drawMutex);
    draw(m_done.load(), true);
    std::fputc('\n', stderr);
}

void ProgressBar::print(const std::string& line) {
    std::lock_guard lock(m_drawMutex);
    // "\r" then erase to the end of the line: the message replaces the bar on a terminal.
    std::fputs(((m_enabled ? "\r\033[K" : "") + line + "\n").c_str(), stderr);
    if (m_enabled && !m_finished) draw(m_done.load(), false);
    std::fflush(stderr);
}

void ProgressBar::draw(std::uint64_t done, bool final) {
    if (done > m_total) done = m_total;
    const double fraction = double(done) / double(m_total);
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
    const double eta = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
    constexpr int kWidth = 30;
    const int filled = int(fraction * kWidth);
    std::string bar(std::size_t(filled), '#');
    bar.resize(kWidth, '.');
    std::fputs(fmt::format("\r{} [{}] {:5.1f}% {:.1f}s{}", m_label, bar, 100 * fraction, elapsed,
                           final ? "      " : fmt::format(" ETA {:.1f}s", eta))
                   .c_str(),
               stderr);
    std::fflush(stderr);
}

} // namespace chiaro
