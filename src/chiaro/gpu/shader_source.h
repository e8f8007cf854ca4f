#pragma once
// GLSL sources embedded into the binary at build time (cmake/embed_shaders.cmake), so an
// installed chiaro needs no shader folder. `#include "path"` (paths relative to shaders/)
// is resolved here, with `#line` markers so compile errors name the original file and
// line.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace chiaro::gpu {

struct ShaderSource {
    std::string text;               ///< with #version and the shared-header defines first
    std::vector<std::string> files; ///< GLSL source-string number → file, for error messages
};

/// The embedded file `path` (e.g. "tonemap/tonemap.comp") with its includes resolved.
/// `defines` are added after #version as `#define NAME VALUE` lines. Throws chiaro::Error
/// for an unknown file or an include cycle.
ShaderSource loadShader(std::string_view path, const std::vector<std::string>& defines = {});

/// Resolves includes of an in-memory source (for tests) against the embedded files.
ShaderSource resolveShader(std::string_view name, std::string_view text,
                           const std::vector<std::string>& defines = {});

/// Rewrites a driver's info log so that "0:12(5): error" (Mesa) and "0(12) : error"
/// (NVIDIA) read "file.glsl:12: error".
std::string mapShaderLog(const std::string& log, const std::vector<std::string>& files);

/// While alive, shader files are read from `directory` (a source tree's shaders/) where they
/// exist there, else from the embedded copies: the viewer's hot reload compiles what is on
/// disk now. Process-wide, as the embedded table is; one at a time (Error otherwise).
class ShaderDirectoryOverride {
  public:
    explicit ShaderDirectoryOverride(const std::filesystem::path& directory);
    ~ShaderDirectoryOverride();
    ShaderDirectoryOverride(const ShaderDirectoryOverride&) = delete;
    ShaderDirectoryOverride& operator=(const ShaderDirectoryOverride&) = delete;
};

/// Names of all embedded files (for tests and `--help`).
std::vector<std::string_view> embeddedShaderNames();

} // namespace chiaro::gpu
