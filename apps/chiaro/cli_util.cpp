#include "cli_util.h"

#include "chiaro/core/error.h"
#include "chiaro/io/atomic_file.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <fstream>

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

void writeText(const fs::path& path, const std::string& text) {
    AtomicFile file(path);
    {
        std::ofstream out(file.tempPath(), std::ios::binary);
        out << text;
        if (!out.flush()) throw IoError(path.string(), "cannot write");
    }
    file.commit();
}

void checkOutput(const fs::path& out, const std::vector<fs::path>& inputs, bool force) {
    std::error_code ec;
    for (const auto& in : inputs)
        if (fs::exists(out, ec) && fs::equivalent(in, out, ec) && !force)
            throw UsageError(
                fmt::format("{}: output would overwrite the input (use --force)", out.string()));
    const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
    if (!fs::is_directory(parent, ec)) throw IoError(out.string(), "output folder does not exist");
    if (fs::is_directory(out, ec)) throw IoError(out.string(), "is a folder");
}

std::string extensionOf(const fs::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

} // namespace chiaro::cli
