#include "chiaro/scene/builtin_scene.h"

#include "chiaro/scene/procedural.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

namespace chiaro {

namespace {
Material matte(glm::vec3 albedo) {
    Material m;
    m.baseColor = albedo;
    m.roughness = 0.8f;
    return m;
}
void add(RenderScene& s, Mesh mesh, Material m) {
    s.objects.push_back({std::move(mesh), m, glm::mat4(1.0f)});
}
} // namespace

RenderScene builtinScene() {
    RenderScene s;
    s.name = "builtin";
    s.unitsAreMetres = true; // a room 6 m wide
    // Room: x in [-4, 4], y in [0, 3], z in [-3, 3]; walls 0.2 thick so shadows do not leak.
    // The front wall (z = -3) has two windows, x in [-2.5, -0.5] and [0.5, 2.5], y in [0.8, 2.2].
    const glm::vec3 wall(0.75f, 0.72f, 0.68f), floorColour(0.45f, 0.35f, 0.28f);
    add(s, makeQuad({-30, 0, 30}, {60, 0, 0}, {0, 0, -60}, 30),
        matte({0.3f, 0.32f, 0.25f}));                                    // ground
    add(s, makeBox({-4, 0, -3}, {4, 0.01f, 3}), matte(floorColour));     // room floor
    add(s, makeBox({-4.2f, 3, -3.2f}, {4.2f, 3.2f, 3.2f}), matte(wall)); // ceiling
    add(s, makeBox({-4.2f, 0, 3}, {4.2f, 3, 3.2f}), matte(wall));        // back
    add(s, makeBox({-4.2f, 0, -3.2f}, {-4, 3, 3.2f}), matte(wall));      // left
    add(s, makeBox({4, 0, -3.2f}, {4.2f, 3, 3.2f}), matte(wall));        // right
    add(s, makeBox({-4, 0, -3.2f}, {4, 0.8f, -3}), matte(wall));         // sill
    add(s, makeBox({-4, 2.2f, -3.2f}, {4, 3, -3}), matte(wall));         // lintel
    add(s, makeBox({-4, 0.8f, -3.2f}, {-2.5f, 2.2f, -3}), matte(wall));  // piers
    add(s, makeBox({-0.5f, 0.8f, -3.2f}, {0.5f, 2.2f, -3}), matte(wall));
    add(s, makeBox({2.5f, 0.8f, -3.2f}, {4, 2.2f, -3}), matte(wall));
    // Furniture and objects inside.
    add(s, makeBox({-3.2f, 0, 1.2f}, {-1.8f, 0.8f, 2.6f}), matte({0.6f, 0.2f, 0.15f}));
    Material metal;
    metal.baseColor = {0.95f, 0.8f, 0.5f};
    metal.metallic = 1.0f;
    metal.roughness = 0.3f;
    add(s, makeSphere({-2.5f, 1.2f, 1.9f}, 0.4f, 48), metal);
    add(s, makeSphere({-0.6f, 0.5f, 0.2f}, 0.5f, 48), matte({0.2f, 0.4f, 0.7f}));
    add(s, makeBox({2.6f, 0, 1.5f}, {3.0f, 2.5f, 1.9f}), matte({0.85f, 0.85f, 0.85f})); // column
    // Outside: columns and a sphere in the sun.
    for (int i = 0; i < 4; ++i) {
        const float x = -6.0f + 4.0f * float(i);
        add(s, makeBox({x - 0.3f, 0, -9.3f}, {x + 0.3f, 3.5f, -8.7f}), matte({0.8f, 0.78f, 0.7f}));
    }
    add(s, makeSphere({-2.2f, 1.0f, -6.5f}, 1.0f, 64), matte({0.7f, 0.7f, 0.7f}));
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = glm::normalize(glm::vec3(0.25f, -0.55f, 0.8f)); // into the room
    sun.colour = {1.0f, 0.96f, 0.9f};
    sun.intensity = 100000.0f;
    s.lights.push_back(sun);
    for (float x : {-2.0f, 0.0f, 2.0f}) {
        Light lamp;
        lamp.position = {x, 2.7f, 0.8f};
        lamp.colour = {1.0f, 0.85f, 0.65f};
        lamp.intensity = 150.0f; // a ~1900 lm bulb
        lamp.range = 12.0f;
        s.lights.push_back(lamp);
    }
    // A desk by the right-hand wall with a desk lamp (a spot light) over a book and a ball:
    // every light type casts a shadow in the default view.
    add(s, makeBox({2.5f, 0.72f, -1.7f}, {3.8f, 0.76f, -0.7f}), matte({0.55f, 0.4f, 0.25f}));
    for (float x : {2.55f, 3.7f})
        for (float z : {-1.65f, -0.8f})
            add(s, makeBox({x, 0, z}, {x + 0.05f, 0.72f, z + 0.05f}), matte({0.2f, 0.2f, 0.2f}));
    add(s, makeBox({2.8f, 0.76f, -1.35f}, {3.1f, 0.82f, -1.0f}), matte({0.15f, 0.3f, 0.5f}));
    add(s, makeSphere({3.35f, 0.86f, -1.05f}, 0.1f, 32), matte({0.8f, 0.75f, 0.2f}));
    Light desk;
    desk.type = Light::Type::Spot;
    desk.position = {3.5f, 1.45f, -1.4f};
    desk.direction = glm::normalize(glm::vec3(-0.45f, -1.0f, 0.3f));
    desk.colour = {1.0f, 0.9f, 0.75f};
    desk.intensity = 400.0f; // a ~500 lm lamp into a 40° cone
    desk.innerConeDegrees = 25.0f;
    desk.outerConeDegrees = 40.0f;
    desk.range = 8.0f;
    s.lights.push_back(desk);
    s.background = glm::vec3(0.8f, 0.9f, 1.1f) * 8000.0f;
    Camera cam;
    cam.eye = {1.5f, 1.6f, 2.5f};
    cam.target = {1.5f, 1.4f, -3.0f};
    cam.fovYDegrees = 60.0f;
    s.camera = cam;
    // From the back of the room out through the right-hand window into the yard.
    s.path = {{{1.5f, 1.6f, 2.5f}, {1.5f, 1.4f, -3.0f}},
              {{1.5f, 1.5f, -2.0f}, {1.5f, 1.4f, -6.0f}},
              {{1.5f, 1.5f, -4.5f}, {0.5f, 1.2f, -9.0f}}};
    return s;
}

RenderScene builtinSpheres() {
    RenderScene s;
    s.name = "builtin:spheres";
    s.unitsAreMetres = true;
    add(s, makeQuad({-20, 0, 20}, {40, 0, 0}, {0, 0, -40}, 20), matte({0.25f, 0.25f, 0.25f}));
    for (int row = 0; row < 2; ++row)
        for (int i = 0; i < 5; ++i) {
            Material m;
            m.roughness = float(i) / 4.0f;
            if (row == 0) {
                m.metallic = 1;
                m.baseColor = {0.95f, 0.93f, 0.88f}; // silver-ish
            } else {
                m.baseColor = {0.8f, 0.1f, 0.08f};
            }
            const glm::vec3 c(-2.0f + float(i), 0.4f, row == 0 ? -0.6f : 0.6f);
            add(s, makeSphere(c, 0.4f, 64), m);
        }
    Camera c;
    c.eye = {0, 1.5f, 4.6f}; // looking 10° down: the horizon in the top fifth
    c.target = {0, 0.7f, 0};
    c.fovYDegrees = 40;
    s.camera = c;
    return s;
}

RenderScene builtinCubemap() {
    RenderScene s;
    s.name = "builtin:cubemap";
    s.unitsAreMetres = true;
    Material mirror;
    mirror.metallic = 1;
    mirror.roughness = 0;
    mirror.baseColor = {0.97f, 0.96f, 0.92f};
    add(s, makeSphere({-1.3f, 0, 0}, 0.8f, 96), mirror);
    Material glass;
    glass.baseColor = glm::vec3(1.0f);
    glass.roughness = 0;
    glass.transmission = 1;
    glass.ior = 1.5f;
    glass.thick = true;
    add(s, makeTorus({0, 0, 0}, 0.6f, 0.28f, 128), glass);
    s.objects.back().model = glm::rotate(glm::translate(glm::mat4(1.0f), glm::vec3(1.3f, 0, 0)),
                                         glm::radians(65.0f), glm::vec3(1, 0.3f, 0));
    Material bubble = glass; // a thin-walled sphere: no bending, only its Fresnel
    bubble.thick = false;
    bubble.baseColor = {0.9f, 0.95f, 1.0f};
    add(s, makeSphere({0, 1.2f, -0.6f}, 0.45f, 64), bubble);
    Camera c;
    c.eye = {0, 0.6f, 4.4f};
    c.target = {0, 0.25f, 0};
    c.fovYDegrees = 45;
    s.camera = c;
    return s;
}

RenderScene builtinCornell() {
    RenderScene s;
    s.name = "builtin:cornell";
    s.unitsAreMetres = true;
    const glm::vec3 white(0.73f), red(0.63f, 0.065f, 0.05f), green(0.14f, 0.45f, 0.09f);
    // Each wall faces into the box (its quad's winding turned where makeQuad faces out).
    auto wall = [&](glm::vec3 origin, glm::vec3 u, glm::vec3 v, glm::vec3 inward, glm::vec3 c) {
        Mesh m = makeQuad(origin, u, v, 16);
        if (glm::dot(m.normals[0], inward) < 0) {
            for (auto& t : m.triangles) std::swap(t.y, t.z);
            for (auto& n : m.normals) n = -n;
        }
        add(s, std::move(m), matte(c));
    };
    wall({-1, 0, -1}, {2, 0, 0}, {0, 0, 2}, {0, 1, 0}, white);                   // floor
    wall({-1, 2, -1}, {2, 0, 0}, {0, 0, 2}, {0, -1, 0}, white);                  // ceiling
    wall({-1, 0, -1}, {2, 0, 0}, {0, 2, 0}, {0, 0, 1}, white);                   // back
    wall({-1, 0, -1}, {0, 0, 2}, {0, 2, 0}, {1, 0, 0}, red);                     // left
    wall({1, 0, -1}, {0, 0, 2}, {0, 2, 0}, {-1, 0, 0}, green);                   // right
    add(s, makeBox({-0.35f, 0.0f, -0.35f}, {0.25f, 0.6f, 0.25f}), matte(white)); // block
    Light lamp;
    lamp.position = {0.0f, 1.9f, 0.0f};
    lamp.intensity = 100.0f;
    s.lights.push_back(lamp);
    Camera cam;
    cam.eye = {0.0f, 1.0f, 4.4f}; // the open front, the floor's and the walls' edges in view
    cam.target = {0.0f, 1.0f, 0.0f};
    cam.fovYDegrees = 40.0f;
    s.camera = cam;
    return s;
}

} // namespace chiaro
