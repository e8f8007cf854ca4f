#pragma once
// Helpers of the end-to-end CLI tests: run the chiaro executable, capture its output,
// and check that a failure is one line, names the culprit and leaves no file behind.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <string>
#include <sys/wait.h>

namespace chiaro::clitest {

namespace fs = std::filesystem;

struct CliRun {
    int code = -1;
    std::string out, err;
};

inline std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

// `prefix` runs in the same shell first ("ulimit -f 4;" for a full disk). The captured
// output goes to the parent of `dir`, so that `dir` holds only what chiaro wrote.
inline CliRun runChiaro(const std::string& args, const fs::path& dir,
                        const std::string& prefix = "") {
    const fs::path out = dir.parent_path() / (dir.filename().string() + ".stdout"),
                   err = dir.parent_path() / (dir.filename().string() + ".stderr");
    const std::string cmd = prefix + std::string("'") + CHIARO_EXE + "' " + args + " >'" +
                            out.string() + "' 2>'" + err.string() + "' </dev/null";
    const int status = std::system(cmd.c_str());
    CliRun r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    fs::remove(out);
    fs::remove(err);
    return r;
}

/// Every entry of `dir`, recursively (hidden temporaries and new folders included).
inline std::size_t countFiles(const fs::path& dir) {
    std::size_t n = 0;
    for ([[maybe_unused]] auto& e : fs::recursive_directory_iterator(dir)) ++n;
    return n;
}

inline std::string q(const fs::path& p) {
    return fmt::format("'{}'", p.string());
}

// Expects an error exit with a single line naming `name`, and no new files in `dir`.
inline void expectFailure(const std::string& args, const fs::path& dir, int code,
                          const std::string& name, const std::string& words = "",
                          const std::string& prefix = "") {
    const std::size_t before = countFiles(dir);
    const CliRun r = runChiaro(args, dir, prefix);
    EXPECT_EQ(r.code, code) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(name), std::string::npos) << r.err;
    if (!words.empty()) {
        EXPECT_NE(r.err.find(words), std::string::npos) << r.err;
    }
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line: " << r.err;
    EXPECT_EQ(r.err.find(".tmp"), std::string::npos) << "names a temporary file: " << r.err;
    EXPECT_EQ(countFiles(dir), before) << "partial output left by: " << args;
}

} // namespace chiaro::clitest
