#include "chiaro/ao/raytraced.h"

#include "chiaro/ao/ray_offset.h"
#include "chiaro/ao/sampling.h"
#include "chiaro/core/error.h"

#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <stdexcept>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace chiaro {

void AoParams::validate() const {
    if (samples < 1 || samples > 65536)
        throw ParameterError("samples", fmt::format("must be within 1..65536 (got {})", samples));
    if (!(maxDistance > 0.0f))
        throw ParameterError("max distance", "must be positive (or infinite)");
    if (falloff != AoFalloff::None && !std::isfinite(maxDistance))
        throw ParameterError("falloff", "needs a finite max distance");
}

float localAoDistance(const Bounds& bounds) {
    return 0.1f * bounds.radius();
}

float defaultAoRadius(const Bounds& subject, bool unitsAreMetres) {
    const float local = localAoDistance(subject);
    return unitsAreMetres ? std::min(0.5f, local) : local;
}

AoTracer::AoTracer(const EmbreeScene& scene, const AoParams& params)
    : m_scene(scene), m_params(params) {
    m_params.validate();
}

namespace {

// Rays per rtcOccluded1M call: enough for Embree's stream path to regroup them, few
// enough to stay in L1/L2.
constexpr int kRaysPerBatch = 1024;

struct Workspace {
    std::vector<RTCRay> rays;
    std::vector<RTCRayHit> hits;
    std::vector<glm::vec3> directions;
};

} // namespace

AoStats AoTracer::trace(std::span<const SurfacePoint> points, std::span<float> ao,
                        std::span<glm::vec3> bent, std::span<const std::uint32_t> seeds,
                        ProgressBar* progress, const AoIrradiance* irradiance) const {
    if (ao.size() != points.size() || (!bent.empty() && bent.size() != points.size()) ||
        (!seeds.empty() && seeds.size() != points.size()) ||
        (irradiance && irradiance->out.size() != points.size()))
        throw std::invalid_argument("AoTracer::trace: output and seed spans must match the points");
    const bool wantLight = irradiance != nullptr;
    const auto start = std::chrono::steady_clock::now();
    const int n = m_params.samples;
    const bool wantBent = !bent.empty();
    const bool wantDirections = wantBent || irradiance != nullptr;
    const bool needDistance = m_params.falloff != AoFalloff::None;
    const float tFar = m_params.maxDistance;
    const float invR = std::isfinite(tFar) ? 1.0f / tFar : 0.0f;
    const std::size_t pointsPerBatch = std::size_t(std::max(1, kRaysPerBatch / n));
    const std::size_t batches = (points.size() + pointsPerBatch - 1) / pointsPerBatch;
    RTCScene scene = m_scene.get();
    if (progress) progress->setTotal(points.size());

    const AoRayGenerator generator(m_params);
    tbb::enumerable_thread_specific<Workspace> workspaces;
    tbb::parallel_for(std::size_t(0), batches, [&](std::size_t b) {
        Workspace& ws = workspaces.local();
        const std::size_t p0 = b * pointsPerBatch,
                          p1 = std::min(points.size(), p0 + pointsPerBatch);
        const std::size_t count = (p1 - p0) * std::size_t(n);
        // With a falloff, rays are made in `rays` (one point at a time) and copied into
        // the ray-hit records rtcIntersect1M needs.
        ws.rays.resize(needDistance ? std::size_t(n) : count);
        if (needDistance) ws.hits.resize(count);
        if (wantDirections) ws.directions.resize(count);

        for (std::size_t i = p0; i < p1; ++i) {
            const std::size_t r = (i - p0) * std::size_t(n);
            const std::uint32_t seed =
                generator.seedOf(seeds.empty() ? std::uint32_t(i) : seeds[i]);
            if (needDistance) {
                generator.make(points[i], seed, ws.rays.data(),
                               wantDirections ? ws.directions.data() + r : nullptr);
                for (int s = 0; s < n; ++s) {
                    ws.hits[r + std::size_t(s)].ray = ws.rays[std::size_t(s)];
                    ws.hits[r + std::size_t(s)].hit.geomID = RTC_INVALID_GEOMETRY_ID;
                    ws.hits[r + std::size_t(s)].hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
                }
            } else {
                generator.make(points[i], seed, ws.rays.data() + r,
                               wantDirections ? ws.directions.data() + r : nullptr);
            }
        }

        RTCIntersectContext context;
        rtcInitIntersectContext(&context); // incoherent: hemisphere rays scatter
        if (needDistance)
            rtcIntersect1M(scene, &context, ws.hits.data(), unsigned(count), sizeof(RTCRayHit));
        else
            rtcOccluded1M(scene, &context, ws.rays.data(), unsigned(count), sizeof(RTCRay));

        std::size_t r = 0;
        for (std::size_t i = p0; i < p1; ++i) {
            float occlusion = 0.0f;
            glm::vec3 open(0.0f), light(0.0f);
            for (int s = 0; s < n; ++s, ++r) {
                float w; // this ray's occlusion in [0, 1]
                if (!needDistance) {
                    w = ws.rays[r].tfar < 0.0f ? 1.0f : 0.0f; // Embree sets tfar = −inf on a hit
                } else if (ws.hits[r].hit.geomID == RTC_INVALID_GEOMETRY_ID) {
                    w = 0.0f;
                } else {
                    const float x = std::min(1.0f, ws.hits[r].ray.tfar * invR);
                    w = m_params.falloff == AoFalloff::Linear ? 1.0f - x : 1.0f - x * x;
                }
                occlusion += w;
                if (wantBent) open += (1.0f - w) * ws.directions[r];
                if (wantLight && w < 1.0f)
                    light += (1.0f - w) * irradiance->radiance(ws.directions[r]);
            }
            ao[i] = 1.0f - occlusion / float(n);
            // Cosine-distributed directions: E = ∫ L V cos dω ≈ (π / N) Σ L V.
            if (wantLight) irradiance->out[i] = light * (3.14159265f / float(n));
            if (wantBent) {
                const float l = glm::length(open);
                bent[i] = l > 0.0f ? open / l : points[i].normal;
            }
        }
        if (progress) progress->add(p1 - p0);
    });

    AoStats stats;
    stats.rays = std::uint64_t(points.size()) * std::uint64_t(n);
    stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

AoRayGenerator::AoRayGenerator(const AoParams& params) : m_params(params) {
    m_reversedSobol1.resize(std::size_t(std::max(params.samples, 0)));
    for (std::size_t s = 0; s < m_reversedSobol1.size(); ++s)
        m_reversedSobol1[s] = glsl::bitfieldReverse(glsl::sobolDim1(std::uint32_t(s)));
}

std::uint32_t AoRayGenerator::seedOf(std::uint32_t index) const {
    return hashCombine(m_params.seed, index);
}

void AoRayGenerator::make(const SurfacePoint& sp, std::uint32_t seed, RTCRay* rays,
                          glm::vec3* directions) const {
    const glm::mat3 frame = frameAround(sp.normal);
    const glm::vec3 origin = offsetRayOrigin(sp.position, sp.geometricNormal);
    const glm::uvec2 sobol = glsl::sobolSeeds(seed);
    const bool useSobol = m_params.sampler == AoSampler::Sobol;
    for (int s = 0; s < m_params.samples; ++s) {
        const auto i = std::uint32_t(s);
        const glm::vec2 u = useSobol ? glsl::scrambledSobol2Reversed(i, m_reversedSobol1[i], sobol)
                                     : random2(i, seed);
        glm::vec3 d = frame * cosineHemisphere(u);
        const float below = glm::dot(d, sp.geometricNormal);
        if (below < 0.0f) d -= 2.0f * below * sp.geometricNormal; // mirror above the surface
        if (directions) directions[s] = d;
        RTCRay& ray = rays[s];
        ray.org_x = origin.x;
        ray.org_y = origin.y;
        ray.org_z = origin.z;
        ray.tnear = 0.0f;
        ray.dir_x = d.x;
        ray.dir_y = d.y;
        ray.dir_z = d.z;
        ray.time = 0.0f;
        ray.tfar = m_params.maxDistance;
        ray.mask = 0xFFFFFFFFu;
        ray.id = unsigned(s);
        ray.flags = 0;
    }
}

std::vector<std::uint32_t> bakedVertices(const Mesh& mesh) {
    std::vector<std::uint8_t> used(mesh.vertexCount(), 0);
    for (const auto& t : mesh.triangles) used[t.x] = used[t.y] = used[t.z] = 1;
    std::vector<std::uint32_t> ids;
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
        if (used[v] && glm::dot(mesh.normals[v], mesh.normals[v]) > 0.25f)
            ids.push_back(std::uint32_t(v));
    return ids;
}

VertexAo bakeVertexAo(const EmbreeScene& scene, const Mesh& mesh, const AoParams& params,
                      bool bentNormals, ProgressBar* progress) {
    if (!mesh.hasNormals()) throw Error("vertex AO needs vertex normals");
    std::vector<std::uint8_t> used(mesh.vertexCount(), 0);
    for (const auto& t : mesh.triangles) used[t.x] = used[t.y] = used[t.z] = 1;
    std::vector<SurfacePoint> points;
    std::vector<std::uint32_t> ids;
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v)
        if (used[v]) {
            points.push_back({mesh.positions[v], mesh.normals[v], mesh.normals[v]});
            ids.push_back(std::uint32_t(v));
        }
    std::vector<float> ao(points.size());
    std::vector<glm::vec3> bent(bentNormals ? points.size() : 0);
    VertexAo out;
    out.stats = AoTracer(scene, params).trace(points, ao, bent, ids, progress);
    out.ao.assign(mesh.vertexCount(), 1.0f);
    out.bent = mesh.normals;
    for (std::size_t i = 0; i < ids.size(); ++i) {
        out.ao[ids[i]] = ao[i];
        if (bentNormals) out.bent[ids[i]] = bent[i];
    }
    if (!bentNormals) out.bent.clear();
    return out;
}

} // namespace chiaro
