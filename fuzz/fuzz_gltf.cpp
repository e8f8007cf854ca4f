// glTF reading and validation (scene/gltf_import.h) on arbitrary bytes: a .gltf's JSON or a
// whole .glb (told apart by the magic), external files looked up in an empty folder.
#include "chiaro/core/error.h"
#include "chiaro/scene/gltf_import.h"
#include "fuzz_input.h"

#include <filesystem>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const chiaro::fuzz::ScratchPath scratch(
        std::filesystem::temp_directory_path() /
        ("chiaro-fuzz-gltf-" + std::to_string(::getpid())));
    const std::filesystem::path& folder = scratch.path;
    std::filesystem::create_directories(folder);
    chiaro::GltfOptions options;
    options.maxTriangles = std::size_t(1) << 20;
    options.maxImagePixels = std::uint64_t(1) << 22;
    try {
        chiaro::loadGltfScene({data, size}, folder, "fuzz.gltf", options);
    } catch (const chiaro::Error&) {
    }
    return 0;
}
