#pragma once
// Reading a glTF 2.0 file safely, before tinygltf sees it: the file itself (a regular
// file, within the size limit), a GLB's header and chunk lengths against the bytes it has,
// the JSON's nesting depth (tinygltf converts extras recursively), and every buffer and
// image URI — resolved against the file's folder and refused when it leaves it: an
// absolute path, a scheme (file:, http:), a '..' escape or a link out of the folder.
// tinygltf then reads through file callbacks that apply the same rules and record what was
// read, and decodes images only after their header's size was checked; validateGltf
// (gltf_validate.h) checks the model. Internal to the scene module and its fuzz target.
#include "chiaro/scene/gltf_import.h"

#include <filesystem>
#include <span>
#include <string>
#include <tiny_gltf.h>
#include <vector>

namespace chiaro {

/// Parses `bytes` (a .gltf's JSON, or a whole .glb when `binary`) whose external files are
/// looked up in `folder`; `source` names the file in errors. Throws IoError(source, …).
/// `filesRead` gets every external file tinygltf read (canonical paths).
tinygltf::Model parseGltf(std::span<const unsigned char> bytes, bool binary,
                          const std::filesystem::path& folder, const std::string& source,
                          const GltfOptions& options,
                          std::vector<std::filesystem::path>* filesRead = nullptr);

/// Why `uri` (as written in the file, percent-encoded) may not be read from `folder`, or ""
/// when it may: data URIs always may; otherwise only a relative path that stays inside the
/// folder (links resolved) unless `allowExternal`.
std::string refusedUri(const std::string& uri, const std::filesystem::path& folder,
                       bool allowExternal);

} // namespace chiaro
