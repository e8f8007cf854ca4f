// Ray-traced AO throughput against raw Embree, in the same run.
//
// Mesh: a displaced sphere on a plane, ≥ 1M triangles (generated). Points: every 4th
// vertex; 16 rays each, max distance 0.5 scene units. Each iteration traces the same rays
// twice, interleaved so both see the same machine state:
//   bare   — the rays made once up front, copied into a batch buffer and traced with
//            rtcOccluded1M in parallel batches: Embree's cost and nothing else;
//   chiaro — AoTracer::trace: ray generation (scrambled Sobol, frames, offsets),
//            tracing and accumulation of AO and bent normals.
// Reported: Mrays/s of each, chiaro / bare, and for the thread-count rows the speed-up
// over one thread. BVH build time (MEDIUM quality, both threads) is its own row.
#include "chiaro/ao/disks.h"
#include "chiaro/ao/prt.h"
#include "chiaro/ao/raytraced.h"
#include "chiaro/scene/procedural.h"

#include <benchmark/benchmark.h>
#include <chrono>
#include <cstring>
#include <map>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

using namespace chiaro;

namespace {

constexpr std::size_t kTriangles = std::size_t(1) << 20; // ≥ 1M
constexpr int kSamples = 16;
constexpr float kRadius = 0.5f;

struct Fixture {
    Mesh mesh = makeBumpySphereOnPlane(kTriangles);
    EmbreeDevice device;
    EmbreeScene scene{device, mesh};
    AoParams params;
    std::vector<SurfacePoint> points;
    std::vector<RTCRay> rays; // the rays chiaro traces, made once
    Fixture() {
        params.samples = kSamples;
        params.maxDistance = kRadius;
        for (std::size_t v = 0; v < mesh.vertexCount(); v += 4)
            points.push_back({mesh.positions[v], mesh.normals[v], mesh.normals[v]});
        rays.resize(points.size() * kSamples);
        const AoRayGenerator generator(params);
        for (std::size_t i = 0; i < points.size(); ++i)
            generator.make(points[i], generator.seedOf(std::uint32_t(i)),
                           rays.data() + i * kSamples);
    }
};

Fixture& fixture() {
    static Fixture f;
    return f;
}

double bareLoop(const Fixture& f) {
    constexpr std::size_t kBatch = 1024;
    const std::size_t n = f.rays.size();
    const auto t0 = std::chrono::steady_clock::now();
    tbb::parallel_for(std::size_t(0), (n + kBatch - 1) / kBatch, [&](std::size_t b) {
        RTCRay batch[kBatch];
        const std::size_t r0 = b * kBatch, count = std::min(kBatch, n - r0);
        std::memcpy(batch, f.rays.data() + r0, count * sizeof(RTCRay)); // tfar is overwritten
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        rtcOccluded1M(f.scene.get(), &context, batch, unsigned(count), sizeof(RTCRay));
        benchmark::DoNotOptimize(batch[0].tfar);
    });
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double chiaroTrace(const Fixture& f, std::vector<float>& ao, std::vector<glm::vec3>& bent) {
    const auto t0 = std::chrono::steady_clock::now();
    AoTracer(f.scene, f.params).trace(f.points, ao, bent);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::map<int, double> g_chiaroMrays; // per thread count, for the speed-up column

void BM_AoVersusBareEmbree(benchmark::State& state) {
    const int threads = int(state.range(0));
    Fixture& f = fixture();
    std::vector<float> ao(f.points.size());
    std::vector<glm::vec3> bent(f.points.size());
    tbb::task_arena arena(threads);
    double bare = 0, ours = 0;
    arena.execute([&] {
        bareLoop(f); // warm caches and pages
        chiaroTrace(f, ao, bent);
    });
    for (auto _ : state) {
        double b = 0, c = 0;
        arena.execute([&] {
            b = bareLoop(f);
            c = chiaroTrace(f, ao, bent);
        });
        bare += b;
        ours += c;
        state.SetIterationTime(c);
    }
    const double rays = double(f.rays.size()) * double(state.iterations());
    const double oursMrays = rays / ours * 1e-6;
    state.counters["bare_Mrays/s"] = rays / bare * 1e-6;
    state.counters["chiaro_Mrays/s"] = oursMrays;
    state.counters["chiaro/bare"] = bare / ours;
    g_chiaroMrays[threads] = oursMrays;
    if (g_chiaroMrays.count(1)) state.counters["speedup_vs_1"] = oursMrays / g_chiaroMrays[1];
    state.counters["rays"] = double(f.rays.size());
    state.counters["triangles"] = double(f.mesh.triangleCount());
}
BENCHMARK(BM_AoVersusBareEmbree)
    ->Arg(1)
    ->Arg(2)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->MinTime(1.0);

// The PRT bake (chiaro/ao/prt.h) against bare Embree on the same rays, in the same run: the
// bake adds the SH basis per ray (9 or 16 terms) and the per-vertex sums to what the AO
// tracer does. A quarter-size mesh (262k triangles) so that every vertex's rays fit in
// memory up front for the bare loop; 16 rays per vertex, max distance 0.5.
struct PrtFixture {
    Mesh mesh = makeBumpySphereOnPlane(kTriangles / 4);
    EmbreeDevice device;
    EmbreeScene scene{device, mesh};
    std::vector<RTCRay> rays;
    PrtFixture() {
        AoParams p;
        p.samples = kSamples;
        p.maxDistance = kRadius;
        const AoRayGenerator generator(p);
        rays.resize(mesh.vertexCount() * kSamples);
        for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
            generator.make({mesh.positions[v], mesh.normals[v], mesh.normals[v]},
                           generator.seedOf(std::uint32_t(v)), rays.data() + v * kSamples);
    }
};

void BM_PrtVersusBareEmbree(benchmark::State& state) {
    static PrtFixture f;
    PrtParams params;
    params.order = int(state.range(0));
    params.samples = kSamples;
    params.maxDistance = kRadius;
    auto bareTime = [&] {
        constexpr std::size_t kBatch = 1024;
        const auto t0 = std::chrono::steady_clock::now();
        tbb::parallel_for(
            std::size_t(0), (f.rays.size() + kBatch - 1) / kBatch, [&](std::size_t b) {
                RTCRay batch[kBatch];
                const std::size_t r0 = b * kBatch, count = std::min(kBatch, f.rays.size() - r0);
                std::memcpy(batch, f.rays.data() + r0, count * sizeof(RTCRay));
                RTCIntersectContext context;
                rtcInitIntersectContext(&context);
                rtcOccluded1M(f.scene.get(), &context, batch, unsigned(count), sizeof(RTCRay));
                benchmark::DoNotOptimize(batch[0].tfar);
            });
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    bakePrt(f.scene, f.mesh, params); // warm
    double bareSum = 0, ours = 0;
    for (auto _ : state) {
        const double b = bareTime();
        const auto t0 = std::chrono::steady_clock::now();
        const PrtBake bake = bakePrt(f.scene, f.mesh, params);
        benchmark::DoNotOptimize(bake.transfer.data());
        const double c =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        bareSum += b;
        ours += c;
        state.SetIterationTime(c);
    }
    const double rays = double(f.rays.size()) * double(state.iterations());
    state.counters["bare_Mrays/s"] = rays / bareSum * 1e-6;
    state.counters["chiaro_Mrays/s"] = rays / ours * 1e-6;
    state.counters["chiaro/bare"] = bareSum / ours;
    state.counters["vertices"] = double(f.mesh.vertexCount());
}
BENCHMARK(BM_PrtVersusBareEmbree)
    ->Arg(3)
    ->Arg(4)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->MinTime(1.0);

// Ray generation alone (one thread): what chiaro adds per ray before Embree sees it.
void BM_RayGeneration(benchmark::State& state) {
    Fixture& f = fixture();
    const AoRayGenerator generator(f.params);
    std::vector<RTCRay> rays(kSamples);
    std::vector<glm::vec3> directions(kSamples);
    std::size_t i = 0;
    for (auto _ : state) {
        generator.make(f.points[i], generator.seedOf(std::uint32_t(i)), rays.data(),
                       directions.data());
        benchmark::DoNotOptimize(rays.data());
        i = (i + 1) % f.points.size();
    }
    state.counters["s/ray"] = benchmark::Counter(
        kSamples, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_RayGeneration)->Unit(benchmark::kNanosecond)->MinTime(0.5);

void BM_BvhBuild(benchmark::State& state) {
    Fixture& f = fixture();
    for (auto _ : state) {
        EmbreeScene scene(f.device, f.mesh);
        benchmark::DoNotOptimize(scene.get());
    }
    state.counters["triangles"] = double(f.mesh.triangleCount());
}
BENCHMARK(BM_BvhBuild)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

// Disk AO (Bunnell) on an evenly tessellated torus: the O(n²) brute force against the tree
// (the defaults: epsilon 8, 1 pass; the goal: the tree ≥ 20× the brute force at 100k
// vertices).
// No memory bound applies: both are compute-bound (n² or n log n disk terms over data that
// fits in cache). Time per evaluation for 1k to 351k vertices (the tree's build
// included). The brute force stops at 22k vertices (7 s there on the 2-core VM; at 88k it
// took 114 s, against 2.9 s for the tree: docs/performance.md).
enum class DiskBench { Brute, Tree, TriangleLeaves };
void BM_DiskAo(benchmark::State& state, DiskBench kind) {
    const int segments = int(state.range(0));
    const Mesh mesh = makeTorus({0, 0, 0}, 2.0f, 0.7f, segments);
    const DiskElements e = diskElements(mesh);
    const DiskAoParams params;
    const bool hierarchy = kind == DiskBench::Tree;
    for (auto _ : state) {
        if (kind == DiskBench::TriangleLeaves) {
            benchmark::DoNotOptimize(diskAoTriangles(mesh, params).data());
        } else if (hierarchy) {
            const DiskTree tree = buildDiskTree(e);
            benchmark::DoNotOptimize(diskAoHierarchy(e, tree, params).data());
        } else {
            benchmark::DoNotOptimize(diskAoBruteForce(e, params).data());
        }
    }
    state.counters["vertices"] = double(e.size());
    state.counters["ns_per_vertex"] =
        benchmark::Counter(double(e.size()) * double(state.iterations()),
                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_DiskAo, brute, DiskBench::Brute)
    ->Arg(64)
    ->Arg(128)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);
BENCHMARK_CAPTURE(BM_DiskAo, hierarchy, DiskBench::Tree)
    ->Arg(64)
    ->Arg(128)
    ->Arg(256)
    ->Arg(512)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.5);
// The high-quality preset: the tree over the triangles (twice the elements), exact leaves.
BENCHMARK_CAPTURE(BM_DiskAo, triangle_leaves, DiskBench::TriangleLeaves)
    ->Arg(64)
    ->Arg(256)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.5);

} // namespace

// A deforming mesh's tree per pose: rebuilt (median splits, O(n log n)) or refitted (the
// same splits, every node recomputed bottom up, O(n)), the elements (diskElements, O(n))
// included in both: what bounds the frame rate of --ao disks-gpu at 100k vertices, where the
// GPU walks the tree. The physical bound, in the same run: memcpy of the bytes a pose's
// elements read and write (positions and triangles in, positions, normals and areas out).
enum class TreeUpdate { Memcpy, Elements, Build, Refit };
void BM_DiskTreeUpdate(benchmark::State& state, TreeUpdate kind) {
    const Mesh mesh = makeTorus({0, 0, 0}, 2.0f, 0.7f, int(state.range(0)));
    DiskTree tree = buildDiskTree(diskElements(mesh));
    const std::size_t n = mesh.vertexCount();
    const std::size_t in = n * sizeof(glm::vec3) + mesh.triangleCount() * sizeof(glm::uvec3);
    const std::size_t bytes = in + n * (2 * sizeof(glm::vec3) + sizeof(float));
    std::vector<std::uint8_t> src(bytes, 1), dst(bytes);
    for (auto _ : state) {
        if (kind == TreeUpdate::Memcpy) {
            std::memcpy(dst.data(), src.data(), bytes);
            benchmark::DoNotOptimize(dst.data());
            continue;
        }
        const DiskElements e = diskElements(mesh);
        if (kind == TreeUpdate::Build) tree = buildDiskTree(e);
        if (kind == TreeUpdate::Refit) refitDiskTree(tree, e);
        benchmark::DoNotOptimize(tree.nodes.data());
    }
    state.counters["vertices"] = double(n);
    state.counters["bytes"] = double(bytes);
}
BENCHMARK_CAPTURE(BM_DiskTreeUpdate, memcpy, TreeUpdate::Memcpy)
    ->Arg(512)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.3);
BENCHMARK_CAPTURE(BM_DiskTreeUpdate, elements, TreeUpdate::Elements)
    ->Arg(512)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.3);
BENCHMARK_CAPTURE(BM_DiskTreeUpdate, build, TreeUpdate::Build)
    ->Arg(512)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.3);
BENCHMARK_CAPTURE(BM_DiskTreeUpdate, refit, TreeUpdate::Refit)
    ->Arg(512)
    ->Arg(1024)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(0.3);

BENCHMARK_MAIN();
