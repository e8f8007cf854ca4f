#include "chiaro/render/gpu_scene.h"

#include "chiaro/core/error.h"
#include "chiaro/render/passes/ssao/ssao_pass.h"
#include "chiaro/volume/volume_scene.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <tuple>

namespace chiaro::render {

GpuScene::GpuScene(const RenderScene& scene, bool materials) : m_name(scene.name) {
    // Each texture is uploaded once per colour space it is used in (sRGB for base colour
    // and emissive, linear for data), with mip-maps.
    auto upload = [&](int index, bool srgb) -> const gpu::Texture2D* {
        if (!materials || index < 0 || std::size_t(index) >= scene.textures.size()) return nullptr;
        auto key = std::make_pair(index, srgb);
        if (auto it = m_textures.find(key); it != m_textures.end()) return &it->second;
        const TextureImage& img = scene.textures[std::size_t(index)];
        gpu::Texture2D t(srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, img.width, img.height,
                         gpu::fullMipLevels(img.width, img.height));
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glTextureSubImage2D(t.id(), 0, 0, 0, img.width, img.height, GL_RGBA, GL_UNSIGNED_BYTE,
                            img.rgba.data());
        glGenerateTextureMipmap(t.id());
        glTextureParameteri(t.id(), GL_TEXTURE_WRAP_S, GL_REPEAT);
        glTextureParameteri(t.id(), GL_TEXTURE_WRAP_T, GL_REPEAT);
        return &m_textures.emplace(key, std::move(t)).first->second;
    };
    for (const auto& obj : scene.objects) {
        m_itemOfObject.push_back(obj.mesh.triangleCount() == 0 ? -1 : int(m_items.size()));
        if (obj.mesh.triangleCount() == 0) continue;
        m_meshes.push_back(std::make_unique<GpuMesh>(obj.mesh));
        DrawItem item{m_meshes.back().get(), materials ? obj.material : Material{}, obj.model};
        item.firstVertex = int(m_vertexCount);
        m_vertexCount += obj.mesh.vertexCount();
        if (m_vertexCount > std::size_t(1) << 30)
            throw Error(fmt::format("{}: more than 2^30 vertices", scene.name));
        const Material& m = obj.material;
        item.textures[kBaseColorSlot] = upload(m.baseColorTexture, true);
        item.textures[kMetallicRoughnessSlot] = upload(m.metallicRoughnessTexture, false);
        item.textures[kNormalSlot] = upload(m.normalTexture, false);
        item.textures[kEmissiveSlot] = upload(m.emissiveTexture, true);
        item.textures[kOcclusionSlot] = upload(m.occlusionTexture, false);
        m_items.push_back(item);
    }
    if (m_items.empty() && !scene.volume && scene.surfels.empty())
        throw Error(fmt::format("{}: the scene has no meshes", scene.name));
    Bounds b = scene.bounds();
    for (const Surfel& sf : scene.surfels) {
        b.lo = glm::min(b.lo, sf.position - sf.radius);
        b.hi = glm::max(b.hi, sf.position + sf.radius);
    }
    if (scene.volume) { // the volume's box of sample centres, in the scene's units
        const Bounds v = volumeBounds(scene.volume->volume, scene.volume->worldScale);
        b.lo = glm::min(b.lo, v.lo);
        b.hi = glm::max(b.hi, v.hi);
    }
    m_centre = b.centre();
    m_radius = std::max(b.radius(), 1e-3f);
}

int GpuScene::itemOf(std::size_t object) const {
    return object < m_itemOfObject.size() ? m_itemOfObject[object] : -1;
}

void GpuScene::updateMesh(std::size_t object, const Mesh& mesh) {
    const int item = itemOf(object);
    if (item < 0)
        throw Error(fmt::format("{}: object {} is not drawn (no such object, or no triangles)",
                                m_name, object));
    m_meshes[std::size_t(item)]->update(mesh);
}

std::pair<float, float> sceneDepthRange(const Camera& camera, glm::vec3 centre, float radius) {
    const float zFar = glm::length(camera.eye - centre) + 2.0f * radius;
    const float zNear = std::max(zFar * 1e-4f, 0.01f);
    return {zNear, zFar};
}

FrameContext frameContext(const Camera& camera, int guardBand, const GpuScene& scene, float dt,
                          bool cut) {
    FrameContext f;
    f.camera = camera;
    f.paddedCamera = guardBandCamera(camera, guardBand);
    std::tie(f.zNear, f.zFar) = sceneDepthRange(camera, scene.centre(), scene.radius());
    f.view = f.paddedCamera.view();
    f.projection = f.paddedCamera.projection(f.zNear, f.zFar);
    f.dt = dt;
    f.cut = cut;
    return f;
}

} // namespace chiaro::render
