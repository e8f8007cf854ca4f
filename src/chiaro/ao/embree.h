#pragma once
// RAII for Embree 3. Embree reports errors through a callback and an error code; the
// device records the callback's message and `check` turns a pending error into an
// exception (never thrown from inside Embree's C code).
#include "chiaro/scene/mesh.h"

#include <embree3/rtcore.h>
#include <mutex>
#include <string>

namespace chiaro {

class EmbreeDevice {
  public:
    /// `config` is Embree's device configuration string ("" for the defaults; e.g.
    /// "threads=1" for tests). Embree's own threads do the BVH build only; tracing runs on
    /// the caller's oneTBB threads.
    explicit EmbreeDevice(const std::string& config = "");
    ~EmbreeDevice();
    EmbreeDevice(const EmbreeDevice&) = delete;
    EmbreeDevice& operator=(const EmbreeDevice&) = delete;

    RTCDevice get() const { return m_device; }
    /// Throws chiaro::Error when Embree has an error pending, naming `what` and Embree's message.
    void check(const char* what) const;

  private:
    static void onError(void* user, RTCError code, const char* message);
    RTCDevice m_device = nullptr;
    mutable std::mutex m_mutex;
    mutable std::string m_message;
};

enum class BvhQuality { Low, Medium, High };

/// One triangle mesh in a committed Embree scene, built with RTC_SCENE_FLAG_ROBUST
/// (watertight: no rays slip through shared edges). The scene keeps its own copy of the
/// vertices and indices.
class EmbreeScene {
  public:
    EmbreeScene(const EmbreeDevice& device, const Mesh& mesh,
                BvhQuality quality = BvhQuality::Medium);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    RTCScene get() const { return m_scene; }
    double buildSeconds() const { return m_buildSeconds; }

  private:
    RTCScene m_scene = nullptr;
    double m_buildSeconds = 0;
};

} // namespace chiaro
