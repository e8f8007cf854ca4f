#include "ground_truth.h"

#include "chiaro/ao/embree.h"
#include "chiaro/ao/screen_ao.h"
#include "chiaro/core/error.h"
#include "chiaro/render/ao_eval.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace chiaro::viewer {

GroundTruthAo::GroundTruthAo(const RenderScene& scene, const Camera& camera, float radius,
                             int samples)
    : m_camera(camera), m_radius(radius), m_samples(std::clamp(samples, 1, 65536)) {
    m_thread = std::thread([this, s = scene]() mutable { run(std::move(s)); });
}

GroundTruthAo::~GroundTruthAo() {
    m_cancel = true;
    if (m_thread.joinable()) m_thread.join();
}

void GroundTruthAo::run(RenderScene scene) {
    try {
        const Mesh mesh = scene.worldMesh();
        if (mesh.triangleCount() == 0) throw Error(scene.name + ": no triangles to trace");
        EmbreeDevice device;
        EmbreeScene rt(device, mesh);
        // Rounds of 16, 32, 64 … rays: each a full picture, each twice as converged.
        for (int n = std::min(16, m_samples); !m_cancel; n = std::min(2 * n, m_samples)) {
            AoParams p;
            p.samples = n;
            p.maxDistance = m_radius;
            const auto t0 = std::chrono::steady_clock::now();
            ScreenAo s = renderScreenAo(rt, mesh, m_camera, p);
            GroundTruthResult r;
            r.ao = std::move(s.ao);
            r.depth = std::move(s.depth);
            r.samples = n;
            r.seconds =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            r.mraysPerSecond = s.stats.mraysPerSecond();
            {
                std::lock_guard lock(m_mutex);
                m_latest = std::move(r);
            }
            if (n == m_samples) break;
        }
    } catch (const std::exception& e) {
        std::lock_guard lock(m_mutex);
        m_error = e.what();
    }
    m_done = true;
}

std::optional<GroundTruthResult> GroundTruthAo::poll() {
    std::lock_guard lock(m_mutex);
    std::optional<GroundTruthResult> r = std::move(m_latest);
    m_latest.reset();
    return r;
}

std::string GroundTruthAo::error() const {
    std::lock_guard lock(m_mutex);
    return m_error;
}

AoError aoError(const Image& ssao, const GroundTruthResult& ref) {
    AoError e;
    e.heat = Image(ssao.width(), ssao.height(), 1);
    render::AoMetricsAccumulator acc;
    acc.add(ssao, ref.ao, ref.depth);
    const render::AoMetrics m = acc.finish();
    e.rmse = m.rmse;
    e.bias = m.bias;
    for (std::size_t i = 0; i < e.heat.pixelCount(); ++i)
        e.heat.data()[i] =
            ref.depth.data()[i] > 0 ? std::abs(ssao.data()[i] - ref.ao.data()[i]) : 0.0f;
    return e;
}

} // namespace chiaro::viewer
