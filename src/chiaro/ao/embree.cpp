#include "chiaro/ao/embree.h"

#include "chiaro/core/error.h"

#include <chrono>
#include <cstring>
#include <fmt/format.h>

namespace chiaro {

namespace {
const char* errorName(RTCError code) {
    switch (code) {
    case RTC_ERROR_NONE:
        return "no error";
    case RTC_ERROR_INVALID_ARGUMENT:
        return "invalid argument";
    case RTC_ERROR_INVALID_OPERATION:
        return "invalid operation";
    case RTC_ERROR_OUT_OF_MEMORY:
        return "out of memory";
    case RTC_ERROR_UNSUPPORTED_CPU:
        return "unsupported CPU";
    case RTC_ERROR_CANCELLED:
        return "cancelled";
    default:
        return "unknown error";
    }
}
} // namespace

void EmbreeDevice::onError(void* user, RTCError code, const char* message) {
    auto* self = static_cast<EmbreeDevice*>(user);
    std::lock_guard lock(self->m_mutex);
    if (self->m_message.empty())
        self->m_message =
            fmt::format("{}{}{}", errorName(code), message ? ": " : "", message ? message : "");
}

EmbreeDevice::EmbreeDevice(const std::string& config) {
    m_device = rtcNewDevice(config.empty() ? nullptr : config.c_str());
    if (!m_device)
        throw Error(fmt::format("Embree: cannot create a device ({})",
                                errorName(rtcGetDeviceError(nullptr))));
    rtcSetDeviceErrorFunction(m_device, &EmbreeDevice::onError, this);
}

EmbreeDevice::~EmbreeDevice() {
    if (m_device) rtcReleaseDevice(m_device);
}

void EmbreeDevice::check(const char* what) const {
    const RTCError code = rtcGetDeviceError(m_device);
    std::string message;
    {
        std::lock_guard lock(m_mutex);
        message.swap(m_message);
    }
    if (code != RTC_ERROR_NONE || !message.empty())
        throw Error(fmt::format("Embree: {} failed: {}", what,
                                message.empty() ? errorName(code) : message));
}

EmbreeScene::EmbreeScene(const EmbreeDevice& device, const Mesh& mesh, BvhQuality quality) {
    const auto start = std::chrono::steady_clock::now();
    m_scene = rtcNewScene(device.get());
    device.check("rtcNewScene");
    // The destructor does not run when the constructor throws: release by hand.
    RTCGeometry geom = nullptr;
    try {
        rtcSetSceneFlags(m_scene, RTC_SCENE_FLAG_ROBUST);
        rtcSetSceneBuildQuality(m_scene, quality == BvhQuality::Low    ? RTC_BUILD_QUALITY_LOW
                                         : quality == BvhQuality::High ? RTC_BUILD_QUALITY_HIGH
                                                                       : RTC_BUILD_QUALITY_MEDIUM);
        geom = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
        device.check("rtcNewGeometry");
        // Embree allocates these with the padding its SSE loads need.
        auto* vertices = static_cast<float*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                    3 * sizeof(float), mesh.vertexCount()));
        auto* indices = static_cast<unsigned*>(
            rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                    3 * sizeof(unsigned), mesh.triangleCount()));
        device.check("allocating the geometry buffers");
        if (!vertices || !indices) throw Error("Embree: cannot allocate the geometry buffers");
        std::memcpy(vertices, mesh.positions.data(), mesh.vertexCount() * sizeof(glm::vec3));
        std::memcpy(indices, mesh.triangles.data(), mesh.triangleCount() * sizeof(glm::uvec3));
        rtcCommitGeometry(geom);
        rtcAttachGeometry(m_scene, geom);
        rtcReleaseGeometry(geom);
        geom = nullptr;
        rtcCommitScene(m_scene);
        device.check("building the BVH");
    } catch (...) {
        if (geom) rtcReleaseGeometry(geom);
        rtcReleaseScene(m_scene);
        throw;
    }
    m_buildSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

EmbreeScene::~EmbreeScene() {
    if (m_scene) rtcReleaseScene(m_scene);
}

} // namespace chiaro
