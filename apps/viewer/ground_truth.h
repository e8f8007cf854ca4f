#pragma once
// Ground truth on demand: the Embree ray-traced AO of the viewer's current view, with the
// SSAO's radius as max distance, traced in a background thread in rounds of doubling
// sample counts (16, 32, … up to the requested number), so a first picture comes at once
// and it converges while the window stays interactive. The lecture's comparison, live.
#include "chiaro/core/image.h"
#include "chiaro/scene/camera.h"
#include "chiaro/scene/scene.h"

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

namespace chiaro::viewer {

struct GroundTruthResult {
    Image ao;    ///< 1 channel, row 0 at the top; 1 where no geometry
    Image depth; ///< 1 channel, 0 where no geometry
    int samples = 0;
    double seconds = 0, mraysPerSecond = 0;
};

class GroundTruthAo {
  public:
    /// Starts tracing `camera`'s view of `scene` (copied) up to `samples` rays per pixel.
    GroundTruthAo(const RenderScene& scene, const Camera& camera, float radius, int samples);
    ~GroundTruthAo(); ///< cancels and joins
    GroundTruthAo(const GroundTruthAo&) = delete;
    GroundTruthAo& operator=(const GroundTruthAo&) = delete;
    /// The latest finished round, when one finished since the last call.
    std::optional<GroundTruthResult> poll();
    bool done() const { return m_done.load(); }
    /// The error of a failed trace (no triangles), or "".
    std::string error() const;
    const Camera& camera() const { return m_camera; }
    int targetSamples() const { return m_samples; }
    float radius() const { return m_radius; }

  private:
    void run(RenderScene scene);
    Camera m_camera;
    float m_radius;
    int m_samples;
    std::atomic<bool> m_cancel{false}, m_done{false};
    mutable std::mutex m_mutex;
    std::optional<GroundTruthResult> m_latest;
    std::string m_error;
    std::thread m_thread;
};

/// |ssao − reference| over the covered pixels: the heat map (1 channel, same rows) and RMSE.
struct AoError {
    Image heat;
    double rmse = 0, bias = 0;
};
AoError aoError(const Image& ssao, const GroundTruthResult& reference);

} // namespace chiaro::viewer
