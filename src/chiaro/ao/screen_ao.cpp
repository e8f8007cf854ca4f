#include "chiaro/ao/screen_ao.h"

#include "chiaro/core/memory.h"
#include "chiaro/core/parallel.h"

#include <chrono>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace chiaro {

PrimaryHits tracePrimaryHits(const EmbreeScene& scene, const Mesh& mesh, const Camera& camera) {
    const int W = camera.width, H = camera.height;
    const std::size_t pixels = std::size_t(W) * std::size_t(H);
    PrimaryHits out{std::vector<SurfacePoint>(pixels), std::vector<std::uint8_t>(pixels, 0)};
    // One row per Embree stream call.
    parallelRows(H, [&](int y0, int y1) {
        std::vector<RTCRayHit> rays(static_cast<std::size_t>(W));
        for (int y = y0; y < y1; ++y) {
            for (int x = 0; x < W; ++x) {
                const Ray r = camera.primaryRay(float(x) + 0.5f, float(y) + 0.5f);
                RTCRayHit& rh = rays[std::size_t(x)];
                rh.ray = {r.origin.x,
                          r.origin.y,
                          r.origin.z,
                          0.0f,
                          r.direction.x,
                          r.direction.y,
                          r.direction.z,
                          0.0f,
                          std::numeric_limits<float>::infinity(),
                          0xFFFFFFFFu,
                          0u,
                          0u};
                rh.hit.geomID = rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
            }
            RTCIntersectContext context;
            rtcInitIntersectContext(&context);
            context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT; // camera rays are coherent
            rtcIntersect1M(scene.get(), &context, rays.data(), unsigned(W), sizeof(RTCRayHit));
            for (int x = 0; x < W; ++x) {
                const RTCRayHit& rh = rays[std::size_t(x)];
                if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
                const glm::uvec3 tri = mesh.triangles[rh.hit.primID];
                const float u = rh.hit.u, v = rh.hit.v, w = 1.0f - u - v;
                // The point from barycentrics, not origin + t·dir: its rounding error is
                // relative to the surface, which is what the ray offset assumes.
                const glm::vec3 p0 = mesh.positions[tri.x];
                const glm::vec3 p =
                    p0 + u * (mesh.positions[tri.y] - p0) + v * (mesh.positions[tri.z] - p0);
                const glm::vec3 dir(rh.ray.dir_x, rh.ray.dir_y, rh.ray.dir_z);
                glm::vec3 ng = faceNormal(mesh, rh.hit.primID);
                if (glm::dot(ng, dir) > 0.0f) ng = -ng; // two-sided: face the camera
                glm::vec3 n =
                    w * mesh.normals[tri.x] + u * mesh.normals[tri.y] + v * mesh.normals[tri.z];
                const float ln = glm::length(n);
                n = ln > 0.0f ? n / ln : ng;
                if (glm::dot(n, ng) < 0.0f) n = -n;
                const std::size_t i = std::size_t(y) * std::size_t(W) + std::size_t(x);
                out.points[i] = {p, n, ng};
                out.hit[i] = 1;
            }
        }
    });
    return out;
}

ScreenAo renderScreenAo(const EmbreeScene& scene, const Mesh& mesh, const Camera& camera,
                        const AoParams& params, bool bentNormals, ProgressBar* progress,
                        const std::function<glm::vec3(glm::vec3)>* radiance) {
    camera.validate();
    params.validate();
    const auto start = std::chrono::steady_clock::now();
    const int W = camera.width, H = camera.height;
    const std::size_t pixels = std::size_t(W) * std::size_t(H);
    // AO, normal, depth, the bent normals and the hit buffers of the primary rays.
    checkMemory(double(pixels) * (4.0 * (1 + 3 + 1 + (bentNormals ? 3 : 0)) + 64.0),
                fmt::format("a {}x{} AO render", W, H), "render smaller (--size)");
    ScreenAo out;
    out.ao = Image(W, H, 1);
    out.normal = Image(W, H, 3);
    out.depth = Image(W, H, 1);

    const PrimaryHits primary = tracePrimaryHits(scene, mesh, camera);
    const std::vector<SurfacePoint>& hitPoints = primary.points;
    const std::vector<std::uint8_t>& hit = primary.hit;
    const glm::mat4 view = camera.view();
    const glm::mat3 viewRot(view);
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(W) + std::size_t(x);
            if (!hit[i]) {
                out.ao.at(x, y) = 1.0f;
                continue;
            }
            out.normal.setRgb(x, y, glm::normalize(viewRot * hitPoints[i].normal));
            out.depth.at(x, y) = -(view * glm::vec4(hitPoints[i].position, 1.0f)).z;
        }

    std::vector<SurfacePoint> points;
    std::vector<std::uint32_t> ids;
    for (std::size_t i = 0; i < pixels; ++i)
        if (hit[i]) {
            points.push_back(hitPoints[i]);
            ids.push_back(std::uint32_t(i));
        }
    out.coveredPixels = points.size();
    std::vector<float> ao(points.size());
    std::vector<glm::vec3> bent(bentNormals ? points.size() : 0);
    std::vector<glm::vec3> light(radiance ? points.size() : 0);
    AoIrradiance gather;
    if (radiance) gather = {*radiance, light};
    AoTracer(scene, params).trace(points, ao, bent, ids, progress, radiance ? &gather : nullptr);
    for (std::size_t k = 0; k < ids.size(); ++k) out.ao.data()[ids[k]] = ao[k];
    if (radiance) {
        out.irradiance = Image(W, H, 3);
        for (std::size_t k = 0; k < ids.size(); ++k)
            out.irradiance.setRgb(int(ids[k] % std::uint32_t(W)), int(ids[k] / std::uint32_t(W)),
                                  light[k]);
    }
    if (bentNormals) {
        out.bent = Image(W, H, 3);
        for (std::size_t k = 0; k < ids.size(); ++k)
            out.bent.setRgb(int(ids[k] % std::uint32_t(W)), int(ids[k] / std::uint32_t(W)),
                            glm::normalize(viewRot * bent[k]));
    }
    out.stats.rays = pixels + std::uint64_t(points.size()) * std::uint64_t(params.samples);
    out.stats.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return out;
}

} // namespace chiaro
