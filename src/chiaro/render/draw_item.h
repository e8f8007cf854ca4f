#pragma once
// What the raster passes draw: an uploaded mesh with its material, model matrix and
// material textures.
#include "chiaro/gpu/gl.h"
#include "chiaro/render/gpu_mesh.h"
#include "chiaro/scene/material.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace chiaro::render {

/// Texture slots of a draw, in the order of the Material fields.
enum TextureSlot {
    kBaseColorSlot,
    kMetallicRoughnessSlot,
    kNormalSlot,
    kEmissiveSlot,
    kOcclusionSlot,
    kTextureSlots
};

struct DrawItem {
    const GpuMesh* mesh = nullptr;
    Material material;
    glm::mat4 model{1.0f};
    const gpu::Texture2D* textures[kTextureSlots] = {nullptr, nullptr, nullptr, nullptr, nullptr};
    /// The draw's first vertex in the scene's vertices taken draw after draw: where its
    /// per-vertex scene data starts (the object-space AO of VertexAoPass).
    int firstVertex = 0;
};

} // namespace chiaro::render
