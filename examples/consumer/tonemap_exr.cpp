// Tone-maps an HDR image with Reinhard 2002 (automatic key and white) through chiaro's
// public API and writes an sRGB PNG: tonemap_exr in.exr out.png
#include "chiaro/core/error.h"
#include "chiaro/io/image_io.h"
#include "chiaro/tonemap/operators.h"

#include <cstdio>

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s IN.exr OUT.png\n", argv[0]);
        return 1;
    }
    try {
        const chiaro::Image scene = chiaro::readImage(argv[1]);
        const chiaro::ToneMapResult r =
            chiaro::toneMap(scene, chiaro::Operator::Reinhard, chiaro::ToneMapSettings{});
        chiaro::writeImage(argv[2], r.display);
        std::printf("%s: %dx%d, log-average %.4g, key %.3g -> %s\n", argv[1], scene.width(),
                    scene.height(), r.stats.logAverage, r.parameters.value("key", 0.0), argv[2]);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "tonemap_exr: %s\n", e.what());
        return 2;
    }
}
