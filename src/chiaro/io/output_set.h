#pragma once
// The outputs of one command, all or nothing. A command declares every output before it
// does any work; each is checked then (AtomicFile's rules: folder exists and is writable,
// not a folder, device, FIFO or socket; a link is written through), and none may be one of
// the inputs — the files given and the files a scene references (its .bin, its textures) —
// unless `force`, nor two outputs the same file. Writers write to the temporary path add()
// returns; commit() renames them all at the end. When a rename fails, the outputs already
// renamed in this run are removed and the error is raised: the user never gets half of what
// was asked for. Destroyed without commit() (an exception, a failed frame), nothing is left.
#include "chiaro/core/error.h"
#include "chiaro/io/atomic_file.h"

#include <filesystem>
#include <memory>
#include <set>
#include <vector>

namespace chiaro {

class OutputSet {
  public:
    OutputSet(std::vector<std::filesystem::path> inputs, bool force);
    ~OutputSet();
    OutputSet(const OutputSet&) = delete;
    OutputSet& operator=(const OutputSet&) = delete;

    /// Declares `target`; returns the temporary path its writer must write. UsageError when
    /// it is an input (without force) or already declared; IoError for AtomicFile's checks.
    const std::filesystem::path& add(const std::filesystem::path& target);
    /// Inputs known only once they are read (the files of a scene), checked against the
    /// outputs declared so far.
    void addInputs(const std::vector<std::filesystem::path>& inputs);
    /// Runs `writer(temp)` for `temp`, a path add() returned; an IoError the writer throws
    /// about the temporary names the output the user asked for instead.
    template <class Writer>
    void write(const std::filesystem::path& temp, Writer&& writer) {
        try {
            writer(temp);
        } catch (const IoError& e) {
            throw IoError(targetOf(temp, e.path()), e.problem());
        }
    }
    /// Forgets a declared output that turned out to have nothing to say (tonemap's curve for
    /// a local operator): `temp` is add()'s result; its temporary is removed.
    void drop(const std::filesystem::path& temp);
    /// Renames every temporary over its target, in the order added.
    void commit();

  private:
    /// The output (as given) whose temporary is `temp`; `fallback` when none.
    std::string targetOf(const std::filesystem::path& temp, const std::string& fallback) const;
    void checkAgainstInputs(const std::filesystem::path& given,
                            const std::filesystem::path& resolved) const;
    std::vector<std::filesystem::path> m_inputs; ///< canonical
    bool m_force;
    std::vector<std::filesystem::path> m_given;    ///< as the user wrote them, for messages
    std::vector<std::filesystem::path> m_resolved; ///< canonical targets, resolved once
    std::set<std::filesystem::path> m_declared;    ///< the same, for the named-twice check
    std::vector<std::unique_ptr<AtomicFile>> m_files;
};

} // namespace chiaro
