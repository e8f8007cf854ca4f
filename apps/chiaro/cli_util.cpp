#include "cli_util.h"

#include "chiaro/core/error.h"
#include "chiaro/core/file_name.h"
#include "chiaro/io/atomic_file.h"
#include "command.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fcntl.h>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace chiaro::cli {

double parseNumber(const std::string& option, const std::string& s) {
    try {
        std::size_t used = 0;
        const double v = std::stod(s, &used);
        if (used == s.size() && std::isfinite(v)) return v;
    } catch (const std::exception&) {
    }
    throw UsageError(fmt::format("{} expects a number, got '{}'", option, s));
}

std::vector<float> parseList(const std::string& option, const std::string& s) {
    std::vector<float> v;
    std::size_t start = 0;
    while (start <= s.size()) {
        const std::size_t comma = s.find(',', start);
        const std::size_t end = comma == std::string::npos ? s.size() : comma;
        v.push_back(float(parseNumber(option, s.substr(start, end - start))));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    return v;
}

std::array<float, 3> parseVec3(const std::string& option, const std::string& s) {
    const std::vector<float> v = parseList(option, s);
    if (v.size() != 3) throw UsageError(fmt::format("{} expects x,y,z, got '{}'", option, s));
    return {v[0], v[1], v[2]};
}

std::pair<int, int> parseSize(const std::string& option, const std::string& s) {
    const auto x = s.find('x');
    if (x == std::string::npos)
        throw UsageError(fmt::format("{} expects WxH, got '{}'", option, s));
    const double w = parseNumber(option, s.substr(0, x)), h = parseNumber(option, s.substr(x + 1));
    if (w < 1 || h < 1 || w > 16384 || h > 16384 || w != std::floor(w) || h != std::floor(h))
        throw UsageError(
            fmt::format("{} must be whole pixels within 1..16384 per side, got '{}'", option, s));
    return {int(w), int(h)};
}

void writeText(const fs::path& path, const std::string& text) {
    writeWholeFile(path, text);
}

bool haveExecutable(const std::string& name) {
    const char* path = std::getenv("PATH");
    std::string dirs = path ? path : "/usr/bin:/bin";
    std::size_t start = 0;
    while (start <= dirs.size()) {
        const std::size_t end = std::min(dirs.find(':', start), dirs.size());
        const fs::path candidate = fs::path(dirs.substr(start, end - start)) / name;
        if (access(candidate.c_str(), X_OK) == 0) return true;
        start = end + 1;
    }
    return false;
}

void writeGraph(const fs::path& path, const std::string& dot) {
    const std::string ext = extensionOf(path);
    if (ext == ".dot") return writeText(path, dot);
    AtomicFile file(path);
    const AtomicFile dotSource(file.tempPath().string() + ".dot"); // never committed: removed
    const fs::path& source = dotSource.tempPath();
    writeFileChecked(source,
                     std::span(reinterpret_cast<const unsigned char*>(dot.data()), dot.size()),
                     path.string());
    // posix_spawnp, not fork: this process has TBB threads and a GL context, and a forked
    // child may only call async-signal-safe functions before exec.
    const std::string format = "-T" + ext.substr(1), input = source.string(),
                      output = file.tempPath().string();
    std::vector<char*> argv = {const_cast<char*>("dot"),          const_cast<char*>(format.c_str()),
                               const_cast<char*>(input.c_str()),  const_cast<char*>("-o"),
                               const_cast<char*>(output.c_str()), nullptr};
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
    pid_t pid = -1;
    int status = -1;
    const int spawned = posix_spawnp(&pid, "dot", &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (spawned == 0) waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw IoError(path.string(), spawned != 0
                                         ? "drawing the graph needs Graphviz's dot (apt install "
                                           "graphviz); write .dot instead"
                                         : "Graphviz's dot failed to draw the graph");
    file.commit();
}

CLI::Option* addAllowExternalFiles(CLI::App* app, bool& value) {
    return app->add_flag("--allow-external-files", value,
                         "Let a glTF read buffers and images outside its folder (absolute "
                         "paths, '..'); off, such a URI is an error. For files you trust");
}

std::string extensionOf(const fs::path& path) {
    return lowerExtension(path);
}

std::string optionFor(std::string_view parameter) {
    std::string option = "--";
    for (char c : parameter) option += c == ' ' ? '-' : char(std::tolower(c));
    return option;
}

void checkBatchOutputs(const std::vector<std::string>& inputs,
                       const std::vector<std::filesystem::path>& outputs, bool force) {
    if (force) return;
    std::map<std::filesystem::path, std::string> canonical; // a set: batches of 10 000 files
    std::error_code ec;
    for (const std::string& in : inputs) {
        const auto c = std::filesystem::weakly_canonical(in, ec);
        if (!ec) canonical.emplace(c, in);
    }
    for (const auto& out : outputs) {
        const auto c = std::filesystem::weakly_canonical(out, ec);
        if (ec) continue;
        if (const auto at = canonical.find(c); at != canonical.end())
            throw UsageError(fmt::format("{}: output would overwrite the input {} (use --force)",
                                         out.string(), at->second));
    }
}

TemporaryFolder::TemporaryFolder(const std::filesystem::path& path) : m_path(path) {
    std::error_code ec;
    if (std::filesystem::exists(path, ec)) {
        if (!std::filesystem::is_directory(path, ec))
            throw UsageError(fmt::format("{}: exists and is not a folder", path.string()));
        return;
    }
    // One level only: a folder inside a missing one is more likely a typo than a wish.
    if (!std::filesystem::create_directory(path, ec) || ec)
        throw IoError(path.string(), fmt::format("cannot make the folder ({})", ec.message()));
    m_made = true;
}

TemporaryFolder::~TemporaryFolder() {
    std::error_code ec;
    if (m_made && !m_keep) std::filesystem::remove(m_path, ec); // only when empty
}

fs::path frameFileName(const fs::path& out, int frame, int frames) {
    if (frames == 1) return out;
    return out.parent_path() /
           fmt::format("{}_{:04d}{}", out.stem().string(), frame, out.extension().string());
}

} // namespace chiaro::cli
