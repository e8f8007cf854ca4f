#include "chiaro/ao/prt.h"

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

PrtBake bakePrt(const EmbreeScene& scene, const Mesh& mesh, const PrtParams& params,
                ProgressBar* progress) {
    params.validate();
    if (!mesh.hasNormals()) throw Error("PRT needs vertex normals");
    const auto start = std::chrono::steady_clock::now();
    const std::size_t V = mesh.vertexCount();
    const int n = params.coefficients(), N = params.samples;
    const std::size_t stride = std::size_t(n);

    const std::vector<std::uint32_t> ids = bakedVertices(mesh);

    AoParams rays;
    rays.samples = N;
    rays.maxDistance = params.maxDistance;
    rays.seed = params.seed;
    const AoRayGenerator generator(rays);
    const std::size_t pointsPerBatch = std::size_t(std::max(1, kRaysPerBatch / N));
    const std::size_t batches = (ids.size() + pointsPerBatch - 1) / pointsPerBatch;
    if (progress) progress->setTotal(std::uint64_t(ids.size()) * std::uint64_t(1 + params.bounces));

    PrtBake out;
    out.order = params.order;
    out.transfer.assign(V * stride, 0.0f);
    std::vector<float> previous, current;
    tbb::enumerable_thread_specific<Workspace> workspaces;
    // Pass 0: the direct transfer (rtcOccluded1M, or no rays when unshadowed). Pass b > 0:
    // the same rays again with rtcIntersect1M, gathering pass b-1's transfer at the hits.
    for (int pass = 0; pass <= params.bounces; ++pass) {
        std::vector<float>& dst = pass == 0 ? out.transfer : current;
        if (pass > 0) {
            previous = pass == 1 ? out.transfer : std::move(current);
            current.assign(V * stride, 0.0f);
        }
        const bool bounce = pass > 0;
        tbb::parallel_for(std::size_t(0), batches, [&](std::size_t b) {
            Workspace& ws = workspaces.local();
            const std::size_t p0 = b * pointsPerBatch,
                              p1 = std::min(ids.size(), p0 + pointsPerBatch);
            const std::size_t count = (p1 - p0) * std::size_t(N);
            ws.rays.resize(count);
            ws.directions.resize(count);
            for (std::size_t i = p0; i < p1; ++i) {
                const std::uint32_t v = ids[i];
                const SurfacePoint sp{mesh.positions[v], mesh.normals[v], mesh.normals[v]};
                const std::size_t r = (i - p0) * std::size_t(N);
                generator.make(sp, generator.seedOf(v), ws.rays.data() + r,
                               ws.directions.data() + r);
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
                rtcOccluded1M(scene.get(), &context, ws.rays.data(), unsigned(count),
                              sizeof(RTCRay));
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
                    const float* a = previous.data() + std::size_t(t.x) * stride;
                    const float* bb = previous.data() + std::size_t(t.y) * stride;
                    const float* c = previous.data() + std::size_t(t.z) * stride;
                    for (int k = 0; k < n; ++k)
                        acc[k] += reflected * (w0 * a[k] + h.u * bb[k] + h.v * c[k]);
                }
                float* o = dst.data() + std::size_t(ids[i]) * stride;
                for (int k = 0; k < n; ++k) o[k] = acc[k];
            }
            if (progress) progress->add(p1 - p0);
        });
        if (pass > 0) {
            if (pass == 1) out.direct = out.transfer;
            for (std::size_t k = 0; k < out.transfer.size(); ++k) out.transfer[k] += current[k];
        }
    }
    const int traced = params.shadowed ? 1 + params.bounces : 0;
    out.stats.rays = std::uint64_t(ids.size()) * std::uint64_t(N) * std::uint64_t(traced);
    out.stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

} // namespace chiaro
