#pragma once
// Helpers shared by the subcommands of the chiaro tool.
#include "chiaro/core/enum_names.h"
#include "chiaro/io/output_set.h"

#include <CLI/CLI.hpp>
#include <array>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace chiaro::cli {

/// Parses a finite number or throws UsageError naming the option.
double parseNumber(const std::string& option, const std::string& s);
/// Comma-separated numbers ("1,2.5,-3"); UsageError naming the option otherwise.
std::vector<float> parseList(const std::string& option, const std::string& s);
/// Exactly three comma-separated numbers.
std::array<float, 3> parseVec3(const std::string& option, const std::string& s);
/// "WxH" with whole sides within 1..16384.
std::pair<int, int> parseSize(const std::string& option, const std::string& s);
/// Writes a text file atomically (temporary file, then rename).
void writeText(const std::filesystem::path& path, const std::string& text);
/// Whether an executable of that name is on PATH.
bool haveExecutable(const std::string& name);
/// Writes a Graphviz diagram: the text itself for .dot, else drawn by Graphviz's `dot`
/// (.png, .svg); IoError naming the file when dot is missing or fails.
void writeGraph(const std::filesystem::path& path, const std::string& dot);
/// --allow-external-files, the same words for every command that reads scenes.
CLI::Option* addAllowExternalFiles(CLI::App* app, bool& value);
/// A folder for a command's outputs: made if missing, one level (UsageError when the path is
/// a file; IoError when its parent is missing too),
/// and removed again at destruction unless keep() was called and it was made here — so a
/// failed run leaves no empty folder behind (its files are the OutputSet's to clean up).
class TemporaryFolder {
  public:
    explicit TemporaryFolder(const std::filesystem::path& path);
    ~TemporaryFolder();
    TemporaryFolder(const TemporaryFolder&) = delete;
    TemporaryFolder& operator=(const TemporaryFolder&) = delete;
    void keep() { m_keep = true; }

  private:
    std::filesystem::path m_path;
    bool m_made = false, m_keep = false;
};
/// A batch's outputs (and its --stats-json) checked at once against all its inputs, before
/// any file is read: UsageError "OUT would overwrite the input IN (use --force)", so that no
/// item can replace a file another item has still to read.
void checkBatchOutputs(const std::vector<std::string>& inputs,
                       const std::vector<std::filesystem::path>& outputs, bool force);
/// Frame `frame` of a sequence written as `out`: `out` itself for a single frame, else
/// NAME_0000.ext, NAME_0001.ext ... beside it.
std::filesystem::path frameFileName(const std::filesystem::path& out, int frame, int frames);

/// Lower-case extension with the dot (".png").
std::string extensionOf(const std::filesystem::path& path);

/// An option whose value is one of the names of `table` (the library's list, which --help
/// shows as the choices), stored as the enum it names.
template <class E>
CLI::Option* addChoice(CLI::App* app, const std::string& name, E& value,
                       std::span<const EnumName<E>> table, const std::string& help) {
    const std::string parameter = name.rfind("--", 0) == 0 ? name.substr(2) : name;
    CLI::Option* option = app->add_option_function<std::string>(
        name,
        [&value, table, parameter](const std::string& s) {
            value = parseEnum(table, s, parameter);
        },
        help); // IsMember below refuses a wrong name first, as a CLI11 parse error
    option->check(CLI::IsMember(enumNames(table)));
    option->default_str(std::string(enumName(table, value)));
    return option;
}

} // namespace chiaro::cli
