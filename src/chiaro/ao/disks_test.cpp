#include "chiaro/ao/disks.h"
#include "chiaro/ao/raytraced.h"
#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/scene/procedural.h"

#include <cmath>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <limits>
#include <numbers>
#include <utility>

namespace chiaro::glsl {
#include "common/disk_ao.glsl"
} // namespace chiaro::glsl

using namespace chiaro;

namespace {
constexpr float kPi = std::numbers::pi_v<float>;

double surfaceArea(const Mesh& m) {
    double a = 0;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const glm::uvec3 i = m.triangles[t];
        a += 0.5 * double(glm::length(glm::cross(m.positions[i.y] - m.positions[i.x],
                                                 m.positions[i.z] - m.positions[i.x])));
    }
    return a;
}

// The elements of `mesh` and one more: a receiver of no area (it casts nothing) at `p`,
// facing `n`.
DiskElements withReceiver(const Mesh& mesh, glm::vec3 p, glm::vec3 n) {
    DiskElements e = diskElements(mesh);
    e.positions.push_back(p);
    e.normals.push_back(n);
    e.areas.push_back(0.0f);
    return e;
}
} // namespace

// On the axis of a disk of radius R facing the receiver at distance h: the shadow term is
// the disk's share of the hemisphere's solid angle, 1 − h / sqrt(h² + R²); the form factor
// its cosine-weighted share, R² / (h² + R²), exactly.
TEST(DiskAo, AFacingDiskOnItsAxisGivesTheClosedForms) {
    for (float h : {0.1f, 1.0f, 7.5f})
        for (float R : {0.05f, 0.5f, 3.0f}) {
            const glm::vec3 v(0, h, 0), up(0, 1, 0), down(0, -1, 0);
            const float areaOverPi = R * R;
            EXPECT_NEAR(glsl::diskShadow(v, up, down, areaOverPi), 1 - h / std::hypot(h, R), 1e-6)
                << h << " " << R;
            EXPECT_NEAR(glsl::diskFormFactor(v, up, down, areaOverPi), R * R / (h * h + R * R),
                        1e-6)
                << h << " " << R;
        }
}

// The convention: a disk occludes with its front. Its back, a disk below the receiver's
// horizon and one edge-on cast nothing; the shadow term keeps full weight down to
// cos θR = 1/4.
TEST(DiskAo, OnlyTheFrontOfADiskAboveTheHorizonOccludes) {
    const glm::vec3 up(0, 1, 0), down(0, -1, 0);
    EXPECT_EQ(glsl::diskShadow({0, 1, 0}, up, up, 0.1f), 0.0f) << "its back";
    EXPECT_EQ(glsl::diskFormFactor({0, 1, 0}, up, up, 0.1f), 0.0f) << "its back";
    EXPECT_EQ(glsl::diskShadow({0, -1, 0}, up, up, 0.1f), 0.0f) << "below the horizon";
    EXPECT_EQ(glsl::diskShadow({0, 1, 0}, up, {1, 0, 0}, 0.1f), 0.0f) << "edge-on";
    // Tilted towards the horizon: the emitter faces the receiver along v.
    const glm::vec3 v = glm::normalize(glm::vec3(std::sqrt(15.0f), 1, 0)); // cos θR = 1/4
    const float full = glsl::diskShadow(v, v, -v, 0.1f); // receiver facing the disk
    EXPECT_NEAR(glsl::diskShadow(v, up, -v, 0.1f), full, 1e-6);
    const glm::vec3 lower = glm::normalize(glm::vec3(std::sqrt(63.0f), 1, 0)); // cos θR = 1/8
    EXPECT_NEAR(glsl::diskShadow(lower, up, -lower, 0.1f), 0.5f * full, 1e-6);
}

// One disk per vertex: the areas add up to the surface's, the normals are unit and a flat
// surface's disks face its way.
TEST(DiskAo, ElementsTileTheSurface) {
    for (const Mesh& m : {makeSphere({0, 0, 0}, 1.5f, 24), makeBox({-1, 0, -2}, {1, 3, 2}),
                          makeTorus({0, 0, 0}, 2.0f, 0.5f, 32)}) {
        const DiskElements e = diskElements(m);
        ASSERT_EQ(e.size(), m.vertexCount());
        double sum = 0;
        for (std::size_t i = 0; i < e.size(); ++i) {
            sum += e.areas[i];
            EXPECT_NEAR(glm::length(e.normals[i]), 1.0f, 1e-5f) << i;
        }
        EXPECT_NEAR(sum, surfaceArea(m), 1e-5 * surfaceArea(m));
    }
    const DiskElements quad = diskElements(makeQuad({0, 0, 0}, {0, 0, 2}, {2, 0, 0}, 4));
    for (const glm::vec3& n : quad.normals)
        EXPECT_NEAR(glm::distance(n, glm::vec3(0, 1, 0)), 0, 1e-6);
}

// Nothing occludes an open plane nor the outside of a closed convex mesh: every other disk
// lies on or below each receiver's tangent plane, and the copies of a seam's vertex (the
// sphere's, 2e-7 apart) do not shade each other. Exactly 1, for every pass and term.
TEST(DiskAo, APlaneAndTheOutsideOfAConvexMeshAreUnoccluded) {
    for (const Mesh& m : {makeQuad({-1, 0, -1}, {0, 0, 2}, {2, 0, 0}, 8),
                          makeSphere({0, 0, 0}, 1, 24), makeBox({0, 0, 0}, {1, 2, 3})})
        for (DiskTerm term : {DiskTerm::Shadow, DiskTerm::FormFactor}) {
            DiskAoParams p;
            p.term = term;
            for (float a : diskAoBruteForce(diskElements(m), p)) ASSERT_EQ(a, 1.0f);
        }
}

// Inside a closed sphere (its faces turned inwards) every receiver's sky is covered. Pass 1
// converges to the continuum's closed forms as the mesh is refined: the form factor to
// full occlusion (AO 0); the shadow term, whose weight min(1, 4 cos θR) leaves out part of
// the band within 14.5° of the horizon, to 1 − [(1 − 1/4) + 4 ∫₀^¼ c dc] = 1/8.
TEST(DiskAo, InsideAClosedSphereConvergesToTheClosedForms) {
    for (auto [segments, tolerance] : {std::pair{48, 0.025f}, {96, 0.007f}}) {
        Mesh m = makeSphere({0, 0, 0}, 1, segments);
        for (glm::uvec3& t : m.triangles) std::swap(t.y, t.z);
        const DiskElements e = diskElements(m);
        DiskAoParams p;
        p.passes = 1;
        p.term = DiskTerm::FormFactor;
        for (float a : diskAoBruteForce(e, p)) ASSERT_NEAR(a, 0.0f, tolerance) << segments;
        p.term = DiskTerm::Shadow;
        for (float a : diskAoBruteForce(e, p)) ASSERT_NEAR(a, 0.125f, tolerance) << segments;
    }
}

// A point on the ground under a sphere of radius r centred at height h: the sphere fills a
// cone of half-angle α, sin α = r/h. Its cosine-weighted share of the hemisphere is
// (r/h)², so the form factor gives AO 1 − (r/h)² (the ray tracer's closed form); the shadow
// term counts the solid angle, 1 − cos α, so it gives cos α (every disk of the cap is above
// cos θR = 1/4 for α ≤ 75°). Pass 1: no other element shades the sphere here.
TEST(DiskAo, APointUnderASphereGetsTheClosedForms) {
    for (float h : {1.5f, 2.0f, 4.0f}) {
        const float r = 1.0f, s = r / h;
        const DiskElements e = withReceiver(makeSphere({0, h, 0}, r, 96), {0, 0, 0}, {0, 1, 0});
        DiskAoParams p;
        p.passes = 1;
        p.term = DiskTerm::FormFactor;
        EXPECT_NEAR(diskAoBruteForce(e, p).back(), 1 - s * s, 0.01) << h;
        p.term = DiskTerm::Shadow;
        EXPECT_NEAR(diskAoBruteForce(e, p).back(), std::sqrt(1 - s * s), 0.01) << h;
    }
}

// Pass 2 weighs each emitter by its own pass-1 accessibility (at most 1): never darker than
// pass 1. The combinations lie between the last two passes.
TEST(DiskAo, PassTwoIsNeverDarkerThanPassOne) {
    const DiskElements e = diskElements(makeBumpySphereOnPlane(3000));
    for (DiskCombine c : {DiskCombine::Mean, DiskCombine::Blend, DiskCombine::WeightedMinimum}) {
        DiskAoParams p;
        p.passes = 2;
        p.combine = c;
        std::vector<std::vector<float>> passes;
        const std::vector<float> ao = diskAoBruteForce(e, p, &passes);
        ASSERT_EQ(passes.size(), 2u);
        int darker = 0, occluded = 0;
        for (std::size_t i = 0; i < e.size(); ++i) {
            const float p1 = passes[0][i], p2 = passes[1][i];
            darker += p2 < p1;
            occluded += p1 < 0.99f;
            ASSERT_GE(ao[i], std::min(p1, p2) - 1e-6f);
            ASSERT_LE(ao[i], std::max(p1, p2) + 1e-6f);
        }
        EXPECT_EQ(darker, 0);
        EXPECT_GT(occluded, int(e.size() / 10)) << "the sphere shades the plane, and the plane it";
    }
}

TEST(DiskAo, ParametersAreChecked) {
    DiskAoParams p;
    p.passes = 0;
    EXPECT_THROW(p.validate(), UsageError);
    p.passes = 9;
    EXPECT_THROW(diskAoBruteForce(diskElements(makeSphere({0, 0, 0}, 1, 8)), p), UsageError);
}

// The tree holds every element in one leaf; a parent's area is its children's, its centre
// lies within its bound of each child's.
TEST(DiskAo, TheTreeHoldsEveryElementOnce) {
    const DiskElements e = diskElements(makeTorus({0, 0, 0}, 2.0f, 0.5f, 40));
    const DiskTree tree = buildDiskTree(e);
    ASSERT_EQ(tree.nodes.size(), 2 * e.size() - 1);
    std::vector<int> seen(e.size(), 0);
    for (std::size_t i = 0; i < tree.nodes.size(); ++i) {
        const DiskTree::Node& node = tree.nodes[i];
        if (node.element >= 0) {
            ++seen[std::size_t(node.element)];
            EXPECT_EQ(node.skip, int(i) + 1);
            continue;
        }
        const DiskTree::Node &a = tree.nodes[i + 1], &b = tree.nodes[std::size_t(a.skip)];
        EXPECT_NEAR(node.area, a.area + b.area, 1e-5f * node.area);
        EXPECT_EQ(node.skip, b.skip);
        for (const DiskTree::Node* c : {&a, &b})
            EXPECT_LE(glm::distance(node.position, c->position) + c->boundRadius,
                      node.boundRadius * (1 + 1e-5f) + 1e-6f);
    }
    for (int s : seen) ASSERT_EQ(s, 1);
}

namespace {
double rmse(const std::vector<float>& a, const std::vector<float>& b) {
    double sum = 0;
    for (std::size_t i = 0; i < a.size(); ++i) sum += double(a[i] - b[i]) * double(a[i] - b[i]);
    return std::sqrt(sum / double(a.size()));
}
} // namespace

// With an epsilon no parent reaches, the traversal visits every leaf: the brute force's
// values (summed in another order). At the default epsilon, within 0.01 RMSE of it.
TEST(DiskAo, TheHierarchyConvergesToTheBruteForce) {
    for (const Mesh& m : {makeBumpySphereOnPlane(6000), makeTorus({0, 0, 0}, 2.0f, 0.7f, 48)}) {
        const DiskElements e = diskElements(m);
        const DiskTree tree = buildDiskTree(e);
        for (DiskTerm term : {DiskTerm::Shadow, DiskTerm::FormFactor}) {
            DiskAoParams p;
            p.term = term;
            const std::vector<float> brute = diskAoBruteForce(e, p);
            DiskHierarchyParams all;
            all.epsilon = 1e9f;
            std::vector<glm::vec3> bentBrute, bentExact;
            diskAoBruteForce(e, p, nullptr, &bentBrute);
            const std::vector<float> exact = diskAoHierarchy(e, tree, p, all, nullptr, &bentExact);
            for (std::size_t i = 0; i < e.size(); ++i) {
                ASSERT_NEAR(exact[i], brute[i], 2e-5f) << i;
                ASSERT_LT(glm::distance(bentExact[i], bentBrute[i]), 1e-4f) << i;
            }
            const std::vector<float> fast = diskAoHierarchy(e, tree, p);
            EXPECT_LE(rmse(fast, brute), 0.01) << e.size() << " elements";
        }
    }
}

// Bent normals: the normal, less the directions to the occluders weighted by what each
// casts. On an open plane nothing occludes (the normal itself); beside a wall the bent
// normal leans away from it, in the plane of the normal and the wall's normal.
TEST(DiskAo, BentNormalsLeanAwayFromOccluders) {
    Mesh m = makeQuad({0, 0, -2}, {0, 0, 4}, {4, 0, 0}, 16);  // the floor, facing +y
    m.append(makeQuad({0, 0, -2}, {0, 3, 0}, {0, 0, 4}, 12)); // a wall at x = 0, facing +x
    const DiskElements e = withReceiver(m, {0.5f, 0, 0}, {0, 1, 0});
    std::vector<glm::vec3> bent;
    DiskAoParams p;
    const std::vector<float> ao = diskAoBruteForce(e, p, nullptr, &bent);
    const glm::vec3 b = bent.back();
    EXPECT_LT(ao.back(), 0.9f) << "the wall shades the receiver";
    EXPECT_NEAR(glm::length(b), 1.0f, 1e-5f);
    EXPECT_GT(b.x, 0.1f) << "away from the wall";
    EXPECT_GT(b.y, 0.5f);
    EXPECT_NEAR(b.z, 0.0f, 1e-3f) << "the wall is symmetric about z = 0";
    std::vector<glm::vec3> flat;
    diskAoBruteForce(
        withReceiver(makeQuad({0, 0, -2}, {0, 0, 4}, {4, 0, 0}, 8), {1, 0, 0}, {0, 1, 0}), p,
        nullptr, &flat);
    for (const glm::vec3& n : flat) ASSERT_EQ(n, glm::vec3(0, 1, 0));
}

// Against the ray tracer (1024 rays per vertex, no max distance) on a mesh that disks suit:
// a closed torus, finely and evenly tessellated, shading itself across its hole. With the
// front-facing convention a closed occluder is counted once, so pass 1 is already close;
// pass 2's reweighting brightens it a little.
TEST(DiskAo, ATorusAgreesWithTheRayTracer) {
    const Mesh m = makeTorus({0, 0, 0}, 2.0f, 0.7f, 64);
    EmbreeDevice device;
    const EmbreeScene scene(device, m);
    AoParams rays;
    rays.samples = 1024;
    const VertexAo reference = bakeVertexAo(scene, m, rays, false);
    const DiskElements e = diskElements(m);
    const DiskTree tree = buildDiskTree(e);
    DiskAoParams p;
    p.passes = 1;
    EXPECT_LE(rmse(diskAoHierarchy(e, tree, p), reference.ao), 0.012);
    p.passes = 2;
    EXPECT_LE(rmse(diskAoHierarchy(e, tree, p), reference.ao), 0.03);
    p.term = DiskTerm::Shadow;
    EXPECT_LE(rmse(diskAoHierarchy(e, tree, p), reference.ao), 0.05);
}

namespace {
/// The cosine-weighted share of the hemisphere over (p, n) that sees the triangle, by a
/// midpoint quadrature in (cos² θ, φ) (cosine-weighted: uniform cells of equal weight):
/// an independent reference for the polygon formula.
double
triangleFormFactorByQuadrature(glm::dvec3 p, glm::dvec3 n, glm::dvec3 a, glm::dvec3 b, glm::dvec3 c,
                               int cells,
                               double maxDistance = std::numeric_limits<double>::infinity()) {
    const glm::dvec3 t =
        glm::normalize(std::abs(n.x) < 0.9 ? glm::cross(n, {1, 0, 0}) : glm::cross(n, {0, 1, 0}));
    const glm::dvec3 s = glm::cross(n, t);
    long hits = 0;
    for (int i = 0; i < cells; ++i)
        for (int j = 0; j < cells; ++j) {
            const double u = (i + 0.5) / cells, phi = 2 * std::numbers::pi * (j + 0.5) / cells;
            const double sinT = std::sqrt(u), cosT = std::sqrt(1 - u); // cosine-weighted
            const glm::dvec3 d = sinT * std::cos(phi) * t + sinT * std::sin(phi) * s + cosT * n;
            // Möller–Trumbore
            const glm::dvec3 e1 = b - a, e2 = c - a, q = glm::cross(d, e2);
            const double det = glm::dot(e1, q);
            if (std::abs(det) < 1e-15) continue;
            const glm::dvec3 o = p - a;
            const double bu = glm::dot(o, q) / det;
            const glm::dvec3 r = glm::cross(o, e1);
            const double bv = glm::dot(d, r) / det, dist = glm::dot(e2, r) / det;
            hits += bu >= 0 && bv >= 0 && bu + bv <= 1 && dist > 0 && dist <= maxDistance;
        }
    return double(hits) / (double(cells) * cells);
}
} // namespace

// Lambert's polygon formula, clipped to the horizon, against the quadrature of the
// hemisphere and a closed form: the unit square 1 above the receiver (the hemicube's top
// face, 0.5541), a triangle across the horizon (only its upper part counts), one behind the
// receiver's plane (0), one with the receiver at a corner (0).
TEST(DiskAo, TheTriangleFormFactorIsLambertsPolygonFormula) {
    using glsl::triangleFormFactor;
    const glm::vec3 p(0.0f), up(0, 1, 0);
    const float square = triangleFormFactor(p, up, {-1, 1, -1}, {1, 1, -1}, {1, 1, 1}) +
                         triangleFormFactor(p, up, {-1, 1, -1}, {1, 1, 1}, {-1, 1, 1});
    const double x = 1 / std::sqrt(2.0);
    EXPECT_NEAR(square, 4 / std::numbers::pi * x * std::atan(x), 1e-5);
    struct Case {
        glm::vec3 n, a, b, c;
    };
    const Case cases[] = {
        {up, {-1, -0.5f, 1}, {1.5f, 0.8f, 1.2f}, {0.2f, 1.0f, 0.7f}},
        {glm::normalize(glm::vec3(0.3f, 1, -0.2f)), {2, 0.1f, -1}, {0.5f, 1.5f, -0.5f}, {1, -1, 1}},
        {up, {0.3f, 0.2f, 0.1f}, {0.6f, 0.25f, 0.2f}, {0.4f, 0.3f, 0.5f}}};
    for (const Case& k : cases) {
        const double ref = triangleFormFactorByQuadrature(p, k.n, k.a, k.b, k.c, 1500);
        EXPECT_NEAR(triangleFormFactor(p, k.n, k.a, k.b, k.c), ref, 2e-4);
        EXPECT_GT(ref, 0.005);
    }
    EXPECT_EQ(triangleFormFactor(p, up, {-1, -1, -1}, {1, -1, -1}, {0, -2, 1}), 0.0f);
    EXPECT_EQ(triangleFormFactor(p, up, {0, 0, 0}, {1, 1, 0}, {0, 1, 1}), 0.0f);
}

// With a max distance D a triangle counts by its part within D of the receiver (its plane's
// disk of radius sqrt(D² − h²), as an octagon of the disk's area): against the quadrature of
// the hemisphere counting hits within D, for triangles wholly within, straddling (a large
// wall beside the receiver, a floor under it) and wholly beyond D.
TEST(DiskAo, TheFormFactorWithinAMaxDistanceCountsThePartWithinIt) {
    using glsl::triangleFormFactorWithin;
    const glm::vec3 p(0.0f), up(0, 1, 0);
    struct Case {
        glm::vec3 n, a, b, c;
        float maxDistance;
    };
    const Case cases[] = {
        {up, {-1, -0.5f, 1}, {1.5f, 0.8f, 1.2f}, {0.2f, 1.0f, 0.7f}, 10.0f}, // wholly within
        {up, {0.3f, -1, -8}, {0.3f, 9, -8}, {0.3f, -1, 12}, 0.5f},           // a wall at 0.3
        {up, {0.3f, -1, -8}, {0.3f, 9, -8}, {0.3f, -1, 12}, 1.5f},
        {glm::normalize(glm::vec3(0.3f, 1, -0.2f)),
         {2, 0.1f, -1},
         {0.5f, 1.5f, -0.5f},
         {1, -1, 1},
         1.2f},
        {glm::vec3(0, -1, 0), {-9, -0.2f, -9}, {-9, -0.2f, 9}, {9, -0.2f, 0}, 0.6f}}; // a ceiling
    double teeth = 0;
    for (const Case& k : cases) {
        const glm::vec3 face = glm::normalize(glm::cross(k.b - k.a, k.c - k.a));
        const glm::vec3 faceNormal = glm::dot(face, p - k.a) > 0 ? face : -face;
        glm::vec3 b = k.b, c = k.c;
        if (faceNormal != face) std::swap(b, c);
        const double ref =
            triangleFormFactorByQuadrature(p, k.n, k.a, b, c, 1500, double(k.maxDistance));
        const double got = triangleFormFactorWithin(p, k.n, k.a, b, c, faceNormal, k.maxDistance);
        EXPECT_NEAR(got, ref, 0.004 + 0.01 * ref) << k.maxDistance;
        EXPECT_GT(ref, 0.005);
        teeth = std::max(teeth, std::abs(glsl::triangleFormFactor(p, k.n, k.a, b, c) - ref));
    }
    EXPECT_GT(teeth, 0.1); // the whole triangles would be far off
    // Wholly beyond D: nothing; D beyond every corner: the plain form factor.
    const glm::vec3 a(0.3f, -1, -8), b(0.3f, -1, 12), c(0.3f, 9, -8);
    const glm::vec3 fn = glm::normalize(glm::cross(b - a, c - a));
    ASSERT_GT(glm::dot(fn, p - a), 0.0f);
    EXPECT_EQ(triangleFormFactorWithin(p, up, a, b, c, fn, 0.29f), 0.0f);
    EXPECT_EQ(triangleFormFactorWithin(p, up, a, b, c, fn, 100.0f),
              glsl::triangleFormFactor(p, up, a, b, c));
}

// With a max distance the tree still converges to the brute force as ε grows (the same
// elements within D, every node opened), and the triangle leaves agree with rays cut at D.
TEST(DiskAo, TheMaxDistanceIsTheRayTracers) {
    Mesh m = makeTorus({0, 0, 0}, 2.0f, 0.7f, 40);
    m.append(makeQuad({-4, -0.75f, 4}, {8, 0, 0}, {0, 0, -8}, 8));
    const DiskElements e = diskElements(m);
    DiskAoParams p;
    p.maxDistance = 0.8f;
    DiskHierarchyParams exact;
    exact.epsilon = 1e6f;
    const std::vector<float> brute = diskAoBruteForce(e, p);
    EXPECT_LE(rmse(diskAoHierarchy(e, buildDiskTree(e), p, exact), brute), 1e-5);
    DiskAoParams unlimited;
    EXPECT_GT(rmse(diskAoBruteForce(e, unlimited), brute), 0.02); // D matters here

    EmbreeDevice device;
    const EmbreeScene scene(device, m);
    AoParams rays;
    rays.samples = 1024;
    rays.maxDistance = 0.8f;
    const VertexAo reference = bakeVertexAo(scene, m, rays, false);
    EXPECT_LE(rmse(diskAoTriangles(m, p), reference.ao), 0.03);
}

// The triangle leaves are exact where vertex disks are not: under a single quad of 2
// triangles (4 vertices) the receiver gets the square's closed form with the leaves, and
// something far off with the disks; under a sphere, 1 − (r/h)².
TEST(DiskAo, TriangleLeavesAreExactInTheNearField) {
    Mesh m = makeQuad({-1, 1, 1}, {2, 0, 0}, {0, 0, -2}, 1); // faces +y: turn it down
    for (auto& t : m.triangles) std::swap(t.y, t.z);
    for (auto& nrm : m.normals) nrm = -nrm;
    const std::size_t r = m.vertexCount();
    Mesh floor; // a tiny triangle with the receiver at its first corner, facing up
    floor.positions = {{0, 0, 0}, {1e-3f, 0, 0}, {0, 0, -1e-3f}};
    floor.normals = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
    floor.triangles = {{0, 1, 2}};
    m.append(floor);
    const double x = 1 / std::sqrt(2.0), exact = 1 - 4 / std::numbers::pi * x * std::atan(x);
    const DiskAoParams p;
    EXPECT_NEAR(diskAoTriangles(m, p)[r], exact, 1e-5);
    const DiskElements e = diskElements(m);
    EXPECT_GT(std::abs(diskAoHierarchy(e, buildDiskTree(e), p)[r] - exact), 0.05);

    // Under a sphere the far parts are still disks (the tree's parents): within 0.015 at the
    // default ε = 8; with ε = 30 nearly every triangle is a leaf, and what is left (0.002) is
    // the 48-segment polyhedron, inscribed in the sphere.
    DiskHierarchyParams fine;
    fine.epsilon = 30.0f;
    for (float h : {1.5f, 2.0f, 4.0f}) {
        Mesh s = makeSphere({0, h, 0}, 1.0f, 48);
        const std::size_t at = s.vertexCount();
        s.append(floor);
        const float k = 1.0f / h;
        EXPECT_NEAR(diskAoTriangles(s, p)[at], 1 - k * k, 0.015) << h;
        EXPECT_NEAR(diskAoTriangles(s, p, fine)[at], 1 - k * k, 0.004) << h;
    }
}

// On a smooth mesh the leaves agree with the ray tracer as well as the disks do, and
// two passes stay close to it.
TEST(DiskAo, TriangleLeavesOnATorusAgreeWithTheRayTracer) {
    const Mesh m = makeTorus({0, 0, 0}, 2.0f, 0.7f, 64);
    EmbreeDevice device;
    const EmbreeScene scene(device, m);
    AoParams rays;
    rays.samples = 1024;
    const VertexAo reference = bakeVertexAo(scene, m, rays, false);
    DiskAoParams p;
    EXPECT_LE(rmse(diskAoTriangles(m, p), reference.ao), 0.012);
    p.passes = 2;
    EXPECT_LE(rmse(diskAoTriangles(m, p), reference.ao), 0.03);
}

// The per-pixel evaluation at the vertices is the per-vertex one (the own triangles skipped
// by their plane instead of their index), in one pass and in two.
TEST(DiskAo, ThePerPointEvaluationAtTheVerticesIsThePerVertexOne) {
    Mesh m = makeTorus({0, 0, 0}, 2.0f, 0.7f, 24);
    m.append(makeQuad({-4, -0.8f, 4}, {8, 0, 0}, {0, 0, -8}, 6));
    const DiskElements e = diskElements(m);
    for (int passes : {1, 2, 3}) {
        DiskAoParams p;
        p.passes = passes;
        const std::vector<float> atVertices = diskAoTriangles(m, p);
        const std::vector<float> atPoints = diskAoTrianglesAt(m, p, {}, e.positions, e.normals);
        ASSERT_EQ(atPoints.size(), atVertices.size());
        EXPECT_LE(rmse(atPoints, atVertices), 1e-4) << passes;
    }
}

// A point inside a floor triangle (not a vertex) under a sphere: 1 − (r/h)², as for a vertex.
// Its own triangle, whose polygon formula would count the half plane around it, casts nothing
// (without the plane test the point would be about 0.5 darker).
TEST(DiskAo, APointInsideAFloorTriangleUnderASphereGetsTheClosedForm) {
    for (float h : {1.5f, 2.0f, 4.0f}) {
        Mesh m = makeSphere({0.31f, h, 0.17f}, 1.0f, 48);
        m.append(makeQuad({-6, 0, 6}, {12, 0, 0}, {0, 0, -12}, 4));
        const glm::vec3 point(0.31f, 0, 0.17f), up(0, 1, 0);
        const float k = 1.0f / h;
        const std::vector<float> ao = diskAoTrianglesAt(m, {}, {}, {&point, 1}, {&up, 1}, 1e-6f);
        EXPECT_NEAR(ao[0], 1 - k * k, 0.015) << h;
    }
    // Away from the sphere the floor is open.
    Mesh m = makeQuad({-6, 0, 6}, {12, 0, 0}, {0, 0, -12}, 4);
    const glm::vec3 point(0.31f, 0, 0.17f), up(0, 1, 0);
    EXPECT_NEAR(diskAoTrianglesAt(m, {}, {}, {&point, 1}, {&up, 1})[0], 1.0f, 1e-6);
}

namespace {
// Every node's bound holds its subtree's element centres (and, with `reach`, each reach its
// triangles' corners).
void expectBoundsHold(const DiskTree& tree, const DiskElements& e, const Mesh* mesh = nullptr,
                      const std::vector<float>* reach = nullptr) {
    const auto& nodes = tree.nodes;
    for (std::size_t i = 0; i < nodes.size(); ++i)
        for (std::size_t j = i; j < std::size_t(nodes[i].skip); ++j) {
            if (nodes[j].element < 0) continue;
            const std::size_t el = std::size_t(nodes[j].element);
            ASSERT_LE(glm::distance(nodes[i].position, e.positions[el]),
                      nodes[i].boundRadius * 1.0001f + 1e-6f);
            if (!reach) continue;
            const glm::uvec3 f = mesh->triangles[el];
            for (unsigned v : {f.x, f.y, f.z})
                ASSERT_LE(glm::distance(nodes[i].position, mesh->positions[v]),
                          (*reach)[i] * 1.0001f + 1e-6f);
        }
}
} // namespace

// A deforming mesh's tree is refitted, not rebuilt: refitting on the pose it was built for
// changes nothing (the build ends with the same refit: it reads no stale state); on a bent
// pose the bounds still hold and the AO stays within 0.01 of a rebuilt tree's (the splits,
// not the disks, are what a refit keeps).
TEST(DiskAo, ARefittedTreeIsTheBuiltOneAndFollowsADeformation) {
    Mesh m = makeTorus({0, 0, 0}, 2.0f, 0.7f, 48);
    const DiskElements e = diskElements(m);
    DiskTree refit = buildDiskTree(e);
    const DiskTree built = refit;
    refitDiskTree(refit, e);
    ASSERT_EQ(refit.nodes.size(), built.nodes.size());
    for (std::size_t i = 0; i < built.nodes.size(); ++i) {
        EXPECT_EQ(refit.nodes[i].position, built.nodes[i].position);
        EXPECT_EQ(refit.nodes[i].normal, built.nodes[i].normal);
        EXPECT_EQ(refit.nodes[i].area, built.nodes[i].area);
        EXPECT_EQ(refit.nodes[i].boundRadius, built.nodes[i].boundRadius);
    }
    // Bend the torus about the z axis and stretch it along y.
    Mesh bent = m;
    for (glm::vec3& p : bent.positions) {
        const float a = 0.25f * p.x;
        p = glm::vec3(std::sin(a) * (4.0f + p.y) - 0.0f, 1.5f * std::cos(a) * (4.0f + p.y), p.z);
    }
    const DiskElements eb = diskElements(bent);
    refitDiskTree(refit, eb);
    expectBoundsHold(refit, eb);
    const std::vector<float> a = diskAoHierarchy(eb, refit, DiskAoParams{});
    const std::vector<float> b = diskAoHierarchy(eb, buildDiskTree(eb), DiskAoParams{});
    EXPECT_LE(rmse(a, b), 0.01);
    EXPECT_GT(rmse(a, diskAoHierarchy(e, built, DiskAoParams{})), 0.01); // it did move
    DiskElements fewer = eb;
    fewer.positions.pop_back();
    fewer.normals.pop_back();
    fewer.areas.pop_back();
    EXPECT_THROW(refitDiskTree(refit, fewer), std::logic_error);

    // The triangle tree too: its reach holds every corner.
    DiskTriangleTree t = buildDiskTriangleTree(m);
    const DiskTriangleTree tb = t;
    refitDiskTriangleTree(t, m);
    EXPECT_EQ(t.reach, tb.reach);
    refitDiskTriangleTree(t, bent);
    expectBoundsHold(t.tree, t.faces, &bent, &t.reach);
}
