#pragma once
// Scenes and frame options shared by the render module's tests (not part of the library).
#include "chiaro/render/renderer.h"
#include "chiaro/scene/procedural.h"

namespace chiaro::render::test_scenes {

/// The floor y = 0 (x in [-4, 4], z in [0, 4]) meeting the wall z = 0 (y in [0, 4]) along
/// the x axis, both of `material`, each split into cells × cells quads; no lights.
inline RenderScene floorMeetingWall(const Material& material = {}, int cells = 8) {
    RenderScene s;
    s.name = "crease";
    s.objects.push_back(
        {makeQuad({-4, 0, 4}, {8, 0, 0}, {0, 0, -4}, cells), material, glm::mat4(1.0f)});
    s.objects.push_back(
        {makeQuad({-4, 0, 0}, {8, 0, 0}, {0, 4, 0}, cells), material, glm::mat4(1.0f)});
    return s;
}

/// The crease seen from in front of the wall and above the floor, 50° field of view.
inline Camera creaseCamera(int width = 160, int height = 120) {
    Camera c;
    c.eye = {0.3f, 1.6f, 2.6f};
    c.target = {0, 0.35f, 0};
    c.fovYDegrees = 50;
    c.width = width;
    c.height = height;
    return c;
}

/// Options for frames whose HDR values a test measures: no eye adaptation, no bloom.
inline RenderOptions measuredFrame(int width, int height) {
    RenderOptions o;
    o.width = width;
    o.height = height;
    o.adaptation = false;
    o.bloom = false;
    return o;
}

} // namespace chiaro::render::test_scenes
