// Flying Edges and the NRRD reader against their bounds, in one run, on a file that VTK
// reads too (bench/volume.sh puts them side by side):
//   volume_bench iso FILE VALUE [THREADS] [REPEATS]: extraction time (best, median) next to
//     a memcpy of the samples (a physical floor: every sample is read once) and to the
//     first pass alone (the classification every marching-cubes variant needs), and each
//     ambiguity rule's time (classic, asymptotic, mc33);
//   volume_bench read FILE.nrrd [REPEATS]: readNrrd of a gzip file next to zlib inflating
//     the same stream into a buffer (the floor: inflate is serial) and the samples' memcpy.
// Prints one JSON line.
#include "chiaro/volume/isosurface.h"
#include "chiaro/volume/volume_io.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <vector>
#include <zlib.h>

using namespace chiaro;
using Clock = std::chrono::steady_clock;

namespace {

template <class F>
std::vector<double> timeIt(int repeats, F&& f) {
    std::vector<double> ms;
    for (int r = 0; r < repeats; ++r) {
        const auto t0 = Clock::now();
        f();
        ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    return ms;
}

int iso(const std::string& file, float value, int threads, int repeats) {
    const Volume v = readVolume(file);
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    IsosurfaceStats stats;
    Mesh mesh;
    // Timed without the statistics (their area is a further pass over the triangles);
    // then once with them, for the counts and the passes' times.
    const auto ms = timeIt(repeats, [&] { mesh = extractIsosurface(v, {value}); });
    // The face and interior rules' cost over the classic table (the same passes).
    nlohmann::json topologies = nlohmann::json::object();
    for (const auto& [topology, name] : kIsoTopologyNames) {
        std::size_t triangles = 0;
        const auto t = timeIt(repeats, [&] {
            mesh = extractIsosurface(v, {value, topology});
            triangles = mesh.triangleCount();
        });
        topologies[std::string(name)] = {{"best_ms", t.front()}, {"triangles", triangles}};
    }
    IsosurfaceStats best;
    for (int r = 0; r < repeats; ++r) {
        mesh = extractIsosurface(v, {value}, &stats);
        if (best.seconds == 0 || stats.seconds < best.seconds) best = stats;
    }
    // Bound 1: memcpy of the samples, split over the threads as the passes are.
    std::vector<float> copy(v.values.size());
    const auto memcpyMs = timeIt(repeats, [&] {
        const std::size_t chunk = 1 << 20;
        tbb::parallel_for(std::size_t(0), (copy.size() + chunk - 1) / chunk, [&](std::size_t c) {
            const std::size_t b = c * chunk, e = std::min(copy.size(), b + chunk);
            std::memcpy(copy.data() + b, v.values.data() + b, (e - b) * sizeof(float));
        });
    });
    // Bound 2: the classification alone (read each float, write a byte: value ≥ iso).
    std::vector<std::uint8_t> inside(v.values.size());
    const auto classifyMs = timeIt(repeats, [&] {
        const std::size_t chunk = 1 << 16;
        tbb::parallel_for(std::size_t(0), (inside.size() + chunk - 1) / chunk, [&](std::size_t c) {
            const std::size_t b = c * chunk, e = std::min(inside.size(), b + chunk);
            const float* __restrict in = v.values.data();
            std::uint8_t* __restrict out = inside.data();
            for (std::size_t i = b; i < e; ++i) out[i] = in[i] >= value;
        });
    });
    const nlohmann::json j = {{"file", file},
                              {"sizes", {v.size.x, v.size.y, v.size.z}},
                              {"threads", threads},
                              {"triangles", stats.triangles},
                              {"vertices", stats.vertices},
                              {"area", stats.area},
                              {"best_ms", ms.front()},
                              {"median_ms", ms[ms.size() / 2]},
                              {"memcpy_ms", memcpyMs.front()},
                              {"classify_ms", classifyMs.front()},
                              {"topologies", topologies},
                              {"passes_ms",
                               {{"classify", best.classifySeconds * 1e3},
                                {"count", best.countSeconds * 1e3},
                                {"allocate", best.allocateSeconds * 1e3},
                                {"vertices", best.verticesSeconds * 1e3},
                                {"triangles", best.trianglesSeconds * 1e3}}}};
    std::printf("%s\n", j.dump().c_str());
    return 0;
}

int read(const std::string& file, int repeats) {
    std::ifstream in(file, std::ios::binary);
    const std::string bytes{std::istreambuf_iterator<char>(in), {}};
    const auto at = bytes.find("\n\n");
    if (at == std::string::npos || bytes.find("encoding: gzip") == std::string::npos) {
        std::fprintf(stderr, "volume_bench read: %s is not an attached gzip NRRD\n", file.c_str());
        return 2;
    }
    Volume v;
    const auto readMs = timeIt(repeats, [&] { v = readNrrd(file); });
    const std::size_t rawBytes = v.voxelCount() * voxelBytes(v.storedType);
    std::vector<unsigned char> out(rawBytes);
    const auto inflateMs = timeIt(repeats, [&] {
        z_stream z{};
        inflateInit2(&z, 15 + 32);
        z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data() + at + 2));
        z.avail_in = uInt(bytes.size() - at - 2);
        z.next_out = out.data();
        z.avail_out = uInt(out.size());
        inflate(&z, Z_FINISH);
        inflateEnd(&z);
    });
    const nlohmann::json j = {{"file", file},
                              {"compressed_mb", double(bytes.size()) / 1e6},
                              {"raw_mb", double(rawBytes) / 1e6},
                              {"read_ms", readMs.front()},
                              {"zlib_inflate_ms", inflateMs.front()}};
    std::printf("%s\n", j.dump().c_str());
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    try {
        const std::string mode = argc > 1 ? argv[1] : "";
        if (mode == "iso" && argc >= 4)
            return iso(argv[2], std::stof(argv[3]), argc > 4 ? std::stoi(argv[4]) : 1,
                       argc > 5 ? std::stoi(argv[5]) : 5);
        if (mode == "read" && argc >= 3) return read(argv[2], argc > 3 ? std::stoi(argv[3]) : 3);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "volume_bench: %s\n", e.what());
        return 2;
    }
    std::fprintf(stderr, "usage: volume_bench iso FILE VALUE [THREADS] [REPEATS] | read FILE.nrrd "
                         "[REPEATS]\n");
    return 1;
}
