#pragma once
// RAII guard for "write a temporary file beside the target, then rename": readers never
// see a half-written file, and a failure (or an exception) leaves no partial output.
#include <filesystem>

namespace chiaro {

class AtomicFile {
  public:
    /// Checks that the target's folder exists and that the target is not a folder.
    explicit AtomicFile(std::filesystem::path target);
    ~AtomicFile(); ///< removes the temporary file unless commit() succeeded
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    /// Where to write. Keeps the target's extension (format detection goes by it).
    const std::filesystem::path& tempPath() const { return m_temp; }
    const std::filesystem::path& target() const { return m_target; }
    /// Renames the temporary file over the target.
    void commit();

  private:
    std::filesystem::path m_target, m_temp;
    bool m_committed = false;
};

} // namespace chiaro
