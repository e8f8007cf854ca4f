// The strict PLY reader (scene/ply_reader.h) on arbitrary bytes.
#include "chiaro/core/error.h"
#include "chiaro/scene/ply_reader.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto path = chiaro::fuzz::inputFile(data, size, ".ply");
    try {
        chiaro::readPly(path, std::size_t(1) << 20);
    } catch (const chiaro::Error&) {
    }
    return 0;
}
