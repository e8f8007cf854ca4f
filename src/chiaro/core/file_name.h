#pragma once
// File-name helpers shared by every module that picks a format by extension.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <string>

namespace chiaro {

/// The extension with its dot, in lower case (".exr" for "A.EXR"); "" when there is none.
inline std::string lowerExtension(const std::filesystem::path& path) {
    std::string ext = path.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return ext;
}

} // namespace chiaro
