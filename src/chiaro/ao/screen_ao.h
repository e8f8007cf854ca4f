#pragma once
// Per-pixel ray-traced AO for a camera: the ground truth the screen-space methods (SSAO,
// HBAO, GTAO) are compared with, pixel by pixel. Same camera convention as the renderer
// (chiaro/scene/camera.h): row 0 is the top row, view space looks down −Z.
#include "chiaro/ao/raytraced.h"
#include "chiaro/core/image.h"
#include "chiaro/scene/camera.h"

#include <cstdint>
#include <vector>

namespace chiaro {

struct ScreenAo {
    Image ao;     ///< 1 channel; 1 where no geometry
    Image normal; ///< 3 channels: view-space unit normal of the first hit, facing the camera; 0
                  ///< where none
    Image depth;  ///< 1 channel: linear view depth −z_view (> 0); 0 where no geometry
    Image bent;   ///< 3 channels, view-space bent normal; empty unless asked for
    /// 3 channels, lux: the environment's shadowed irradiance (AoIrradiance) at the hit;
    /// empty unless a radiance was given.
    Image irradiance;
    std::size_t coveredPixels = 0;
    AoStats stats; ///< primary and AO rays together
};

/// The first hit of the ray through each pixel centre (pixel y·width + x, row 0 at the top):
/// the point from the hit's barycentrics (so a ray offset from it is relative to the
/// surface), its shading normal and its face normal, both turned towards the camera
/// (surfaces are two-sided); `hit` is 0 where the ray escapes.
struct PrimaryHits {
    std::vector<SurfacePoint> points;
    std::vector<std::uint8_t> hit;
};
PrimaryHits tracePrimaryHits(const EmbreeScene& scene, const Mesh& mesh, const Camera& camera);

/// Traces one primary ray through each pixel centre, then AO at the first hit with the
/// shading normal turned towards the camera (surfaces are two-sided). Pixel (x, y) is
/// seeded by y·width + x.
/// With `radiance` (world direction → cd/m²), also the environment's shadowed irradiance
/// through the same rays.
ScreenAo renderScreenAo(const EmbreeScene& scene, const Mesh& mesh, const Camera& camera,
                        const AoParams& params, bool bentNormals = false,
                        ProgressBar* progress = nullptr,
                        const std::function<glm::vec3(glm::vec3)>* radiance = nullptr);

} // namespace chiaro
