// Flying Edges against closed forms: a sphere's area and topology, the Marschner–Lobb
// field's surface and normals, closed surfaces on random (ambiguous-face) volumes, the
// asymptotic decider's joins, and VTK's vtkFlyingEdges3D on the stent CT where VTK is
// installed.
#include "chiaro/core/error.h"
#include "chiaro/volume/cube_cases.h"
#include "chiaro/volume/isosurface.h"
#include "chiaro/volume/volume_io.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <functional>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>
#include <map>
#include <numbers>
#include <random>
#include <set>
#include <tbb/global_control.h>

namespace fs = std::filesystem;
using namespace chiaro;

namespace {

/// n³ samples of f over [lo, hi]³ (sample centres at the ends), with that voxel-to-world map.
Volume sampled(int n, double lo, double hi, const std::function<double(glm::dvec3)>& f) {
    Volume v;
    v.size = glm::ivec3(n);
    const double h = (hi - lo) / (n - 1);
    v.toWorld.axes = glm::dmat3(h);
    v.toWorld.origin = glm::dvec3(lo);
    v.values.resize(v.voxelCount());
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i)
                v.values[v.index(i, j, k)] = float(f(v.toWorld.apply({i, j, k})));
    return v;
}

struct Topology {
    std::size_t boundaryEdges = 0;    ///< edges with one triangle
    std::size_t overusedEdges = 0;    ///< edges with more than two
    std::size_t misorientedEdges = 0; ///< a directed edge used twice (inconsistent winding)
    long long euler = 0;              ///< V − E + F over the referenced vertices
    std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary;
};

Topology topologyOf(const Mesh& m) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
    for (const auto& t : m.triangles)
        for (int e = 0; e < 3; ++e) ++directed[{t[e], t[(e + 1) % 3]}];
    Topology topo;
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> undirected;
    for (const auto& [e, n] : directed) {
        if (n > 1) ++topo.misorientedEdges;
        undirected[{std::min(e.first, e.second), std::max(e.first, e.second)}] += n;
    }
    for (const auto& [e, n] : undirected) {
        if (n == 1) {
            ++topo.boundaryEdges;
            topo.boundary.push_back(e);
        }
        if (n > 2) ++topo.overusedEdges;
    }
    std::vector<bool> used(m.positions.size(), false);
    for (const auto& t : m.triangles) used[t.x] = used[t.y] = used[t.z] = true;
    const long long v = std::count(used.begin(), used.end(), true);
    topo.euler = v - (long long)undirected.size() + (long long)m.triangles.size();
    return topo;
}

/// Connected components of the triangles (sharing vertices).
int components(const Mesh& m) {
    std::vector<std::uint32_t> parent(m.positions.size());
    for (std::uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
    std::function<std::uint32_t(std::uint32_t)> find = [&](std::uint32_t x) {
        return parent[x] == x ? x : parent[x] = find(parent[x]);
    };
    for (const auto& t : m.triangles) {
        parent[find(t.y)] = find(t.x);
        parent[find(t.z)] = find(t.x);
    }
    std::set<std::uint32_t> roots;
    for (const auto& t : m.triangles) roots.insert(find(t.x));
    return int(roots.size());
}

} // namespace

TEST(CubeCases, TablesAreClosedPolygonsOfTheRightSize) {
    int centred = 0;
    for (unsigned c = 0; c < 256; ++c)
        for (unsigned mask = 0; mask < 64; ++mask) centred += cubeCase(c, mask).centreCount > 0;
    std::printf("%d of the 16384 (configuration, join mask) cases need a centre vertex\n", centred);
    for (unsigned c = 1; c < 255; ++c) {
        const CubeCase& cc = cubeCase(c);
        EXPECT_EQ(cc.centreCount, 0) << c; // the classic rule never needs one
        EXPECT_GT(cc.triangleCount, 0) << c;
        // Every crossed edge is used; no other.
        std::array<int, 12> uses{};
        for (int t = 0; t < cc.triangleCount; ++t)
            for (const auto e : cc.triangles[std::size_t(t)]) ++uses[e];
        for (int e = 0; e < 12; ++e) {
            const int a = e < 4   ? 2 * e
                          : e < 8 ? ((e - 4) & 1) | (((e - 4) >> 1) << 2)
                                  : ((e - 8) & 1) | (((e - 8) >> 1) << 1);
            const int b = a | (e < 4 ? 1 : e < 8 ? 2 : 4);
            const bool crossed = ((c >> a) & 1) != ((c >> b) & 1);
            EXPECT_EQ(uses[std::size_t(e)] > 0, crossed) << "config " << c << " edge " << e;
        }
    }
    // The classic shapes' counts: a lone corner 1 triangle, an edge 2, a face's diagonal
    // pair separated 2 (joined by the decider: 4), a face 2, three corners of a face 3.
    EXPECT_EQ(cubeCase(0x01).triangleCount, 1);
    EXPECT_EQ(cubeCase(0x03).triangleCount, 2);
    EXPECT_EQ(cubeCase(0x09).triangleCount, 2);
    EXPECT_EQ(ambiguousFaces(0x09), 1u << 4); // corners 0 and 3: the −z face
    EXPECT_EQ(cubeCase(0x09, 1u << 4).triangleCount, 4);
    EXPECT_EQ(cubeCase(0x0f).triangleCount, 2);
    EXPECT_EQ(cubeCase(0x07).triangleCount, 3);
    // The decider is symmetric: the two cubes sharing a face see its corners in opposite
    // orders and get the same answer.
    EXPECT_EQ(insideCornersJoined(0.5f, -0.2f, 0.3f, -0.9f),
              insideCornersJoined(-0.9f, 0.3f, -0.2f, 0.5f));
    EXPECT_TRUE(insideCornersJoined(0.9f, -0.1f, 0.9f, -0.1f));  // saddle inside
    EXPECT_FALSE(insideCornersJoined(0.1f, -0.9f, 0.1f, -0.9f)); // saddle outside
}

TEST(Isosurface, SphereAt256HasItsAreaAndIsAClosedOrientableSphere) {
    const double r = 0.8;
    const Volume v = sampled(256, -1, 1, [&](glm::dvec3 p) { return r - glm::length(p); });
    IsosurfaceStats stats;
    const Mesh m = extractIsosurface(v, {0.0f}, &stats);
    const double exact = 4 * std::numbers::pi * r * r;
    std::printf("sphere SDF at 256^3: %zu triangles, area %.6f vs 4 pi r^2 %.6f (%.3f%%)\n",
                stats.triangles, stats.area, exact, 100 * (stats.area / exact - 1));
    EXPECT_LT(std::abs(stats.area / exact - 1), 0.005) << stats.area << " vs " << exact;
    EXPECT_GT(stats.triangles, 300000u);
    const Topology t = topologyOf(m);
    EXPECT_EQ(t.boundaryEdges, 0u);
    EXPECT_EQ(t.overusedEdges, 0u);
    EXPECT_EQ(t.misorientedEdges, 0u);
    EXPECT_EQ(t.euler, 2); // one sphere: genus 0
    // Vertices on the sphere; normals and windings point out.
    double worst = 0, worstAngle = 0;
    for (std::size_t i = 0; i < m.positions.size(); ++i) {
        const glm::dvec3 p = m.positions[i];
        worst = std::max(worst, std::abs(glm::length(p) - r));
        worstAngle = std::max(worstAngle, std::acos(std::min(1.0, glm::dot(glm::dvec3(m.normals[i]),
                                                                           glm::normalize(p)))));
    }
    EXPECT_LT(worst, 1e-4); // the SDF is linear along the edges but for its curvature
    EXPECT_LT(worstAngle * 180 / std::numbers::pi, 0.5);
    std::size_t inward = 0;
    for (const auto& tri : m.triangles) {
        const glm::dvec3 a = m.positions[tri.x], b = m.positions[tri.y], c = m.positions[tri.z];
        if (glm::dot(glm::cross(b - a, c - a), a + b + c) < 0) ++inward;
    }
    EXPECT_EQ(inward, 0u);
}

TEST(Isosurface, TorusHasGenusOneAndTheSameMeshOnAnyThreadCount) {
    const auto torus = [](glm::dvec3 p) {
        const double q = std::hypot(p.x, p.z) - 0.6;
        return 0.25 - std::hypot(q, p.y);
    };
    const Volume v = sampled(96, -1, 1, torus);
    for (const IsoTopology topo : {IsoTopology::Classic, IsoTopology::Asymptotic}) {
        IsosurfaceParams p{0.0f, topo};
        const Mesh all = extractIsosurface(v, p);
        Mesh one;
        {
            tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
            one = extractIsosurface(v, p);
        }
        EXPECT_EQ(all.positions, one.positions);
        EXPECT_EQ(all.normals, one.normals);
        EXPECT_EQ(all.triangles, one.triangles);
        const Topology t = topologyOf(all);
        EXPECT_EQ(t.boundaryEdges, 0u);
        EXPECT_EQ(t.euler, 0); // a torus
        EXPECT_LT(
            std::abs(meshArea(all) / (4 * std::numbers::pi * std::numbers::pi * 0.6 * 0.25) - 1),
            0.005);
    }
}

TEST(Isosurface, MarschnerLobbSurfaceAndNormals) {
    // Marschner & Lobb 1994: a test signal with most of its energy near the Nyquist rate of
    // the classic 41³ sampling; iso 0.5 on [−1, 1]³ with f_M = 6, α = 0.25.
    const double fm = 6, alpha = 0.25, pi = std::numbers::pi;
    const auto ml = [&](glm::dvec3 p) {
        const double rr = std::cos(2 * pi * fm * std::cos(pi * std::hypot(p.x, p.y) / 2));
        return (1 - std::sin(pi * p.z / 2) + alpha * (1 + rr)) / (2 * (1 + alpha));
    };
    const auto grad = [&](glm::dvec3 p) {
        const double e = 1e-6;
        return glm::dvec3(ml(p + glm::dvec3(e, 0, 0)) - ml(p - glm::dvec3(e, 0, 0)),
                          ml(p + glm::dvec3(0, e, 0)) - ml(p - glm::dvec3(0, e, 0)),
                          ml(p + glm::dvec3(0, 0, e)) - ml(p - glm::dvec3(0, 0, e))) /
               (2 * e);
    };
    // The distance of each vertex from the true surface (|f − 0.5| / |∇f|) and its normal's
    // angle to the true one, in units of the voxel size, as the sampling is refined.
    double previous = 1e9;
    for (const int n : {41, 81, 161}) {
        const Volume v = sampled(n, -1, 1, ml);
        const Mesh m = extractIsosurface(v, {0.5f});
        const double h = 2.0 / (n - 1);
        double distance = 0, angle = 0;
        for (std::size_t i = 0; i < m.positions.size(); ++i) {
            const glm::dvec3 p = m.positions[i], g = grad(p);
            distance += std::abs(ml(p) - 0.5) / glm::length(g);
            angle += std::acos(
                std::clamp(glm::dot(glm::dvec3(m.normals[i]), -glm::normalize(g)), -1.0, 1.0));
        }
        distance /= double(m.positions.size());
        angle = angle / double(m.positions.size()) * 180 / pi;
        std::printf("Marschner-Lobb %d^3: %zu triangles, mean distance %.4f voxels, mean normal "
                    "error %.2f deg\n",
                    n, m.triangles.size(), distance / h, angle);
        EXPECT_LT(distance, previous); // converges
        previous = distance;
        if (n == 161) {
            EXPECT_LT(distance / h, 0.03); // 0.12 voxels at 41³: the error falls as h²
            EXPECT_LT(angle, 2.0);
        }
        // Open only where it meets the domain's boundary.
        const Topology t = topologyOf(m);
        EXPECT_EQ(t.overusedEdges, 0u);
        EXPECT_EQ(t.misorientedEdges, 0u);
        for (const auto& [a, b] : t.boundary) {
            const glm::dvec3 pa = m.positions[a], pb = m.positions[b];
            const auto onBoundary = [](glm::dvec3 p) {
                return std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}) > 1 - 1e-6;
            };
            ASSERT_TRUE(onBoundary(pa) && onBoundary(pb));
        }
    }
}

TEST(Isosurface, RandomVolumesAreClosedWithEitherFaceRule) {
    // White noise: a third of the crossed cubes have an ambiguous face. Padded with outside
    // samples so that every surface closes inside the grid.
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1, 1);
    for (int trial = 0; trial < 4; ++trial) {
        Volume v;
        v.size = glm::ivec3(18);
        v.values.assign(v.voxelCount(), -1.0f);
        for (int k = 1; k < 17; ++k)
            for (int j = 1; j < 17; ++j)
                for (int i = 1; i < 17; ++i) v.values[v.index(i, j, k)] = u(rng);
        for (const IsoTopology topo :
             {IsoTopology::Classic, IsoTopology::Asymptotic, IsoTopology::Mc33}) {
            IsosurfaceStats s;
            const Mesh m = extractIsosurface(v, {0.0f, topo}, &s);
            const Topology t = topologyOf(m);
            EXPECT_GT(s.ambiguousFaces, 1000u);
            EXPECT_EQ(t.boundaryEdges, 0u) << isoTopologyName(topo);
            EXPECT_EQ(t.overusedEdges, 0u) << isoTopologyName(topo);
            EXPECT_EQ(t.misorientedEdges, 0u) << isoTopologyName(topo);
        }
    }
}

TEST(Isosurface, AsymptoticDeciderJoinsWhereTheSaddleIsInside) {
    // Two cubes sharing the face x = 1, whose diagonal corners are inside; the bilinear
    // saddle on that face is (ac − bd)/(a + c − b − d) = (0.81 − 0.01)/2 = 0.4 > 0: inside.
    // Around it everything is outside, so the classic rule cuts the surface into two pieces
    // (one per inside corner, each a closed cap of both cubes) and the decider makes one.
    Volume v;
    v.size = {3, 2, 2};
    v.values.assign(12, -1.0f);
    v.values[v.index(1, 0, 0)] = 0.9f;
    v.values[v.index(1, 1, 1)] = 0.9f;
    v.values[v.index(1, 1, 0)] = -0.1f;
    v.values[v.index(1, 0, 1)] = -0.1f;
    const Mesh classic = extractIsosurface(v, {0.0f, IsoTopology::Classic});
    const Mesh decided = extractIsosurface(v, {0.0f, IsoTopology::Asymptotic});
    EXPECT_EQ(components(classic), 2);
    EXPECT_EQ(components(decided), 1);
    // With the saddle outside (the outside pair's product larger), the decider separates.
    v.values[v.index(1, 0, 0)] = v.values[v.index(1, 1, 1)] = 0.1f;
    v.values[v.index(1, 1, 0)] = v.values[v.index(1, 0, 1)] = -0.9f;
    EXPECT_EQ(components(extractIsosurface(v, {0.0f, IsoTopology::Asymptotic})), 2);
}

TEST(CubeCases, TunnelsKeepTheLoopsAndAreAnnuli) {
    // Every tube case meets the cube's faces in the same directed segments as the case it
    // replaces (so its neighbours' triangles still match it), and its two discs (χ = 2)
    // become an annulus (χ = 0).
    const CubeCaseTable table = cubeCaseTable();
    int tunnels = 0;
    const auto boundary = [](const CubeCase& c) {
        std::map<std::pair<int, int>, int> directed;
        for (int t = 0; t < c.triangleCount; ++t)
            for (int e = 0; e < 3; ++e)
                ++directed[{c.triangles[std::size_t(t)][std::size_t(e)],
                            c.triangles[std::size_t(t)][std::size_t((e + 1) % 3)]}];
        std::set<std::pair<int, int>> out; // directed edges whose reverse is absent
        for (const auto& [e, n] : directed) {
            EXPECT_EQ(n, 1) << "a directed edge used twice";
            if (!directed.count({e.second, e.first})) out.insert(e);
        }
        return out;
    };
    const auto euler = [](const CubeCase& c) {
        std::set<int> v;
        std::set<std::pair<int, int>> e;
        for (int t = 0; t < c.triangleCount; ++t)
            for (int k = 0; k < 3; ++k) {
                const int a = c.triangles[std::size_t(t)][std::size_t(k)],
                          b = c.triangles[std::size_t(t)][std::size_t((k + 1) % 3)];
                v.insert(a);
                e.insert({std::min(a, b), std::max(a, b)});
            }
        return int(v.size()) - int(e.size()) + int(c.triangleCount);
    };
    for (unsigned i = 0; i < 256 * 64; ++i)
        for (unsigned t = table.tunnelFirst[i]; t < table.tunnelFirst[i + 1]; ++t) {
            const CubeCase& base = table.cases[i];
            const CubeCase& tube = table.tunnels[t].cube;
            ASSERT_EQ(boundary(tube), boundary(base)) << "config " << i / 64 << " mask " << i % 64;
            EXPECT_EQ(euler(tube), euler(base) - 2) << "config " << i / 64 << " mask " << i % 64;
            ++tunnels;
        }
    std::printf("%d tube cases\n", tunnels);
    EXPECT_GT(tunnels, 0);
}

TEST(Isosurface, Mc33TunnelJoinsCornersThroughTheCube) {
    // Case 4: corners 0 and 7 of the middle cube inside, its other six slightly outside, all
    // else far outside. No face is ambiguous; the trilinear interpolant is 0.175 > 0 at the
    // cube's centre, so the two corners are one inside region through the interior: MC33
    // draws one closed surface (a tube through the cube), the face rules two.
    Volume v;
    v.size = glm::ivec3(4);
    v.values.assign(v.voxelCount(), -1.0f);
    for (int c = 0; c < 8; ++c)
        v.values[v.index(1 + (c & 1), 1 + (c >> 1 & 1), 1 + (c >> 2))] = -0.1f;
    v.values[v.index(1, 1, 1)] = v.values[v.index(2, 2, 2)] = 1.0f;
    for (const IsoTopology topo : {IsoTopology::Classic, IsoTopology::Asymptotic})
        EXPECT_EQ(components(extractIsosurface(v, {0.0f, topo})), 2) << isoTopologyName(topo);
    const Mesh tube = extractIsosurface(v, {0.0f, IsoTopology::Mc33});
    const Topology t = topologyOf(tube);
    EXPECT_EQ(components(tube), 1);
    EXPECT_EQ(t.boundaryEdges + t.overusedEdges + t.misorientedEdges, 0u);
    EXPECT_EQ(t.euler, 2); // one sphere
    // And a tube, not a twisted band: each triangle faces the way its gradient normals do.
    for (const auto& tri : tube.triangles) {
        const glm::vec3 a = tube.positions[tri.x], b = tube.positions[tri.y],
                        c = tube.positions[tri.z];
        const glm::vec3 n = tube.normals[tri.x] + tube.normals[tri.y] + tube.normals[tri.z];
        EXPECT_GT(glm::dot(glm::cross(b - a, c - a), n), 0.0f);
    }
    // With the six at −0.5 the centre is −0.125 and no plane across the cube joins them.
    for (int c = 1; c < 7; ++c)
        v.values[v.index(1 + (c & 1), 1 + (c >> 1 & 1), 1 + (c >> 2))] = -0.5f;
    EXPECT_EQ(components(extractIsosurface(v, {0.0f, IsoTopology::Mc33})), 2);
}

namespace {

/// The sign regions (value ≥ 0 and < 0) of the trilinear interpolant of corner values `c`
/// over the unit cube, counted on an n³ grid of samples with 6-connected flood fill: the
/// ground truth for the number of surface pieces in the cube (a ball cut by p disjoint
/// pieces, discs or tubes, falls into p + 1 regions).
int trilinearRegions(const float c[8], int n) {
    std::vector<int> label(std::size_t(n) * n * n, -1);
    std::vector<bool> in(label.size());
    for (int k = 0; k < n; ++k)
        for (int j = 0; j < n; ++j)
            for (int i = 0; i < n; ++i) {
                const float x = float(i) / float(n - 1), y = float(j) / float(n - 1),
                            z = float(k) / float(n - 1);
                float f = 0;
                for (int q = 0; q < 8; ++q)
                    f += c[q] * ((q & 1) ? x : 1 - x) * ((q & 2) ? y : 1 - y) *
                         ((q & 4) ? z : 1 - z);
                in[(std::size_t(k) * n + j) * n + i] = f >= 0;
            }
    int regions = 0;
    std::vector<std::size_t> stack;
    for (std::size_t s = 0; s < label.size(); ++s) {
        if (label[s] >= 0) continue;
        label[s] = regions;
        stack.push_back(s);
        while (!stack.empty()) {
            const std::size_t p = stack.back();
            stack.pop_back();
            const int i = int(p % n), j = int(p / n % n), k = int(p / n / n);
            const int nb[6][3] = {{i - 1, j, k}, {i + 1, j, k}, {i, j - 1, k},
                                  {i, j + 1, k}, {i, j, k - 1}, {i, j, k + 1}};
            for (const auto& q : nb) {
                if (q[0] < 0 || q[1] < 0 || q[2] < 0 || q[0] >= n || q[1] >= n || q[2] >= n)
                    continue;
                const std::size_t r = (std::size_t(q[2]) * n + q[1]) * n + q[0];
                if (label[r] < 0 && in[r] == in[p]) {
                    label[r] = regions;
                    stack.push_back(r);
                }
            }
        }
        ++regions;
    }
    return regions;
}

} // namespace

TEST(Isosurface, Mc33HasTheTrilinearInterpolantsTopologyInEachCube) {
    // Random single cubes whose configuration has an interior ambiguity (some join mask
    // allows a tube): the surface's pieces in the cube against the interpolant's sign regions
    // counted on a 64³ grid. The grid can miss a neck thinner than its spacing, so a few
    // disagreements near such degenerate cubes are allowed (the one this seed gives is right
    // at 128³); the face rules alone disagree wherever a tunnel exists.
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    const CubeCaseTable table = cubeCaseTable();
    int tested = 0, tunnels = 0, wrongMc33 = 0, wrongAsymptotic = 0;
    while (tested < 400) {
        float c[8];
        unsigned config = 0;
        // Cubed magnitudes: a few corners dominate, as around the thin necks and waists
        // where tunnels open (uniform values rarely make one).
        for (int q = 0; q < 8; ++q) {
            const float x = u(rng);
            c[q] = x * x * x;
            config |= unsigned(c[q] >= 0) << q;
        }
        if (!table.interior[config]) continue;
        ++tested;
        Volume v;
        v.size = glm::ivec3(2);
        v.values.assign(c, c + 8);
        const int truth = trilinearRegions(c, 64);
        const int mc33 = components(extractIsosurface(v, {0.0f, IsoTopology::Mc33}));
        const int asym = components(extractIsosurface(v, {0.0f, IsoTopology::Asymptotic}));
        tunnels += mc33 < asym;
        wrongMc33 += truth != mc33 + 1;
        wrongAsymptotic += truth != asym + 1;
    }
    std::printf("MC33 interior test: %d random cubes with an interior ambiguity, %d tunnels; "
                "pieces + 1 != the interpolant's regions (64^3 flood fill): MC33 %d, face test "
                "only %d\n",
                tested, tunnels, wrongMc33, wrongAsymptotic);
    EXPECT_GT(tunnels, 10);
    EXPECT_LE(wrongMc33, 2);
    EXPECT_GE(wrongAsymptotic, tunnels - 2);
}

TEST(Isosurface, ValueOutsideTheRangeGivesNothingAndNanIsRefused) {
    const Volume v = sampled(8, -1, 1, [](glm::dvec3 p) { return p.x; });
    EXPECT_TRUE(extractIsosurface(v, {5.0f}).triangles.empty());
    EXPECT_THROW(extractIsosurface(v, {std::nanf("")}), ParameterError);
}

TEST(Isosurface, StentMatchesVtkFlyingEdges3D) {
    const fs::path stent = fs::path(CHIARO_SHARED_DATA) / "volume/stent.nrrd";
    if (!fs::exists(stent)) GTEST_SKIP() << stent << " is absent";
    if (std::system("/usr/bin/python3 -c 'import vtkmodules.vtkFiltersCore' 2>/dev/null") != 0)
        GTEST_SKIP() << "python3-vtk9 is not installed (the comparison with VTK)";
    const Volume v = readVolume(stent);
    for (const float iso : {0.2f, 0.5f}) {
        IsosurfaceStats s;
        extractIsosurface(v, {iso}, &s);
        const std::string cmd = fmt::format("{}/bench/vtk_flying_edges.py {} {}", CHIARO_SOURCE_DIR,
                                            stent.string(), iso);
        FILE* p = popen(cmd.c_str(), "r");
        ASSERT_NE(p, nullptr);
        long long vtkTriangles = 0;
        double vtkArea = 0;
        ASSERT_EQ(std::fscanf(p, "{\"triangles\": %lld, \"vertices\": %*d, \"area\": %lf",
                              &vtkTriangles, &vtkArea),
                  2);
        pclose(p);
        std::printf("stent at %.2f: chiaro %zu triangles, area %.1f; VTK %lld, %.1f\n", iso,
                    s.triangles, s.area, vtkTriangles, vtkArea);
        EXPECT_NEAR(double(s.triangles) / double(vtkTriangles), 1.0, 0.01);
        EXPECT_NEAR(s.area / vtkArea, 1.0, 0.01);
    }
}
