#include "chiaro/scene/gltf_document.h"

#include "chiaro/core/error.h"
#include "chiaro/core/input_file.h"

#include <algorithm>
#include <cstring>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <stb_image.h>

namespace chiaro {

namespace fs = std::filesystem;

namespace {

constexpr std::uint32_t kGlbMagic = 0x46546C67; // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;
constexpr std::uint32_t kChunkBin = 0x004E4942;

std::uint32_t readU32(std::span<const unsigned char> b, std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, b.data() + at, 4); // GLB is little-endian, as is every machine we build for
    return v;
}

// The JSON chunk of a GLB, after its header and chunk table were checked against the bytes.
std::span<const unsigned char> glbJson(std::span<const unsigned char> b,
                                       const std::string& source) {
    if (b.size() < 20)
        throw IoError(source,
                      fmt::format("GLB of {} bytes: shorter than its 20-byte header", b.size()));
    if (readU32(b, 0) != kGlbMagic) throw IoError(source, "not a GLB file (no 'glTF' magic)");
    if (const std::uint32_t v = readU32(b, 4); v != 2)
        throw IoError(source, fmt::format("GLB version {} (chiaro reads version 2)", v));
    const std::uint64_t length = readU32(b, 8);
    if (length != b.size())
        throw IoError(source,
                      fmt::format("GLB header says {} bytes, the file has {}", length, b.size()));
    const std::uint64_t jsonLength = readU32(b, 12);
    if (readU32(b, 16) != kChunkJson) throw IoError(source, "GLB's first chunk is not JSON");
    if (jsonLength == 0 || 20 + jsonLength > length)
        throw IoError(source, fmt::format("GLB JSON chunk of {} bytes does not fit the file's {}",
                                          jsonLength, length));
    if (jsonLength % 4) throw IoError(source, "GLB JSON chunk length is not a multiple of 4");
    const std::uint64_t bin = 20 + jsonLength;
    if (bin < length) {
        if (bin + 8 > length) throw IoError(source, "GLB chunk header truncated");
        const std::uint64_t binLength = readU32(b, std::size_t(bin));
        if (readU32(b, std::size_t(bin) + 4) != kChunkBin)
            throw IoError(source, "GLB's second chunk is not BIN");
        if (bin + 8 + binLength > length)
            throw IoError(
                source, fmt::format("GLB BIN chunk of {} bytes does not fit the file", binLength));
    }
    return b.subspan(20, std::size_t(jsonLength));
}

// What the file's JSON asks to read, checked before tinygltf reads it: the nesting depth
// (parsed iteratively; a callback stops at the limit) and every URI.
void checkJson(std::span<const unsigned char> text, const fs::path& folder,
               const std::string& source, const GltfOptions& options) {
    using nlohmann::json;
    json doc;
    try {
        doc = json::parse(text.begin(), text.end(), [&](int depth, json::parse_event_t, json&) {
            if (depth > options.maxJsonDepth)
                throw IoError(source,
                              fmt::format("JSON nested more than {} deep", options.maxJsonDepth));
            return true;
        });
    } catch (const json::exception& e) {
        throw IoError(source, fmt::format("invalid JSON: {}", e.what()));
    }
    if (!doc.is_object()) throw IoError(source, "the JSON is not an object");
    for (const char* array : {"buffers", "images"}) {
        const auto it = doc.find(array);
        if (it == doc.end() || !it->is_array()) continue;
        for (std::size_t i = 0; i < it->size(); ++i) {
            const json& entry = (*it)[i];
            if (!entry.is_object() || !entry.contains("uri") || !entry["uri"].is_string()) continue;
            const std::string uri = entry["uri"].get<std::string>();
            const std::string why = refusedUri(uri, folder, options.allowExternalFiles);
            if (!why.empty())
                throw IoError(
                    source, fmt::format("{}[{}]: URI '{}' {}", array, i, uri.substr(0, 200), why));
        }
    }
}

std::string percentDecoded(const std::string& s) {
    std::string out;
    for (std::size_t i = 0; i < s.size(); ++i) {
        if (s[i] == '%' && i + 2 < s.size() && std::isxdigit((unsigned char)s[i + 1]) &&
            std::isxdigit((unsigned char)s[i + 2])) {
            out += char(std::stoi(s.substr(i + 1, 2), nullptr, 16));
            i += 2;
        } else {
            out += s[i];
        }
    }
    return out;
}

bool inside(const fs::path& path, const fs::path& folder) {
    const auto [f, p] = std::mismatch(folder.begin(), folder.end(), path.begin(), path.end());
    return f == folder.end();
}

// The file callbacks tinygltf reads through (it joins URIs to the folder itself).
struct Access {
    fs::path folder; // canonical
    const GltfOptions* options;
    std::vector<fs::path> read;
    std::string refusal; // the first file refused, why
};

// The URIs were checked before (checkJson, with messages naming them); this is the second
// line, for the paths tinygltf builds from them (it also tries the working folder, which
// is refused silently: a file missing from the scene's folder is reported as missing).
bool allowedPath(const std::string& path, const Access& a) {
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(fs::path(path), ec);
    return !ec && (a.options->allowExternalFiles || inside(canonical, a.folder));
}

bool fileExists(const std::string& path, void* user) {
    Access& a = *static_cast<Access*>(user);
    std::error_code ec;
    return allowedPath(path, a) && fs::exists(fs::path(path), ec);
}

// tinygltf's own runs wordexp on the URI; here there is no shell expansion, and an absolute
// URI (read only when external files are allowed) is not glued under the folder.
std::string expandFilePath(const std::string& path, void* user) {
    const std::string base = static_cast<Access*>(user)->folder.string() + "/";
    if (path.size() > base.size() && path.compare(0, base.size(), base) == 0 &&
        path[base.size()] == '/')
        return path.substr(base.size());
    return path;
}

bool readWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void* user) {
    Access& a = *static_cast<Access*>(user);
    if (!allowedPath(path, a)) {
        if (a.refusal.empty()) a.refusal = path + ": outside the scene's folder";
        if (err) *err = "outside the scene's folder";
        return false;
    }
    try {
        *out = readInputFile(path, a.options->maxFileBytes);
    } catch (const IoError& e) {
        if (a.refusal.empty()) a.refusal = e.what();
        if (err) *err = e.what();
        return false;
    }
    std::error_code ec;
    a.read.push_back(fs::weakly_canonical(fs::path(path), ec));
    return true;
}

bool writeWholeFile(std::string* err, const std::string&, const std::vector<unsigned char>&,
                    void*) {
    if (err) *err = "chiaro does not write through the glTF loader";
    return false;
}

// Decodes an image only after its header's size was checked against the limit.
bool loadImage(tinygltf::Image* image, const int index, std::string* err, std::string* warn,
               int reqWidth, int reqHeight, const unsigned char* bytes, int size, void* user) {
    const GltfOptions& options = *static_cast<const GltfOptions*>(user);
    int w = 0, h = 0, c = 0;
    if (stbi_info_from_memory(bytes, size, &w, &h, &c) &&
        std::uint64_t(w) * std::uint64_t(h) > options.maxImagePixels) {
        if (err)
            *err += fmt::format("images[{}]: {}×{} pixels, more than the limit of {}", index, w, h,
                                options.maxImagePixels);
        return false;
    }
    return tinygltf::LoadImageData(image, index, err, warn, reqWidth, reqHeight, bytes, size,
                                   nullptr);
}

std::string oneLine(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
}

} // namespace

std::string refusedUri(const std::string& uri, const fs::path& folder, bool allowExternal) {
    if (uri.rfind("data:", 0) == 0) return "";
    if (uri.empty()) return "is empty";
    // A scheme: letters, digits, + - . before the first ':' (file:, http:, C: alike).
    const std::size_t colon = uri.find(':');
    if (colon != std::string::npos && colon > 0 && std::isalpha((unsigned char)uri[0]) &&
        std::all_of(uri.begin(), uri.begin() + std::ptrdiff_t(colon), [](char ch) {
            return std::isalnum((unsigned char)ch) || ch == '+' || ch == '-' || ch == '.';
        }))
        return "has a scheme; only relative paths and data: URIs are read";
    if (allowExternal) return "";
    const fs::path decoded = percentDecoded(uri);
    if (decoded.is_absolute() || uri[0] == '\\')
        return "is an absolute path (use --allow-external-files to read it)";
    const fs::path normal = decoded.lexically_normal();
    if (!normal.empty() && *normal.begin() == "..")
        return "leaves the scene's folder (use --allow-external-files to read it)";
    std::error_code ec;
    const fs::path base = fs::weakly_canonical(folder, ec);
    const fs::path resolved = fs::weakly_canonical(folder / decoded, ec);
    if (!ec && !inside(resolved, base))
        return "links outside the scene's folder (use --allow-external-files to read it)";
    return "";
}

tinygltf::Model parseGltf(std::span<const unsigned char> bytes, bool binary, const fs::path& folder,
                          const std::string& source, const GltfOptions& options,
                          std::vector<fs::path>* filesRead) {
    if (bytes.size() > std::numeric_limits<unsigned int>::max())
        throw IoError(source, "larger than 4 GiB, the most a glTF file can be");
    checkJson(binary ? glbJson(bytes, source) : bytes, folder, source, options);

    Access access;
    std::error_code ec;
    access.folder = fs::weakly_canonical(folder.empty() ? fs::path(".") : folder, ec);
    access.options = &options;
    tinygltf::TinyGLTF loader;
    loader.SetFsCallbacks({&fileExists, &expandFilePath, &readWholeFile, &writeWholeFile, &access});
    loader.SetImageLoader(&loadImage, const_cast<GltfOptions*>(&options));
    tinygltf::Model model;
    std::string err, warn;
    const std::string base = access.folder.string();
    const bool ok = binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(),
                                                         unsigned(bytes.size()), base)
                           : loader.LoadASCIIFromString(&model, &err, &warn,
                                                        reinterpret_cast<const char*>(bytes.data()),
                                                        unsigned(bytes.size()), base);
    if (!access.refusal.empty()) throw IoError(source, oneLine(access.refusal));
    if (!ok) throw IoError(source, "cannot read glTF: " + oneLine(err.empty() ? "invalid" : err));
    if (filesRead) *filesRead = std::move(access.read);
    return model;
}

} // namespace chiaro
