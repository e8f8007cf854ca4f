// Bakes per-vertex ray-traced ambient occlusion of a mesh through chiaro's public API and
// prints its mean and range: bake_ao mesh.obj [samples]
#include "chiaro/ao/embree.h"
#include "chiaro/ao/raytraced.h"
#include "chiaro/scene/mesh_import.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <numeric>

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s MESH [SAMPLES]\n", argv[0]);
        return 1;
    }
    try {
        const chiaro::Mesh mesh = chiaro::importMesh(argv[1], {});
        chiaro::AoParams params;
        params.samples = argc > 2 ? std::atoi(argv[2]) : 64;
        params.maxDistance = chiaro::localAoDistance(mesh.bounds());
        const chiaro::EmbreeDevice device;
        const chiaro::EmbreeScene scene(device, mesh);
        const chiaro::VertexAo ao = chiaro::bakeVertexAo(scene, mesh, params, false);
        const auto [lo, hi] = std::minmax_element(ao.ao.begin(), ao.ao.end());
        const double mean = std::accumulate(ao.ao.begin(), ao.ao.end(), 0.0) / double(ao.ao.size());
        std::printf("%s: %zu vertices, AO mean %.3f, min %.3f, max %.3f (%.1f Mrays/s)\n", argv[1],
                    ao.ao.size(), mean, *lo, *hi, ao.stats.mraysPerSecond());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bake_ao: %s\n", e.what());
        return 2;
    }
}
