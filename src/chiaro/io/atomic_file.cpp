#include "chiaro/io/atomic_file.h"

#include "chiaro/core/error.h"

#include <atomic>
#include <unistd.h>

namespace chiaro {

namespace fs = std::filesystem;

AtomicFile::AtomicFile(fs::path target) : m_target(std::move(target)) {
    const fs::path parent = m_target.has_parent_path() ? m_target.parent_path() : fs::path(".");
    std::error_code ec;
    if (!fs::is_directory(parent, ec))
        throw IoError(m_target.string(), "output folder does not exist");
    if (fs::is_directory(m_target, ec)) throw IoError(m_target.string(), "is a folder");
    static std::atomic<unsigned> counter{0}; // unique names within one process
    m_temp = parent / fmt::format(".{}.tmp{}-{}{}", m_target.stem().string(), getpid(),
                                  counter.fetch_add(1), m_target.extension().string());
}

AtomicFile::~AtomicFile() {
    if (m_committed) return;
    std::error_code ec;
    fs::remove(m_temp, ec);
}

void AtomicFile::commit() {
    std::error_code ec;
    fs::rename(m_temp, m_target, ec);
    if (ec) throw IoError(m_target.string(), "cannot write: " + ec.message());
    m_committed = true;
}

} // namespace chiaro
