#include "chiaro/render/prt_eval.h"

#include "chiaro/ao/ray_offset.h"
#include "chiaro/ao/sampling.h"
#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/env/environment.h"
#include "chiaro/env/sh.h"
#include "chiaro/render/prt_render.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

namespace chiaro::glsl {
#include "common/ibl.glsl"
} // namespace chiaro::glsl

namespace chiaro::render {

namespace {

constexpr double kPi = 3.14159265358979323846;

/// Texels of an equirect drawn with probability ∝ luminance × solid angle (a row CDF, then
/// a column CDF within the row), and a direction uniform in the texel's solid angle; the
/// equirect is taken as piecewise constant, as the SH projection takes it.
class EnvironmentSampler {
  public:
    explicit EnvironmentSampler(const Image& e) : m_env(e), m_W(e.width()), m_H(e.height()) {
        m_columns.resize(std::size_t(m_W) * std::size_t(m_H));
        m_rows.resize(std::size_t(m_H));
        double total = 0;
        for (int y = 0; y < m_H; ++y) {
            const double dw = env::equirectTexelSolidAngle(y, m_W, m_H);
            double row = 0;
            for (int x = 0; x < m_W; ++x) {
                row += double(luminance(e.rgb(x, y))) * dw;
                m_columns[index(x, y)] = row;
            }
            for (int x = 0; x < m_W; ++x) m_columns[index(x, y)] /= row > 0 ? row : 1.0;
            total += row;
            m_rows[std::size_t(y)] = total;
        }
        for (double& r : m_rows) r /= total > 0 ? total : 1.0;
        m_total = total;
    }
    bool black() const { return !(m_total > 0); }
    /// The direction for uniforms u (texel choice) and v (within the texel).
    glm::vec3 sample(glm::vec2 u, glm::vec2 v) const {
        const int y =
            int(std::upper_bound(m_rows.begin(), m_rows.end(), double(u.y)) - m_rows.begin());
        const int yc = std::min(y, m_H - 1);
        const auto row = m_columns.begin() + std::ptrdiff_t(index(0, yc));
        const int x = std::min(int(std::upper_bound(row, row + m_W, double(u.x)) - row), m_W - 1);
        // Uniform in solid angle: cos theta uniform between the row's edges.
        const double c0 = std::cos(kPi * yc / m_H), c1 = std::cos(kPi * (yc + 1) / m_H);
        const double theta = std::acos(std::clamp(c0 + double(v.y) * (c1 - c0), -1.0, 1.0));
        return glsl::equirectDirection(
            glm::vec2((float(x) + v.x) / float(m_W), float(theta / kPi)));
    }
    /// The texel's radiance along d and the density of sample() there, per steradian.
    glm::vec3 radiance(glm::vec3 d, double* pdf) const {
        const glm::vec2 uv = glsl::equirectUv(d);
        const int x = std::clamp(int(uv.x * float(m_W)), 0, m_W - 1),
                  y = std::clamp(int(uv.y * float(m_H)), 0, m_H - 1);
        const glm::vec3 L = m_env.rgb(x, y);
        *pdf = black() ? 0.0 : double(luminance(L)) / m_total; // (lum Ω / total) / Ω
        return L;
    }

  private:
    std::size_t index(int x, int y) const {
        return std::size_t(y) * std::size_t(m_W) + std::size_t(x);
    }
    const Image& m_env;
    int m_W, m_H;
    std::vector<double> m_columns, m_rows;
    double m_total = 0;
};

/// E at each point by multiple importance sampling (Veach 1997, the balance heuristic) of
/// cosine-weighted directions and environment samples, `samples` / 2 each, shadow rays
/// through `scene`: converges for a sun as for a sky.
std::vector<glm::vec3>
referenceIrradiance(const EmbreeScene& scene, std::span<const SurfacePoint> points,
                    std::span<const std::uint32_t> ids, const EnvironmentSampler& env, int samples,
                    float maxDistance, std::uint32_t seed, ProgressBar* progress) {
    const int half = std::max(1, samples / 2);
    std::vector<glm::vec3> out(points.size(), glm::vec3(0.0f));
    if (env.black()) return out;
    struct Workspace {
        std::vector<RTCRay> rays;
        std::vector<glm::vec3> f; // L cos / (n_c p_c + n_e p_e) of each ray
    };
    tbb::enumerable_thread_specific<Workspace> workspaces;
    tbb::parallel_for(std::size_t(0), points.size(), [&](std::size_t i) {
        Workspace& ws = workspaces.local();
        ws.rays.assign(std::size_t(2 * half), RTCRay{});
        ws.f.assign(std::size_t(2 * half), glm::vec3(0.0f));
        const SurfacePoint& sp = points[i];
        const glm::mat3 frame = glsl::frameAround(sp.normal);
        const glm::vec3 origin = offsetRayOrigin(sp.position, sp.geometricNormal);
        const std::uint32_t s = glsl::hashCombine(seed ^ 0x9e3779b9u, ids[i]);
        for (int k = 0; k < 2 * half; ++k) {
            glm::vec3 d;
            if (k < half) {
                d = frame * glsl::cosineHemisphere(glsl::random2(std::uint32_t(k), s));
            } else {
                d = env.sample(glsl::random2(std::uint32_t(2 * k), s),
                               glsl::random2(std::uint32_t(2 * k + 1), s));
            }
            const float c = glm::dot(d, sp.normal);
            RTCRay& r = ws.rays[std::size_t(k)];
            r.org_x = origin.x;
            r.org_y = origin.y;
            r.org_z = origin.z;
            r.dir_x = d.x;
            r.dir_y = d.y;
            r.dir_z = d.z;
            r.tnear = 0.0f;
            r.tfar = c > 0 ? maxDistance : -1.0f; // below the surface: nothing to trace
            r.mask = 0xFFFFFFFFu;
            r.time = 0.0f;
            r.flags = 0;
            r.id = unsigned(k);
            if (c <= 0) continue;
            double pdfEnv = 0;
            const glm::vec3 L = env.radiance(d, &pdfEnv);
            const double pdfCos = c / kPi;
            ws.f[std::size_t(k)] = L * float(c / (half * pdfCos + half * pdfEnv));
        }
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        rtcOccluded1M(scene.get(), &context, ws.rays.data(), unsigned(ws.rays.size()),
                      sizeof(RTCRay));
        glm::dvec3 E(0.0);
        for (std::size_t k = 0; k < ws.rays.size(); ++k)
            if (ws.rays[k].tfar >= 0.0f) E += glm::dvec3(ws.f[k]); // not occluded
        out[i] = glm::vec3(E);
        if (progress) progress->add(1);
    });
    return out;
}

} // namespace

PrtEvaluation evaluatePrt(const EmbreeScene& scene, const Mesh& mesh, const Image& equirect,
                          const PrtParams& params, std::span<const int> orders,
                          int referenceSamples, ProgressBar* progress) {
    using Clock = std::chrono::steady_clock;
    if (!mesh.hasNormals()) throw Error("prt eval needs vertex normals");
    if (referenceSamples < 2 || referenceSamples > 1 << 20)
        throw ParameterError("reference samples", "must be within 2..1048576");
    const std::vector<std::uint32_t> ids = bakedVertices(mesh); // bakePrt's
    std::vector<SurfacePoint> points;
    for (std::uint32_t v : ids)
        points.push_back({mesh.positions[v], mesh.normals[v], mesh.normals[v]});
    if (points.empty()) throw Error("prt eval: the mesh has no vertex to bake");
    PrtEvaluation out;
    out.vertices = points.size();
    if (progress) progress->setTotal(points.size() * (1 + orders.size()));
    const auto start = Clock::now();
    const EnvironmentSampler sampler(equirect);
    const std::vector<glm::vec3> reference = referenceIrradiance(
        scene, points, ids, sampler, referenceSamples, params.maxDistance, params.seed, progress);
    out.referenceSeconds = std::chrono::duration<double>(Clock::now() - start).count();
    double mean = 0;
    for (const auto& e : reference) mean += luminance(e);
    mean /= double(points.size());
    out.meanIrradiance = mean;

    for (int order : orders) {
        PrtParams p = params;
        p.order = order;
        p.shadowed = true;
        p.bounces = 0;
        const auto t0 = Clock::now();
        const PrtBake bake = bakePrt(scene, mesh, p);
        PrtOrderError e;
        e.order = order;
        e.bakeSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
        // E = Σ L_i T_i, i.e. the vertex radiance for albedo π.
        const std::vector<glm::vec3> E = prtVertexRadiance(
            bake.transfer, order, env::projectSh(equirect, order), glm::vec3(float(kPi)));
        double se = 0, bias = 0, worst = 0;
        for (std::size_t i = 0; i < points.size(); ++i) {
            const double d = double(luminance(E[ids[i]])) - double(luminance(reference[i]));
            se += d * d;
            bias += d;
            worst = std::max(worst, std::abs(d));
        }
        const double n = double(points.size()), scale = mean > 0 ? 1.0 / mean : 0.0;
        e.rmse = std::sqrt(se / n) * scale;
        e.bias = bias / n * scale;
        e.maxError = worst * scale;
        out.orders.push_back(e);
        if (progress) progress->add(points.size());
    }
    return out;
}

} // namespace chiaro::render
