#include "chiaro/io/output_set.h"

#include "chiaro/core/error.h"

#include <fmt/format.h>

namespace chiaro {

namespace fs = std::filesystem;

namespace {

fs::path canonicalOf(const fs::path& p) {
    std::error_code ec;
    fs::path c = fs::weakly_canonical(p, ec);
    return ec ? fs::absolute(p, ec).lexically_normal() : c;
}

} // namespace

OutputSet::OutputSet(std::vector<fs::path> inputs, bool force) : m_force(force) {
    addInputs(inputs);
}

OutputSet::~OutputSet() = default;

void OutputSet::checkAgainstInputs(const fs::path& given, const fs::path& resolved) const {
    if (m_force) return;
    for (const fs::path& in : m_inputs)
        if (in == resolved)
            throw UsageError(fmt::format("{}: output would overwrite the input {} (use --force)",
                                         given.string(), in.string()));
}

const fs::path& OutputSet::add(const fs::path& target) {
    auto file = std::make_unique<AtomicFile>(target);
    fs::path resolved = canonicalOf(file->target());
    checkAgainstInputs(target, resolved);
    // A set, not a scan: a render sequence declares one output per frame (up to 10 000).
    if (!m_declared.insert(resolved).second)
        throw UsageError(fmt::format("{}: named twice as an output", target.string()));
    m_files.push_back(std::move(file));
    m_given.push_back(target);
    m_resolved.push_back(std::move(resolved));
    return m_files.back()->tempPath();
}

void OutputSet::addInputs(const std::vector<fs::path>& inputs) {
    for (const fs::path& in : inputs) m_inputs.push_back(canonicalOf(in));
    for (std::size_t i = 0; i < m_files.size(); ++i) checkAgainstInputs(m_given[i], m_resolved[i]);
}

std::string OutputSet::targetOf(const fs::path& temp, const std::string& fallback) const {
    for (std::size_t i = 0; i < m_files.size(); ++i)
        if (m_files[i]->tempPath() == temp) return m_given[i].string();
    return fallback;
}

void OutputSet::drop(const fs::path& temp) {
    for (std::size_t i = 0; i < m_files.size(); ++i)
        if (m_files[i]->tempPath() == temp) {
            m_declared.erase(m_resolved[i]);
            m_files.erase(m_files.begin() + std::ptrdiff_t(i));
            m_given.erase(m_given.begin() + std::ptrdiff_t(i));
            m_resolved.erase(m_resolved.begin() + std::ptrdiff_t(i));
            return;
        }
}

void OutputSet::commit() {
    std::size_t done = 0;
    try {
        for (; done < m_files.size(); ++done) m_files[done]->commit();
    } catch (const Error&) {
        // All or nothing: what this run already put in place goes too.
        for (std::size_t i = 0; i < done; ++i) {
            std::error_code ec;
            fs::remove(m_files[i]->target(), ec);
        }
        throw;
    }
}

} // namespace chiaro
