#include "chiaro/ao/prt.h"

#include "chiaro/ao/texel_bake.h"
#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace chiaro::glsl {
#include "common/sh.glsl"
} // namespace chiaro::glsl

namespace chiaro {

void PrtParams::validate() const {
    if (order != 3 && order != 4)
        throw ParameterError("order", fmt::format("must be 3 or 4 (got {})", order));
    if (samples < 1 || samples > 65536)
        throw ParameterError("samples", fmt::format("must be within 1..65536 (got {})", samples));
    if (bounces < 0 || bounces > 16)
        throw ParameterError("bounces", fmt::format("must be within 0..16 (got {})", bounces));
    if (bounces > 0 && !shadowed)
        throw ParameterError("bounces", "needs the shadowed transfer (light bounces off what "
                                        "occludes)");
    if (!(albedo >= 0.0f && albedo <= 1.0f)) throw ParameterError("albedo", "must be within 0..1");
    if (!(maxDistance > 0.0f)) throw ParameterError("max distance", "must be positive");
}

namespace {

constexpr int kRaysPerBatch = 1024; // as the AO tracer: Embree's stream path, L1/L2-sized

struct Workspace {
    std::vector<RTCRay> rays;
    std::vector<RTCRayHit> hits;
    std::vector<glm::vec3> directions;
};

/// Y_0 .. Y_{n-1} at d, added into `acc` times w.
inline void addBasis(float* acc, int n, glm::vec3 d, float w) {
    const glsl::Sh16Basis y = glsl::sh16Basis(d);
    const float v[16] = {y.a.x, y.a.y, y.a.z, y.a.w, y.b.x, y.b.y, y.b.z, y.b.w,
                         y.c.x, y.c.y, y.c.z, y.c.w, y.d.x, y.d.y, y.d.z, y.d.w};
    for (int i = 0; i < n; ++i) acc[i] += w * v[i];
}

} // namespace

namespace {

/// One pass of the transfer over `points` (seeded by `seeds`) into `out` (order² floats per
/// point): with `previous` null, the direct (shadowed or unshadowed) transfer; else one
/// bounce, gathering `previous` (order² floats per vertex of `mesh`) at the rays' hits.
void prtPass(const EmbreeScene& scene, const Mesh& mesh, const PrtParams& params,
             const AoRayGenerator& generator, std::span<const SurfacePoint> points,
             std::span<const std::uint32_t> seeds, const float* previous, float* out,
             ProgressBar* progress) {
    const int n = params.coefficients(), N = params.samples;
    const std::size_t stride = std::size_t(n);
    const std::size_t pointsPerBatch = std::size_t(std::max(1, kRaysPerBatch / N));
    const std::size_t batches = (points.size() + pointsPerBatch - 1) / pointsPerBatch;
    const bool bounce = previous != nullptr;
    tbb::enumerable_thread_specific<Workspace> workspaces;
    tbb::parallel_for(std::size_t(0), batches, [&](std::size_t b) {
        Workspace& ws = workspaces.local();
        const std::size_t p0 = b * pointsPerBatch,
                          p1 = std::min(points.size(), p0 + pointsPerBatch);
        const std::size_t count = (p1 - p0) * std::size_t(N);
        ws.rays.resize(count);
        ws.directions.resize(count);
        for (std::size_t i = p0; i < p1; ++i) {
            const std::size_t r = (i - p0) * std::size_t(N);
            generator.make(points[i], seeds[i], ws.rays.data() + r, ws.directions.data() + r);
        }
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        if (bounce) {
            ws.hits.resize(count);
            for (std::size_t r = 0; r < count; ++r) {
                ws.hits[r].ray = ws.rays[r];
                ws.hits[r].hit.geomID = RTC_INVALID_GEOMETRY_ID;
                ws.hits[r].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            }
            rtcIntersect1M(scene.get(), &context, ws.hits.data(), unsigned(count),
                           sizeof(RTCRayHit));
        } else if (params.shadowed) {
            rtcOccluded1M(scene.get(), &context, ws.rays.data(), unsigned(count), sizeof(RTCRay));
        }
        // Cosine-distributed rays: ∫ f cos dω ≈ (π/N) Σ f; a bounce adds ρ/π, so (ρ/N) Σ.
        const float direct = 3.14159265f / float(N), reflected = params.albedo / float(N);
        std::size_t r = 0;
        for (std::size_t i = p0; i < p1; ++i) {
            float acc[16] = {};
            for (int s = 0; s < N; ++s, ++r) {
                if (!bounce) {
                    // Embree sets tfar = -inf on an occluded ray.
                    if (!params.shadowed || ws.rays[r].tfar >= 0.0f)
                        addBasis(acc, n, ws.directions[r], direct);
                    continue;
                }
                const RTCHit& h = ws.hits[r].hit;
                if (h.geomID == RTC_INVALID_GEOMETRY_ID) continue;
                const glm::uvec3 t = mesh.triangles[h.primID];
                if (glm::dot(faceNormal(mesh, h.primID), ws.directions[r]) > 0.0f)
                    continue; // the back of a surface reflects nothing
                const float w0 = 1.0f - h.u - h.v;
                const float* a = previous + std::size_t(t.x) * stride;
                const float* bb = previous + std::size_t(t.y) * stride;
                const float* c = previous + std::size_t(t.z) * stride;
                for (int k = 0; k < n; ++k)
                    acc[k] += reflected * (w0 * a[k] + h.u * bb[k] + h.v * c[k]);
            }
            float* o = out + i * stride;
            for (int k = 0; k < n; ++k) o[k] = acc[k];
        }
        if (progress) progress->add(p1 - p0);
    });
}

/// The AO baker's rays for a PRT bake: the same samples, max distance and seed, so band 0 of
/// a shadowed bake is π · AO · Y0 of the AO bake.
AoParams aoRaysOf(const PrtParams& params) {
    AoParams rays;
    rays.samples = params.samples;
    rays.maxDistance = params.maxDistance;
    rays.seed = params.seed;
    return rays;
}

} // namespace

PrtBake bakePrt(const EmbreeScene& scene, const Mesh& mesh, const PrtParams& params,
                ProgressBar* progress) {
    params.validate();
    if (!mesh.hasNormals()) throw Error("PRT needs vertex normals");
    const auto start = std::chrono::steady_clock::now();
    const std::size_t V = mesh.vertexCount();
    const std::size_t stride = std::size_t(params.coefficients());
    const std::vector<std::uint32_t> ids = bakedVertices(mesh);
    std::vector<SurfacePoint> points;
    std::vector<std::uint32_t> seeds;
    const AoRayGenerator generator(aoRaysOf(params));
    for (std::uint32_t v : ids) {
        points.push_back({mesh.positions[v], mesh.normals[v], mesh.normals[v]});
        seeds.push_back(generator.seedOf(v));
    }
    if (progress) progress->setTotal(std::uint64_t(ids.size()) * std::uint64_t(1 + params.bounces));
    // Each pass per baked vertex, then scattered to the vertices' slots.
    std::vector<float> perPoint(ids.size() * stride);
    auto scatter = [&](std::vector<float>& dst) {
        dst.assign(V * stride, 0.0f);
        for (std::size_t i = 0; i < ids.size(); ++i)
            std::copy_n(perPoint.data() + i * stride, stride, dst.data() + ids[i] * stride);
    };
    PrtBake out;
    out.order = params.order;
    prtPass(scene, mesh, params, generator, points, seeds, nullptr, perPoint.data(), progress);
    scatter(out.transfer);
    // Bounce b gathers bounce b − 1 at the hits (pass 0: the direct transfer).
    std::vector<float> previous, current;
    for (int pass = 1; pass <= params.bounces; ++pass) {
        previous = pass == 1 ? out.transfer : std::move(current);
        prtPass(scene, mesh, params, generator, points, seeds, previous.data(), perPoint.data(),
                progress);
        scatter(current);
        if (pass == 1) out.direct = out.transfer;
        for (std::size_t k = 0; k < out.transfer.size(); ++k) out.transfer[k] += current[k];
    }
    const int traced = params.shadowed ? 1 + params.bounces : 0;
    out.stats.rays =
        std::uint64_t(ids.size()) * std::uint64_t(params.samples) * std::uint64_t(traced);
    out.stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

PrtMaps bakePrtMaps(const EmbreeScene& scene, const Mesh& mesh, const PrtParams& params,
                    const TexelBakeParams& texel, ProgressBar* progress) {
    params.validate();
    texel.validate();
    if (!mesh.hasNormals()) throw Error("PRT needs vertex normals");
    const auto start = std::chrono::steady_clock::now();
    const TexelPoints tp = rasteriseUvAtlas(mesh, texel.resolution);
    if (tp.points.empty())
        throw Error("the mesh's UVs cover no texel of the map (all UV triangles are degenerate "
                    "or outside [0,1])");
    const int n = params.coefficients();
    const std::size_t stride = std::size_t(n);
    const AoRayGenerator generator(aoRaysOf(params));
    std::vector<std::uint32_t> seeds(tp.points.size());
    for (std::size_t i = 0; i < seeds.size(); ++i) seeds[i] = generator.seedOf(tp.texels[i]);
    // With B bounces: the texels' direct transfer, plus one gather of the vertices' transfer
    // with B − 1 bounces (which holds bounces 0 .. B − 1: gathered, 1 .. B).
    PrtBake vertices;
    if (params.bounces > 0) {
        PrtParams v = params;
        v.bounces = params.bounces - 1;
        vertices = bakePrt(scene, mesh, v);
    }
    if (progress)
        progress->setTotal(std::uint64_t(tp.points.size()) * (params.bounces > 0 ? 2 : 1));
    std::vector<float> direct(tp.points.size() * stride), gathered;
    prtPass(scene, mesh, params, generator, tp.points, seeds, nullptr, direct.data(), progress);
    if (params.bounces > 0) {
        gathered.resize(direct.size());
        prtPass(scene, mesh, params, generator, tp.points, seeds, vertices.transfer.data(),
                gathered.data(), progress);
        for (std::size_t k = 0; k < direct.size(); ++k) direct[k] += gathered[k];
    }
    // One map per coefficient, each dilated as the AO maps are; texels beyond the islands and
    // their padding hold 0 (AO's maps hold 1 there: open).
    std::vector<std::uint8_t> inMap(std::size_t(tp.width) * std::size_t(tp.height), 0);
    for (std::uint32_t t : tp.texels) inMap[t] = 1;
    Image scratch(tp.width, tp.height, 1);
    dilate(scratch, inMap, texel.padding); // inMap: the islands and their padding
    PrtMaps maps;
    maps.order = params.order;
    maps.coveredTexels = tp.points.size();
    std::vector<float> one(tp.points.size());
    for (std::size_t k = 0; k < stride; ++k) {
        for (std::size_t i = 0; i < one.size(); ++i) one[i] = direct[i * stride + k];
        Image m = aoMapsFromPoints(tp, one, {}, {}, texel).ao;
        for (std::size_t i = 0; i < m.pixelCount(); ++i)
            if (!inMap[i]) m.data()[i] = 0.0f;
        maps.maps.push_back(std::move(m));
    }
    maps.stats.rays = std::uint64_t(tp.points.size()) * std::uint64_t(params.samples) *
                          std::uint64_t(params.shadowed ? 1 + (params.bounces > 0) : 0) +
                      vertices.stats.rays;
    maps.stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return maps;
}

} // namespace chiaro
