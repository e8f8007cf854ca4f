// The CPU side of image-based lighting on a 2048x1024 environment (the size `chiaro env`
// meets most): the SH9 projection against the physical bound of reading the map once
// (memcpy of its bytes, measured in the same run), the cube resample and GGX prefiltering,
// the exact irradiance map, the DFG table, and the sky update (Preetham at the renderer's
// 512x256). Every row's x_memcpy is its time over a memcpy of the map's 25 MB measured in
// the same run: the bound of the SH9 projection, which reads the map once; the other steps
// are compute-bound (transcendentals and filtered samples per texel), and the ratio says how
// far from memory speed they are (the prefilter also counts its GGX samples per second).
#include "chiaro/env/cube_map.h"
#include "chiaro/env/environment.h"
#include "chiaro/env/prefilter.h"
#include "chiaro/env/sh9.h"
#include "chiaro/env/sky.h"

#include <benchmark/benchmark.h>
#include <chrono>
#include <cmath>
#include <cstring>
#include <malloc.h>
#include <vector>

using namespace chiaro;

namespace {

constexpr int kW = 2048, kH = 1024;

const Image& environment() {
    static const Image e = [] {
        Image img(kW, kH, 3);
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x)
                img.setRgb(x, y,
                           glm::vec3(1.0f + float((x * 13 + y * 7) % 97), float(y % 31),
                                     50.0f + float(x % 17)));
        return img;
    }();
    return e;
}

double g_memcpyMs = 0;

void BM_MemcpyMap(benchmark::State& state) {
    const std::size_t bytes = std::size_t(kW) * kH * 3 * sizeof(float);
    std::vector<char> dst(bytes);
    const char* src = reinterpret_cast<const char*>(environment().data());
    std::memcpy(dst.data(), src, bytes);
    const auto t0 = std::chrono::steady_clock::now();
    for (auto _ : state) {
        std::memcpy(dst.data(), src, bytes);
        benchmark::DoNotOptimize(dst.data());
    }
    g_memcpyMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
        double(state.iterations());
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(bytes));
}

void ratio(benchmark::State& state, std::chrono::steady_clock::time_point t0) {
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() /
        double(state.iterations());
    if (g_memcpyMs > 0) state.counters["x_memcpy"] = ms / g_memcpyMs;
}

void BM_ProjectSh9(benchmark::State& state) {
    const Image& e = environment();
    const auto t0 = std::chrono::steady_clock::now();
    for (auto _ : state) benchmark::DoNotOptimize(env::projectSh9(e));
    ratio(state, t0);
    state.SetBytesProcessed(std::int64_t(state.iterations()) * std::int64_t(kW) * kH * 12);
}

void BM_CubeAndPrefilter(benchmark::State& state) {
    env::PrefilterParams p;
    p.size = int(state.range(0));
    p.levels = 6;
    p.samples = 256;
    const auto t0 = std::chrono::steady_clock::now();
    for (auto _ : state) {
        const env::CubeMap cube = env::equirectToCube(environment(), p.size);
        benchmark::DoNotOptimize(env::prefilterGgx(cube, p));
    }
    ratio(state, t0);
    double texels = 0; // levels 1.. are sampled; level 0 is a copy
    for (int l = 1; l < p.levels; ++l) texels += 6.0 * double(p.size >> l) * double(p.size >> l);
    state.counters["samples_per_s"] = benchmark::Counter(
        texels * p.samples * double(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_IrradianceMap(benchmark::State& state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (auto _ : state) benchmark::DoNotOptimize(env::irradianceMap(environment(), 64));
    ratio(state, t0);
}

void BM_DfgTable(benchmark::State& state) {
    const auto t0 = std::chrono::steady_clock::now();
    for (auto _ : state) benchmark::DoNotOptimize(env::dfgTable(32, 1024));
    ratio(state, t0);
}

void BM_SkyUpdate(benchmark::State& state) {
    env::SkyParams p;
    float e = 5;
    const auto t0 = std::chrono::steady_clock::now();
    for (auto _ : state) {
        p.sunElevationDegrees = e;
        e = e >= 85 ? 5 : e + 1;
        benchmark::DoNotOptimize(env::skyEquirect(p, 512, false));
    }
    ratio(state, t0);
}

} // namespace

BENCHMARK(BM_MemcpyMap)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);
BENCHMARK(BM_ProjectSh9)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);
BENCHMARK(BM_CubeAndPrefilter)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_IrradianceMap)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_DfgTable)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SkyUpdate)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(0.5);

int main(int argc, char** argv) {
    mallopt(M_MMAP_THRESHOLD, 32 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    benchmark::Initialize(&argc, argv);
    benchmark::AddCustomContext("environment", "2048x1024 float RGB, synthetic");
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
