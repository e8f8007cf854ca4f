#include "chiaro/render/ao_frame.h"

#include "chiaro/core/error.h"
#include "chiaro/gpu/transfer.h"

#include <algorithm>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace chiaro::render {

std::pair<float, float> sceneDepthRange(const Camera& camera, glm::vec3 centre, float radius) {
    const float zFar = glm::length(camera.eye - centre) + 2.0f * radius;
    const float zNear = std::max(zFar * 1e-4f, 0.01f);
    return {zNear, zFar};
}

Mesh flattenScene(const RenderScene& scene) {
    Mesh out;
    for (const SceneObject& obj : scene.objects) {
        Mesh m = obj.mesh;
        m.uvs.clear();
        const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(obj.model)));
        for (auto& p : m.positions) p = glm::vec3(obj.model * glm::vec4(p, 1.0f));
        if (m.hasNormals())
            for (auto& n : m.normals) n = glm::normalize(normalMatrix * n);
        out.append(m);
    }
    if (!out.hasNormals()) computeNormals(out);
    return out;
}

AoFrame::AoFrame(const RenderScene& scene) {
    for (const SceneObject& obj : scene.objects) {
        if (obj.mesh.triangleCount() == 0) continue;
        m_meshes.push_back(std::make_unique<GpuMesh>(obj.mesh));
        m_items.push_back(DrawItem{m_meshes.back().get(), Material{}, obj.model});
    }
    if (m_items.empty()) throw Error(fmt::format("{}: the scene has no meshes", scene.name));
    const Bounds b = scene.bounds();
    m_centre = b.centre();
    m_radius = std::max(b.radius(), 1e-3f);
}

AoFrame::~AoFrame() = default;

void AoFrame::renderGBuffer(const Camera& camera, int guardBand) {
    camera.validate();
    if (guardBand < 0 || guardBand > 512) throw UsageError("guard band must be within 0..512 px");
    const Camera wide = guardBandCamera(camera, guardBand);
    if (!m_gbuffer || m_gbuffer->width() != wide.width || m_gbuffer->height() != wide.height)
        m_gbuffer = std::make_unique<GBuffer>(wide.width, wide.height);
    const auto [zNear, zFar] = sceneDepthRange(camera, m_centre, m_radius);
    m_view = wide.view();
    m_projection = wide.projection(zNear, zFar);
    m_gbufferPass.run(*m_gbuffer, m_items, m_view, m_projection);
    m_guard = guardBand;
    m_width = camera.width;
    m_height = camera.height;
}

Image AoFrame::runAo(ScreenSpaceAoPass& pass, bool cut, gpu::GpuTimers* timers) {
    if (!m_gbuffer) throw Error("AoFrame: render the G-buffer first");
    pass.run(*m_gbuffer, m_view, m_projection, cut, timers);
    return readCropped(pass.ao());
}

Image readCroppedRed(const gpu::Texture2D& texture, int border, int width, int height) {
    if (texture.width() != width + 2 * border || texture.height() != height + 2 * border)
        throw Error("readCroppedRed: the texture's size does not match the crop");
    const std::vector<float> v = gpu::readFloats(texture, GL_RED, 1);
    const std::size_t W = std::size_t(texture.width());
    Image out(width, height, 1);
    for (int y = 0; y < height; ++y) {
        const std::size_t src = std::size_t(texture.height() - 1 - (y + border)); // GL rows
        for (int x = 0; x < width; ++x) out.at(x, y) = v[src * W + std::size_t(x + border)];
    }
    return out;
}

Image AoFrame::readCropped(const gpu::Texture2D& texture) const {
    return readCroppedRed(texture, m_guard, m_width, m_height);
}

} // namespace chiaro::render
