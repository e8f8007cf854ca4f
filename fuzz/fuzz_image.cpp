// Image reading (io/image_io.h: chiaro's own PFM, PNG and EXR readers, OpenImageIO for the
// rest, behind chiaro's checks) of one format, chosen by the extension the build gives
// (CHIARO_FUZZ_EXT: ".pfm" for fuzz_pfm, ".hdr", ".exr", ".png").
#include "chiaro/core/error.h"
#include "chiaro/io/image_io.h"
#include "fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const auto path = chiaro::fuzz::inputFile(data, size, CHIARO_FUZZ_EXT);
    try {
        chiaro::ReadOptions options;
        options.maxPixels = std::uint64_t(1) << 22;
        chiaro::readImage(path, options);
    } catch (const chiaro::Error&) {
    }
    return 0;
}
