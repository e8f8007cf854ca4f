// The shadow maps and the shadow mask on llvmpipe, against Embree's visibility from the same
// lights: every light type on the built-in room and on solids over a ground plane, no acne on
// convex solids lit from any side, no light under a box at its contact with the floor, and
// one edge position across a cascade boundary.
#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/render/ao_eval.h"
#include "chiaro/render/ao_frame.h"
#include "chiaro/render/passes/fog/fog_pass.h"
#include "chiaro/render/passes/shadow/shadow_mask_pass.h"
#include "chiaro/render/shadow_eval.h"
#include "chiaro/scene/builtin_scene.h"
#include "chiaro/scene/camera_path.h"
#include "chiaro/scene/procedural.h"

#include <cstddef>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

using namespace chiaro;
using namespace chiaro::render;

namespace {

Material matte() {
    Material m;
    m.baseColor = glm::vec3(0.6f);
    m.roughness = 0.8f;
    return m;
}

void add(RenderScene& s, Mesh mesh) {
    s.objects.push_back({std::move(mesh), matte(), glm::mat4(1.0f)});
}

Light sunAlong(glm::vec3 direction) {
    Light l;
    l.type = Light::Type::Directional;
    l.direction = glm::normalize(direction);
    l.intensity = 1000;
    return l;
}

// A torus, a box and a sphere on a ground plane under a sun, a spot and a point light.
RenderScene solidsOnGround() {
    RenderScene s;
    s.name = "solids";
    s.unitsAreMetres = true;
    add(s, makeQuad({-10, 0, 10}, {20, 0, 0}, {0, 0, -20}, 10));
    add(s, makeTorus({-1.0f, 0.3f, 0.0f}, 0.6f, 0.25f, 64));
    add(s, makeBox({0.6f, 0, -0.5f}, {1.4f, 1.2f, 0.3f}));
    add(s, makeSphere({0.2f, 0.5f, 1.3f}, 0.5f, 48));
    s.lights.push_back(sunAlong({0.5f, -1.0f, 0.35f}));
    Light spot;
    spot.type = Light::Type::Spot;
    spot.position = {2.5f, 3.0f, 2.0f};
    spot.direction = glm::normalize(glm::vec3(-0.5f, 0.0f, 0.0f) - spot.position);
    spot.outerConeDegrees = 40;
    spot.innerConeDegrees = 30;
    spot.intensity = 500;
    s.lights.push_back(spot);
    Light point;
    point.position = {-0.3f, 2.0f, -1.8f};
    point.intensity = 300;
    s.lights.push_back(point);
    s.ambient = glm::vec3(50.0f);
    return s;
}

ShadowEvalSettings quick(int w = 320, int h = 180) {
    ShadowEvalSettings e;
    e.width = w;
    e.height = h;
    e.timeWidth = e.timeHeight = 0;
    return e;
}

void expectAgreement(const ShadowEvalResult& r, double limit) {
    for (const ShadowLightEval& l : r.lights) {
        EXPECT_GT(l.pixels, 500u) << l.type;
        EXPECT_LE(l.mismatch(), limit)
            << "light " << l.light << " (" << l.type << "): " << l.leaks << " leaks, "
            << l.falseShadow << " false shadow of " << l.pixels;
    }
}

// A std430 buffer variable's property (GL_OFFSET, GL_TOP_LEVEL_ARRAY_STRIDE) as the driver
// lays it out; -1 when the program has no such variable.
int bufferVariable(const gpu::Program& program, const char* name, GLenum property) {
    const GLuint index = glGetProgramResourceIndex(program.id(), GL_BUFFER_VARIABLE, name);
    if (index == GL_INVALID_INDEX) return -1;
    GLint v = -1;
    glGetProgramResourceiv(program.id(), GL_BUFFER_VARIABLE, index, 1, &property, 1, nullptr, &v);
    return v;
}

} // namespace

// The shadow and fog passes upload the bytes of their C++ mirrors: every member's offset and
// every array's stride, as the driver reports them, must be the C++ ones.
TEST(ShadowMask, BlocksAndBuffersMatchTheirCppMirrors) {
    gpu::EglContext context;
    const Light sun = sunAlong({0, -1, 0});
    const ShadowMapsPass maps({}, {}, {&sun, 1}, glm::vec3(0), 1.0f);
    const ShadowMaskPass mask(maps);
#define CHIARO_EXPECT_MEMBER(program, block, prefix, member)                                       \
    EXPECT_EQ((program).blockMemberOffset(prefix #member), int(offsetof(block, params.member)))    \
        << #member
    CHIARO_EXPECT_MEMBER(mask.program(), ShadowMaskBlock, "uMask.", invProjection);
    CHIARO_EXPECT_MEMBER(mask.program(), ShadowMaskBlock, "uMask.", viewToWorld);
    CHIARO_EXPECT_MEMBER(mask.program(), ShadowMaskBlock, "uMask.", projection);
    CHIARO_EXPECT_MEMBER(mask.program(), ShadowMaskBlock, "uMask.", counts);
    CHIARO_EXPECT_MEMBER(mask.program(), ShadowMaskBlock, "uMask.", filtering);
    CHIARO_EXPECT_MEMBER(mask.program(), ShadowMaskBlock, "uMask.", contact);
    const FogPass fog(FogSettings{}, {&sun, 1}, &maps, nullptr, glm::vec3(0), glm::vec3(0), 1.0f);
    CHIARO_EXPECT_MEMBER(fog.injectProgram(), FogBlock, "uFog.", viewToWorld);
    CHIARO_EXPECT_MEMBER(fog.injectProgram(), FogBlock, "uFog.", grid);
    CHIARO_EXPECT_MEMBER(fog.injectProgram(), FogBlock, "uFog.", medium);
    CHIARO_EXPECT_MEMBER(fog.injectProgram(), FogBlock, "uFog.", slicing);
    CHIARO_EXPECT_MEMBER(fog.injectProgram(), FogBlock, "uFog.", ndcToView);
    CHIARO_EXPECT_MEMBER(fog.injectProgram(), FogBlock, "uFog.", ambient);
    CHIARO_EXPECT_MEMBER(fog.injectProgram(), FogBlock, "uFog.", previousWorldToClip);
    CHIARO_EXPECT_MEMBER(fog.injectProgram(), FogBlock, "uFog.", jitter);
#undef CHIARO_EXPECT_MEMBER
    const gpu::Program& p = mask.program();
    EXPECT_EQ(bufferVariable(p, "views[0].worldToClip", GL_TOP_LEVEL_ARRAY_STRIDE),
              int(sizeof(glsl::ShadowViewGpu)));
    EXPECT_EQ(bufferVariable(p, "views[0].rect", GL_OFFSET),
              int(offsetof(glsl::ShadowViewGpu, rect)));
    EXPECT_EQ(bufferVariable(p, "views[0].texel", GL_OFFSET),
              int(offsetof(glsl::ShadowViewGpu, texel)));
    EXPECT_EQ(bufferVariable(p, "lights[0].views", GL_TOP_LEVEL_ARRAY_STRIDE),
              int(sizeof(glsl::ShadowLightGpu)));
    EXPECT_EQ(bufferVariable(p, "lights[0].position", GL_OFFSET),
              int(offsetof(glsl::ShadowLightGpu, position)));
    EXPECT_EQ(bufferVariable(p, "lights[0].cascadeEnd", GL_OFFSET),
              int(offsetof(glsl::ShadowLightGpu, cascadeEnd)));
    EXPECT_EQ(bufferVariable(p, "lights[0].spot", GL_OFFSET),
              int(offsetof(glsl::ShadowLightGpu, spot)));
    const gpu::Program& f = fog.injectProgram();
    EXPECT_EQ(bufferVariable(f, "fogLights[0].positionRange", GL_TOP_LEVEL_ARRAY_STRIDE),
              int(sizeof(glsl::FogLightGpu)));
    EXPECT_EQ(bufferVariable(f, "fogLights[0].spot", GL_OFFSET),
              int(offsetof(glsl::FogLightGpu, spot)));
    context.check("introspection");
}

// The bar: every light type agrees with the rays on >= 99% of the pixels outside a
// 3-pixel penumbra band, in the room (the sun through the windows, the lamps, the desk lamp).
TEST(ShadowMask, BuiltinRoomAgreesWithRayTracedVisibility) {
    gpu::EglContext context;
    const RenderScene scene = builtinScene();
    std::vector<Camera> views;
    for (float t : {0.0f, 0.5f}) views.push_back(cameraOnPath(scene, t, 320, 180));
    const ShadowEvalResult r = evaluateShadows(scene, views, quick());
    context.check("shadow eval");
    ASSERT_EQ(r.lights.size(), 5u); // the sun, three lamps, the desk lamp
    EXPECT_EQ(r.lights[0].type, "directional");
    EXPECT_EQ(r.lights[4].type, "spot");
    expectAgreement(r, 0.01);
}

TEST(ShadowMask, SolidsOnGroundAgreeWithRayTracedVisibilityForEachFilter) {
    gpu::EglContext context;
    const RenderScene scene = solidsOnGround();
    const std::vector<Camera> views =
        aoEvalViews(scene, 2, 320, 180, false, Bounds{{-2, 0, -1}, {2, 1.5f, 2}});
    for (ShadowFilter f : {ShadowFilter::Hard, ShadowFilter::Pcf, ShadowFilter::Pcss}) {
        ShadowEvalSettings e = quick();
        e.shadows.filter = f;
        const ShadowEvalResult r = evaluateShadows(scene, views, e);
        SCOPED_TRACE(std::string(enumName<ShadowFilter>(kShadowFilterNames, f)));
        ASSERT_EQ(r.lights.size(), 3u);
        expectAgreement(r, 0.01);
    }
}

// A convex solid casts nothing on itself: lit from six sides, and by a point light close by,
// no pixel facing the light is shadowed (acne would darken a large part of them).
TEST(ShadowMask, NoAcneOnConvexSolidsLitFromAnySide) {
    gpu::EglContext context;
    const glm::vec3 dirs[] = {{1, 0, 0},  {-1, 0, 0},          {0, 1, 0},
                              {0, -1, 0}, {0.3f, -0.2f, 1.0f}, {-0.6f, 0.5f, -1.0f}};
    for (int solid = 0; solid < 2; ++solid) {
        RenderScene scene;
        scene.name = solid == 0 ? "sphere" : "box";
        add(scene, solid == 0 ? makeSphere({0, 0, 0}, 0.8f, 48)
                              : makeBox({-0.7f, -0.7f, -0.7f}, {0.7f, 0.7f, 0.7f}));
        for (const glm::vec3& d : dirs) {
            // Seen from the lit side, a little off the light's own direction.
            const std::vector<Camera> views = {frameBounds(
                scene.bounds(), 256, 144, 40, -glm::normalize(d) + glm::vec3(0.3f, 0.2f, 0.1f))};
            scene.lights = {sunAlong(d)};
            Light near;
            near.position = -1.5f * glm::normalize(d) + glm::vec3(0.2f, 0.1f, 0);
            near.intensity = 100;
            scene.lights.push_back(near);
            ShadowEvalSettings e = quick(256, 144);
            e.penumbraBand = 0;
            const ShadowEvalResult r = evaluateShadows(scene, views, e);
            for (const ShadowLightEval& l : r.lights) {
                SCOPED_TRACE(fmt::format("{} lit along {},{},{} by the {} light", scene.name, d.x,
                                         d.y, d.z, l.type));
                EXPECT_GT(l.pixels, 300u);
                // Nothing but the solid could block a ray, and from its lit side nothing does:
                // a leak here would be the harness's own fault (a ray's origin under the
                // surface), which this checks.
                EXPECT_EQ(l.leaks, 0u);
                EXPECT_LE(double(l.falseShadow), 5e-3 * double(l.pixels)) << l.falseShadow;
            }
        }
    }
}

// A box standing on the floor under a low sun and a point light close to the floor: the floor
// along the box's shaded side is dark right up to the contact (no peter-panning sliver) for
// both, even with a 1-pixel band.
TEST(ShadowMask, NoLightLeaksAtAContact) {
    gpu::EglContext context;
    RenderScene scene;
    scene.name = "contact";
    add(scene, makeQuad({-6, 0, 6}, {12, 0, 0}, {0, 0, -12}, 4));
    add(scene, makeBox({-0.5f, 0, -0.5f}, {0.5f, 1, 0.5f}));
    scene.lights = {sunAlong({-1, -0.35f, 0.1f})};
    Light lamp;
    lamp.position = {2.0f, 0.4f, 0.3f};
    lamp.intensity = 100;
    scene.lights.push_back(lamp);
    Camera cam;
    cam.eye = {-3.0f, 1.6f, 1.2f};
    cam.target = {-0.5f, 0.0f, 0.0f};
    cam.width = 320;
    cam.height = 180;
    ShadowEvalSettings e = quick();
    e.penumbraBand = 1;
    const ShadowEvalResult r = evaluateShadows(scene, {cam}, e);
    for (const ShadowLightEval& l : r.lights) {
        EXPECT_GT(l.pixels, 10000u);
        EXPECT_LE(double(l.leaks), 2e-3 * double(l.pixels)) << l.type << ": " << l.leaks;
    }
}

// A long wall's shadow edge runs away from the camera across the sun's cascades: on each side
// of every boundary the edge lies where the wall's top edge projects, within one texel of the
// coarser cascade.
TEST(ShadowMask, CascadeBoundariesKeepTheEdgeInPlace) {
    gpu::EglContext context;
    RenderScene scene;
    scene.name = "wall";
    add(scene, makeQuad({-60, 0, 20}, {120, 0, 0}, {0, 0, -120}, 24));
    add(scene, makeBox({0, 0, -90}, {0.2f, 2, 10}));
    scene.lights = {sunAlong({-1, -1, 0})}; // the top edge (x = 0, y = 2) casts at x = -2
    Camera cam;
    cam.eye = {-2.0f, 1.7f, 8.0f};
    cam.target = {-2.0f, 0.0f, -30.0f};
    cam.fovYDegrees = 50;
    cam.width = 640;
    cam.height = 360;
    RenderOptions o;
    o.width = cam.width;
    o.height = cam.height;
    o.adaptation = false;
    o.keepAllResources = true;
    o.shadows.contactLength = 0;
    Renderer r(scene, o);
    r.render(cam, 0, true);
    context.check("frame");
    const Image mask = readShadowMask(r, 0);
    const Image depth =
        readCroppedRed(r.graph().texture("gbuffer.viewDepth"), 0, o.width, o.height);
    const ShadowPlan& plan = r.shadowMaps()->plan();
    const ShadowPlan::Entry& sun = plan.lights[0];
    ASSERT_EQ(sun.viewCount, 4);
    const glm::vec3 forward = glm::normalize(cam.target - cam.eye);
    int checked = 0;
    for (int y = 0; y < o.height; ++y) {
        // The lit-to-shadow crossing along the row (the floor left of x = -2 is lit).
        for (int x = 0; x + 1 < o.width; ++x) {
            const float a = mask.at(x, y), b = mask.at(x + 1, y);
            const float da = depth.at(x, y), db = depth.at(x + 1, y);
            if (!(a >= 0.5f && b < 0.5f) || da <= 0 || db <= 0) continue;
            const float t = (a - 0.5f) / (a - b);
            const auto world = [&](int px, float d) {
                const Ray ray = cam.primaryRay(float(px) + 0.5f, float(y) + 0.5f);
                return ray.origin + ray.direction * (d / glm::dot(ray.direction, forward));
            };
            const glm::vec3 p = glm::mix(world(x, da), world(x + 1, db), t);
            if (p.y > 0.01f || p.x > -1.0f) continue; // the floor's edge only
            const float z = da;
            int c = 0;
            while (c < 3 && z > sun.cascadeEnd[std::size_t(c)]) ++c;
            const float texel = plan.views[std::size_t(sun.firstView + c)].texelWorld;
            // Near a boundary, the coarser of the two cascades sets the tolerance.
            const float coarse =
                plan.views[std::size_t(sun.firstView + std::min(c + 1, 3))].texelWorld;
            const bool nearBoundary = (c < 3 && z > 0.8f * sun.cascadeEnd[std::size_t(c)]) ||
                                      (c > 0 && z < 1.2f * sun.cascadeEnd[std::size_t(c - 1)]);
            const float tolerance = nearBoundary ? std::max(texel, coarse) : texel;
            // The floor's own pixels spread the crossing by their footprint: half a pixel.
            const float pixel = 0.5f * z * 2 * std::tan(glm::radians(25.0f)) / float(o.height);
            EXPECT_NEAR(p.x, -2.0f, tolerance + 1.5f * pixel)
                << "row " << y << " depth " << z << " cascade " << c;
            ++checked;
            break;
        }
    }
    EXPECT_GT(checked, 100);
    EXPECT_GT(sun.cascadeEnd[0], 1.0f);
}
