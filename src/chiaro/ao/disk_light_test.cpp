// Indirect light with the disks against a ray-traced one-bounce reference in a Cornell box
// (white floor, ceiling and back wall, a red left and a green right wall, a white block on
// the floor, open in front), lit by a point light under the ceiling: per receiver, Embree's
// E_ind = (1/N) Σ ρ(hit) E_direct(hit) over cosine-weighted rays, with the direct light at
// each hit traced by its own shadow ray.
#include "chiaro/ao/disk_light.h"
#include "chiaro/ao/embree.h"
#include "chiaro/ao/ray_offset.h"
#include "chiaro/ao/raytraced.h"
#include "chiaro/core/error.h"
#include "chiaro/scene/light.h"
#include "chiaro/scene/procedural.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace chiaro {
namespace {

struct Box {
    Mesh mesh;
    std::vector<glm::vec3> albedo; ///< per vertex (each wall has its own vertices)
    std::vector<glm::vec3> triangleAlbedo;
};

Mesh facing(Mesh m, glm::vec3 dir) {
    if (glm::dot(m.normals[0], dir) < 0) {
        for (auto& t : m.triangles) std::swap(t.y, t.z);
        for (auto& n : m.normals) n = -n;
    }
    return m;
}

Box cornellBox() {
    Box b;
    const glm::vec3 white(0.73f), red(0.63f, 0.065f, 0.05f), green(0.14f, 0.45f, 0.09f);
    auto add = [&](Mesh m, glm::vec3 a) {
        const std::size_t t0 = b.mesh.triangleCount();
        b.mesh.append(m);
        b.albedo.resize(b.mesh.vertexCount(), a);
        b.triangleAlbedo.resize(b.mesh.triangleCount(), a);
        (void)t0;
    };
    const int c = 16;
    add(facing(makeQuad({-1, 0, -1}, {2, 0, 0}, {0, 0, 2}, c), {0, 1, 0}), white);  // floor
    add(facing(makeQuad({-1, 2, -1}, {2, 0, 0}, {0, 0, 2}, c), {0, -1, 0}), white); // ceiling
    add(facing(makeQuad({-1, 0, -1}, {2, 0, 0}, {0, 2, 0}, c), {0, 0, 1}), white);  // back
    add(facing(makeQuad({-1, 0, -1}, {0, 0, 2}, {0, 2, 0}, c), {1, 0, 0}), red);    // left
    add(facing(makeQuad({1, 0, -1}, {0, 0, 2}, {0, 2, 0}, c), {-1, 0, 0}), green);  // right
    add(makeBox({-0.35f, 0.0f, -0.35f}, {0.25f, 0.6f, 0.25f}), white);              // block
    return b;
}

const glm::vec3 kLight(0.0f, 1.9f, 0.0f);
constexpr float kIntensity = 100.0f; // cd

/// Direct irradiance from the point light at p (normal n), shadowed.
glm::vec3 direct(const EmbreeScene& scene, glm::vec3 p, glm::vec3 n) {
    const glm::vec3 toLight = kLight - p;
    const float d = glm::length(toLight);
    const glm::vec3 l = toLight / d;
    const float c = glm::dot(n, l);
    if (c <= 0) return glm::vec3(0.0f);
    RTCRay ray{};
    const glm::vec3 o = offsetRayOrigin(p, n);
    ray.org_x = o.x, ray.org_y = o.y, ray.org_z = o.z;
    ray.dir_x = l.x, ray.dir_y = l.y, ray.dir_z = l.z;
    ray.tnear = 0, ray.tfar = d * 0.999f, ray.mask = 0xFFFFFFFFu;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    rtcOccluded1(scene.get(), &ctx, &ray);
    return ray.tfar < 0 ? glm::vec3(0.0f) : glm::vec3(kIntensity * c / (d * d));
}

} // namespace

TEST(DiskLight, CornellBoxAgainstTheRayTracedOneBounce) {
    const Box box = cornellBox();
    const Mesh& m = box.mesh;
    EmbreeDevice device;
    const EmbreeScene scene(device, m);
    std::vector<glm::vec3> E(m.vertexCount());
    for (std::size_t v = 0; v < m.vertexCount(); ++v)
        E[v] = direct(scene, m.positions[v], m.normals[v]);

    // The reference: 512 cosine-weighted rays per vertex.
    AoParams ap;
    ap.samples = 512;
    const AoRayGenerator gen(ap);
    std::vector<glm::vec3> reference(m.vertexCount(), glm::vec3(0.0f));
    std::vector<RTCRay> rays(std::size_t(ap.samples));
    std::vector<glm::vec3> dirs(std::size_t(ap.samples));
    for (std::size_t v = 0; v < m.vertexCount(); ++v) {
        gen.make({m.positions[v], m.normals[v], m.normals[v]}, gen.seedOf(std::uint32_t(v)),
                 rays.data(), dirs.data());
        glm::vec3 sum(0.0f);
        for (int k = 0; k < ap.samples; ++k) {
            RTCRayHit rh{};
            rh.ray = rays[std::size_t(k)];
            rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
            RTCIntersectContext ctx;
            rtcInitIntersectContext(&ctx);
            rtcIntersect1(scene.get(), &ctx, &rh);
            if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) continue;
            const glm::vec3 fn = faceNormal(m, rh.hit.primID);
            if (glm::dot(fn, dirs[std::size_t(k)]) > 0) continue; // a back face
            const glm::vec3 hit = m.positions[v] + 0.0f * fn + rh.ray.tfar * dirs[std::size_t(k)];
            sum += box.triangleAlbedo[rh.hit.primID] * direct(scene, hit, fn);
        }
        reference[v] = sum / float(ap.samples);
    }

    const DiskElements e = diskElements(m);
    double meanRef = 0;
    for (const auto& r : reference) meanRef += (r.x + r.y + r.z) / 3.0 / double(m.vertexCount());
    double rmse[2] = {};
    for (bool negative : {false, true}) {
        DiskLightParams p;
        p.negativeBackFaces = negative;
        const std::vector<glm::vec3> disks = diskIndirectLight(e, box.albedo, E, p);
        double se = 0, bias = 0;
        for (std::size_t v = 0; v < m.vertexCount(); ++v)
            for (int c = 0; c < 3; ++c) {
                const double d = double(disks[v][c]) - double(reference[v][c]);
                se += d * d;
                bias += d;
            }
        const double n = 3.0 * double(m.vertexCount());
        const double rel = std::sqrt(se / n) / meanRef, relBias = bias / n / meanRef;
        RecordProperty(negative ? "rmse_negative_back" : "rmse_clamped", std::to_string(rel));
        // Measured (16 cells a wall): RMSE 0.43 and bias +0.15 with back faces clamped, 0.38
        // and +0.12 with the chapter's negative back faces: the disks have no visibility,
        // so light reaches the block's shadow; the negative terms take part of it back.
        EXPECT_LT(rel, negative ? 0.42 : 0.47) << "negative back faces " << negative;
        EXPECT_GT(relBias, 0.0);
        EXPECT_LT(relBias, negative ? 0.14 : 0.17);
        rmse[negative ? 1 : 0] = rel;
    }
    EXPECT_LT(rmse[1], rmse[0]); // the negative back faces help

    // Gathered with rays (the renderer's --indirect rays): the reference's estimate, but
    // interpolating the vertices' direct light at the hits; with visibility, so no leak.
    {
        const std::vector<glm::vec3> rays =
            rayIndirectLight(scene, m, box.albedo, E, DiskLightParams{}, 512);
        double se = 0;
        for (std::size_t v = 0; v < m.vertexCount(); ++v)
            for (int c = 0; c < 3; ++c) se += std::pow(double(rays[v][c] - reference[v][c]), 2);
        const double rel = std::sqrt(se / (3.0 * double(m.vertexCount()))) / meanRef;
        RecordProperty("rmse_rays", std::to_string(rel));
        EXPECT_LT(rel, 0.1) << "rays vs the per-hit reference"; // measured 0.063
    }

    // The tree (what the renderer uses): the brute force's values as ε grows, and close to
    // them at the default ε.
    const DiskTree tree = buildDiskTree(e);
    for (int bounces : {1, 2}) {
        DiskLightParams p;
        p.bounces = bounces;
        const std::vector<glm::vec3> brute = diskIndirectLight(e, box.albedo, E, p);
        DiskHierarchyParams all;
        all.epsilon = 1e6f; // every node opened: the brute force, summed in another order
        auto relRmse = [&](const std::vector<glm::vec3>& a) {
            double se = 0;
            for (std::size_t v = 0; v < a.size(); ++v) {
                const glm::vec3 d = a[v] - brute[v];
                se += double(glm::dot(d, d)) / 3.0;
            }
            return std::sqrt(se / double(a.size())) / meanRef;
        };
        EXPECT_LT(relRmse(diskIndirectLightTree(e, tree, box.albedo, E, p, all)), 1e-5) << bounces;
        EXPECT_LT(relRmse(diskIndirectLightTree(e, tree, box.albedo, E, p)), 0.05) << bounces;
    }
}

// The ray-gathered bounce: inside a closed sphere lit uniformly, every ray hits a surface of
// irradiance E and albedo ρ, so bounce 1 is ρE and bounce 2 adds ρ²E, exactly (no noise:
// every sample is the same); and in the Cornell box it agrees with the per-hit reference
// above (which traces each hit's own direct light instead of interpolating the vertices').
TEST(DiskLight, RayGatheredBouncesAreExactInAClosedSphere) {
    Mesh inside = makeSphere({0, 0, 0}, 1.0f, 24);
    for (auto& t : inside.triangles) std::swap(t.y, t.z); // facing in
    for (auto& nrm : inside.normals) nrm = -nrm;
    EmbreeDevice device;
    const EmbreeScene scene(device, inside);
    const std::vector<glm::vec3> albedo(inside.vertexCount(), glm::vec3(0.5f, 0.25f, 0.8f));
    const std::vector<glm::vec3> E(inside.vertexCount(), glm::vec3(100.0f));
    DiskLightParams two;
    two.bounces = 2;
    const std::vector<glm::vec3> one = rayIndirectLight(scene, inside, albedo, E, {}, 16);
    const std::vector<glm::vec3> both = rayIndirectLight(scene, inside, albedo, E, two, 16);
    const std::vector<std::uint32_t> ids = bakedVertices(inside);
    for (std::uint32_t v : ids) {
        ASSERT_NEAR(one[v].x, 50.0f, 1e-3f);
        ASSERT_NEAR(one[v].z, 80.0f, 1e-3f);
        ASSERT_NEAR(both[v].y, 25.0f + 6.25f, 1e-3f);
        ASSERT_NEAR(both[v].z, 80.0f + 64.0f, 1e-3f);
    }
    EXPECT_THROW(rayIndirectLight(scene, inside, albedo, E, {}, 0), UsageError);
}

// directIrradiance against the closed forms: a point light's I cos θ / r² (and nothing when a
// blocker is in between or the point faces away), a spot's cone, a directional light's
// lux × cos θ, each light's colour scaled to luminance 1.
TEST(DiskLight, DirectIrradianceIsTheRenderersFormulaWithShadows) {
    // Between (3, 0, 0) and the light (the ray crosses y = 1 at x = 1.5), not (1, 0, 0).
    Mesh blocker = makeQuad({1.0f, 1.0f, 0.5f}, {1, 0, 0}, {0, 0, -1}, 1);
    EmbreeDevice device;
    const EmbreeScene scene(device, blocker);
    Light point;
    point.position = {0, 2, 0};
    point.intensity = 100.0f;
    point.colour = {2, 2, 2}; // luminance 2: scaled to 1
    Light sun;
    sun.type = Light::Type::Directional;
    sun.direction = glm::normalize(glm::vec3(0, -1, -1));
    sun.intensity = 1000.0f;
    Light spot = point;
    spot.type = Light::Type::Spot;
    spot.direction = {0, -1, 0};
    spot.innerConeDegrees = 10;
    spot.outerConeDegrees = 20;
    const std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {3, 0, 0}, {0, 0, 0}};
    const std::vector<glm::vec3> n = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}, {0, -1, 0}};
    const std::vector<Light> one = {point};
    const std::vector<glm::vec3> E = directIrradiance(scene, p, n, one);
    EXPECT_NEAR(E[0].x, 100.0f / 4.0f, 1e-3f);
    const float r2 = 5.0f, c = 2.0f / std::sqrt(r2);
    EXPECT_NEAR(E[1].y, 100.0f * c / r2, 1e-3f);
    EXPECT_EQ(E[2], glm::vec3(0.0f)); // under the blocker
    EXPECT_EQ(E[3], glm::vec3(0.0f)); // facing away
    const std::vector<Light> cone = {spot};
    const std::vector<glm::vec3> S = directIrradiance(scene, p, n, cone);
    EXPECT_NEAR(S[0].z, 25.0f, 1e-3f); // on the axis: inside the inner cone
    EXPECT_EQ(S[1], glm::vec3(0.0f));  // 26.6° off the axis: outside the outer cone
    const std::vector<Light> sky = {sun};
    const std::vector<glm::vec3> D = directIrradiance(scene, p, n, sky);
    EXPECT_NEAR(D[0].x, 1000.0f * std::sqrt(0.5f), 1e-2f);
}

// On the axis of a facing emitter of area A at height h, lit by E and of albedo ρ, the
// receiver's indirect irradiance is ρ E A / (π h² + A): the form factor, exactly. Seen from
// behind, the emitter takes light away (clamped at 0), or gives nothing when clamped.
TEST(DiskLight, AFacingDiskOnItsAxisGivesTheFormFactor) {
    DiskElements e;
    const float h = 2.0f, A = 3.0f;
    e.positions = {{0, 0, 0}, {0, 0, h}};
    e.normals = {{0, 0, 1}, {0, 0, -1}};
    e.areas = {1.0f, A};
    const std::vector<glm::vec3> albedo = {glm::vec3(0.5f), glm::vec3(0.5f, 0.25f, 1.0f)};
    const std::vector<glm::vec3> direct = {glm::vec3(0.0f), glm::vec3(100.0f)};
    const std::vector<glm::vec3> E = diskIndirectLight(e, albedo, direct, DiskLightParams{});
    const float F = A / (3.14159265f * h * h + A);
    EXPECT_NEAR(E[0].x, 0.5f * 100.0f * F, 1e-4f);
    EXPECT_NEAR(E[0].y, 0.25f * 100.0f * F, 1e-4f);
    EXPECT_NEAR(E[0].z, 1.0f * 100.0f * F, 1e-4f);
    e.normals[1] = {0, 0, 1}; // the receiver sees its back
    for (bool negative : {true, false}) {
        DiskLightParams p;
        p.negativeBackFaces = negative;
        EXPECT_EQ(diskIndirectLight(e, albedo, direct, p)[0], glm::vec3(0.0f));
    }
    // Two bounces: the receiver (albedo 0.5) lights the emitter back, which adds to itself.
    e.normals[1] = {0, 0, -1};
    DiskLightParams two;
    two.bounces = 2;
    const std::vector<glm::vec3> E2 = diskIndirectLight(e, albedo, direct, two);
    const float Fback =
        1.0f / (3.14159265f * h * h + 1.0f); // the receiver's disk as seen from the emitter
    EXPECT_NEAR(E2[1].x, 0.5f * (0.5f * 100.0f * F) * Fback, 1e-4f);
    EXPECT_NEAR(E2[0].x, E[0].x, 1e-4f); // bounce 2 reaches the receiver only via itself: nothing
    DiskLightParams bad;
    bad.bounces = 0;
    EXPECT_THROW(bad.validate(), UsageError);
}

} // namespace chiaro
