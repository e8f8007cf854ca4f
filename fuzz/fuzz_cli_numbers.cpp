// The command line's number, list, vector and size parsers (apps/chiaro/cli_util.h).
#include "chiaro/core/error.h"
#include "cli_util.h"

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string s(reinterpret_cast<const char*>(data), size);
    using namespace chiaro::cli;
    for (int which = 0; which < 4; ++which) {
        try {
            if (which == 0) parseNumber("--x", s);
            if (which == 1) parseList("--x", s);
            if (which == 2) parseVec3("--x", s);
            if (which == 3) parseSize("--x", s);
        } catch (const chiaro::Error&) {
        }
    }
    return 0;
}
