// Camera paths (scene/camera_path.h): the JSON of `render --camera-path`.
#include "chiaro/core/error.h"
#include "chiaro/scene/camera_path.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto path = chiaro::fuzz::inputFile(data, size, ".json");
    try {
        chiaro::loadCameraPath(path);
    } catch (const chiaro::Error&) {
    }
    return 0;
}
