#include "chiaro/volume/cube_cases.h"

#include <algorithm>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace chiaro {

namespace {

int edgeBetween(int a, int b) {
    const int lo = a < b ? a : b;
    const int x = lo & 1, y = (lo >> 1) & 1, z = (lo >> 2) & 1;
    switch (a ^ b) {
    case 1:
        return y + 2 * z;
    case 2:
        return 4 + x + 2 * z;
    default:
        return 8 + x + 2 * y;
    }
}

/// The faces (bits in kCubeFaces' order) an edge lies on.
unsigned facesOf(int edge) {
    const int axis = edge / 4, a = edge % 4 & 1, b = edge % 4 >> 1;
    // The two other axes, in order, at coordinates a and b; face bits 2·axis + side.
    const int u = axis == 0 ? 1 : 0, w = axis == 2 ? 1 : 2;
    return 1u << (2 * u + a) | 1u << (2 * w + b);
}

/// Triangulates the polygon `loop` (counter-clockwise) with no diagonal between two of its
/// points on one cube face: such a diagonal could also be drawn by the cube on the face's
/// other side (the polygon and its neighbour both touch an ambiguous face twice), and the
/// edge would then have four triangles. Returns false when no such triangulation exists.
bool triangulate(const std::vector<int>& loop, std::size_t lo, std::size_t hi,
                 std::vector<std::array<std::uint8_t, 3>>& out) {
    if (hi - lo < 2) return true;
    const auto allowed = [&](std::size_t a, std::size_t b) {
        const bool sideOfPolygon = b == a + 1 || (a == 0 && b == loop.size() - 1);
        return sideOfPolygon || !(facesOf(loop[a]) & facesOf(loop[b]));
    };
    for (std::size_t k = lo + 1; k < hi; ++k) {
        if (!allowed(lo, k) || !allowed(k, hi)) continue;
        const std::size_t mark = out.size();
        out.push_back({std::uint8_t(loop[lo]), std::uint8_t(loop[k]), std::uint8_t(loop[hi])});
        if (triangulate(loop, lo, k, out) && triangulate(loop, k, hi, out)) return true;
        out.resize(mark);
    }
    return false;
}

/// The contour loops on the cube's faces of `config` with the joins of `joinMask`: each a
/// cycle of edges, counter-clockwise seen from outside (lower values).
std::vector<std::vector<int>> contourLoops(unsigned config, unsigned joinMask) {
    // next[e]: the edge the contour goes on to from edge e, inside the face after e.
    std::array<int, 12> next;
    next.fill(-1);
    for (int f = 0; f < 6; ++f) {
        const auto& q = kCubeFaces[std::size_t(f)];
        bool in[4];
        int edge[4]; // edge m joins corners q[m] and q[m+1]
        for (int m = 0; m < 4; ++m) {
            in[m] = (config >> q[std::size_t(m)]) & 1;
            edge[m] = edgeBetween(q[std::size_t(m)], q[std::size_t((m + 1) % 4)]);
        }
        const auto crossing = [&](int m) { return in[m] != in[(m + 1) % 4]; };
        int crossings = 0;
        for (int m = 0; m < 4; ++m) crossings += crossing(m);
        if (crossings == 2) {
            // From the edge where the walk enters the inside to the one where it leaves.
            int enter = -1, leave = -1;
            for (int m = 0; m < 4; ++m) {
                if (!crossing(m)) continue;
                (in[m] ? leave : enter) = edge[m];
            }
            next[std::size_t(enter)] = leave;
        } else if (crossings == 4) {
            const bool joined = (joinMask >> f) & 1;
            for (int m = 0; m < 4; ++m) {
                const int before = edge[(m + 3) % 4], after = edge[m];
                // Around each inside corner when separated (enter before it, leave after
                // it); around each outside corner when joined (enter after, leave before).
                if (in[m] && !joined) next[std::size_t(before)] = after;
                if (!in[m] && joined) next[std::size_t(after)] = before;
            }
        }
    }
    std::vector<std::vector<int>> loops;
    std::array<bool, 12> used{};
    for (int start = 0; start < 12; ++start) {
        if (next[std::size_t(start)] < 0 || used[std::size_t(start)]) continue;
        std::vector<int> loop;
        for (int e = start; !used[std::size_t(e)]; e = next[std::size_t(e)]) {
            used[std::size_t(e)] = true;
            loop.push_back(e);
        }
        loops.push_back(std::move(loop));
    }
    return loops;
}

/// Appends a polygon's triangles to `c`: safe diagonals, else a fan around a centre vertex.
void addDisk(CubeCase& c, const std::vector<int>& loop) {
    // Each face's segment runs from where the face's counter-clockwise walk enters the
    // inside to where it leaves, so the loop turns counter-clockwise seen from the outside
    // (lower values): its triangles keep its order.
    std::vector<std::array<std::uint8_t, 3>> triangles;
    if (!triangulate(loop, 0, loop.size() - 1, triangles)) {
        // No safe diagonals (a polygon touching two or three ambiguous faces twice, only
        // with joins): a fan around a vertex at the polygon's centre instead.
        triangles.clear();
        const auto centre = std::uint8_t(kCentreEdge + c.centreCount);
        std::uint16_t members = 0;
        for (std::size_t t = 0; t < loop.size(); ++t) {
            triangles.push_back(
                {std::uint8_t(loop[t]), std::uint8_t(loop[(t + 1) % loop.size()]), centre});
            members |= std::uint16_t(1u << loop[t]);
        }
        c.centreEdges[c.centreCount++] = members;
    }
    for (const auto& t : triangles) c.triangles[c.triangleCount++] = t;
    for (const int e : loop) c.edges |= std::uint16_t(1u << e);
}

/// The triangles of an annulus between vertex cycles `a` and `b` (edges or centres), zipped
/// with the two walks abreast: a forwards and b backwards, so each keeps its edges' direction
/// (an annulus' two boundaries run opposite ways).
void zip(CubeCase& c, const std::vector<int>& a, const std::vector<int>& b) {
    const int n1 = int(a.size()), n2 = int(b.size());
    const auto bAt = [&](int j) { return b[std::size_t(((-j) % n2 + n2) % n2)]; };
    for (int i = 0, j = 0; i < n1 || j < n2;) {
        if (i < n1 && (j == n2 || (i + 1) * n2 <= (j + 1) * n1)) {
            c.triangles[c.triangleCount++] = {std::uint8_t(a[std::size_t(i)]),
                                              std::uint8_t(a[std::size_t((i + 1) % n1)]),
                                              std::uint8_t(bAt(j))};
            ++i;
        } else {
            c.triangles[c.triangleCount++] = {std::uint8_t(a[std::size_t(i % n1)]),
                                              std::uint8_t(bAt(j + 1)), std::uint8_t(bAt(j))};
            ++j;
        }
    }
}

/// A tube between loops `a` and `b` (each as its disc would take it): a zipped to a waist of
/// three centre vertices, the waist (walked the other way) zipped to b. The waist's vertex t
/// is the mean of the t-th thirds of a and of b (b's walked backwards, as the zip pairs
/// them), so the tube narrows between the loops rather than pinching to a point.
void addTube(CubeCase& c, const std::vector<int>& a, const std::vector<int>& bIn) {
    const int n2 = int(bIn.size());
    // Which of b's points faces a's first is geometry, unknown here; the edges' midpoints
    // stand in for the points: b is turned to the phase whose thirds lie nearest a's (else
    // a waist vertex could average points from opposite sides of the tube: a pinch).
    const auto midpoint = [](int e) {
        const int axis = e / 4, u = axis == 0 ? 1 : 0, w = axis == 2 ? 1 : 2;
        glm::vec3 m(0.5f);
        m[u] = float(e % 4 & 1);
        m[w] = float(e % 4 >> 1);
        return m;
    };
    const auto third = [](const std::vector<int>& loop, int t, bool backwards) {
        const int n = int(loop.size());
        std::vector<int> out;
        for (int i = t * n / 3; i < (t + 1) * n / 3; ++i)
            out.push_back(loop[std::size_t(backwards ? ((-i) % n + n) % n : i)]);
        return out;
    };
    const auto centroid = [&](const std::vector<int>& edges) {
        glm::vec3 sum(0.0f);
        for (const int e : edges) sum += midpoint(e);
        return sum / float(edges.size());
    };
    std::vector<int> b = bIn;
    float best = 1e30f;
    for (int k = 0; k < n2; ++k) {
        std::vector<int> turned(bIn.size());
        for (int j = 0; j < n2; ++j) turned[std::size_t(j)] = bIn[std::size_t((j + k) % n2)];
        float cost = 0;
        for (int t = 0; t < 3; ++t) {
            const glm::vec3 d = centroid(third(a, t, false)) - centroid(third(turned, t, true));
            cost += glm::dot(d, d);
        }
        if (cost < best - 1e-6f) {
            best = cost;
            b = turned;
        }
    }
    std::vector<int> waist;
    for (int t = 0; t < 3; ++t) {
        std::uint16_t members = 0;
        for (const int e : third(a, t, false)) members |= std::uint16_t(1u << e);
        for (const int e : third(b, t, true)) members |= std::uint16_t(1u << e);
        waist.push_back(kCentreEdge + c.centreCount);
        c.centreEdges[c.centreCount++] = members;
    }
    // zip walks its second cycle backwards: the waist listed the other way round lines its
    // t-th vertex up with a's t-th third; then the waist, the right way round, with b's.
    zip(c, a, {waist[0], waist[2], waist[1]});
    zip(c, waist, b);
    for (const int e : a) c.edges |= std::uint16_t(1u << e);
    for (const int e : b) c.edges |= std::uint16_t(1u << e);
}

/// The regions of the cube's surface that the loops separate: corners joined by an edge
/// that does not cross, or across a face whose corners of that sign are joined, share one.
/// Returns each corner's region (numbered from 0).
std::array<std::uint8_t, 8> cornerRegions(unsigned config, unsigned joinMask) {
    std::array<std::uint8_t, 8> parent;
    for (int c = 0; c < 8; ++c) parent[std::size_t(c)] = std::uint8_t(c);
    const auto find = [&](int x) {
        while (parent[std::size_t(x)] != x) x = parent[std::size_t(x)];
        return x;
    };
    const auto unite = [&](int x, int y) { parent[std::size_t(find(x))] = std::uint8_t(find(y)); };
    const auto in = [&](int c) { return (config >> c) & 1; };
    for (int c = 0; c < 8; ++c)
        for (const int bit : {1, 2, 4})
            if (!(c & bit) && in(c) == in(c | bit)) unite(c, c | bit);
    for (int f = 0; f < 6; ++f) {
        const auto& q = kCubeFaces[std::size_t(f)];
        // Ambiguous: diagonal corners alike, neighbours not (the table is not built yet).
        if (!(in(q[0]) == in(q[2]) && in(q[1]) == in(q[3]) && in(q[0]) != in(q[1]))) continue;
        // Joined: the inside diagonal is one region; separated: the outside one.
        const bool joined = (joinMask >> f) & 1;
        const int d = in(q[0]) == joined ? 0 : 1; // the diagonal (q[d], q[d + 2]) connected
        unite(q[std::size_t(d)], q[std::size_t(d + 2)]);
    }
    std::array<std::uint8_t, 8> region{};
    std::array<int, 8> id;
    id.fill(-1);
    int n = 0;
    for (int c = 0; c < 8; ++c) {
        const int r = find(c);
        if (id[std::size_t(r)] < 0) id[std::size_t(r)] = n++;
        region[std::size_t(c)] = std::uint8_t(id[std::size_t(r)]);
    }
    return region;
}

CubeCase buildCase(unsigned config, unsigned joinMask) {
    CubeCase c;
    for (const auto& loop : contourLoops(config, joinMask)) addDisk(c, loop);
    return c;
}

/// The tubes `config` with `joinMask` allows: two loops bounding one region M on their one
/// side join through the cube's interior the two regions on their other sides (the same
/// sign, opposite M's). Each is the case with those two loops' disks replaced by the tube.
std::vector<TunnelCase> buildTunnels(unsigned config, unsigned joinMask) {
    const auto loops = contourLoops(config, joinMask);
    if (loops.size() < 2) return {};
    const auto region = cornerRegions(config, joinMask);
    // Each loop's two regions: those of its first edge's inside and outside corners.
    std::vector<std::array<int, 2>> sides; // (inside region, outside region)
    for (const auto& loop : loops) {
        const int e = loop[0];
        const int axis = e / 4, bit = 1 << axis;
        // The edge's lower corner: the two other axes' coordinates from the edge's index.
        const int a = e % 4 & 1, b = e % 4 >> 1;
        const int u = axis == 0 ? 1 : 0, w = axis == 2 ? 1 : 2;
        const int lo = (a << u) | (b << w), hi = lo | bit;
        const int inside = (config >> lo) & 1 ? lo : hi, outside = inside == lo ? hi : lo;
        sides.push_back({region[std::size_t(inside)], region[std::size_t(outside)]});
    }
    std::vector<TunnelCase> out;
    for (std::size_t i = 0; i < loops.size(); ++i)
        for (std::size_t j = i + 1; j < loops.size(); ++j)
            for (int m = 0; m < 2; ++m) {
                if (sides[i][m] != sides[j][m]) continue; // no region between them
                TunnelCase t;
                t.regionA = std::uint8_t(sides[i][1 - m]);
                t.regionB = std::uint8_t(sides[j][1 - m]);
                for (std::size_t l = 0; l < loops.size(); ++l)
                    if (l != i && l != j) addDisk(t.cube, loops[l]);
                addTube(t.cube, loops[i], loops[j]);
                out.push_back(t);
            }
    return out;
}

struct Table {
    std::vector<CubeCase> cases; // [config · 64 + joinMask]
    std::array<std::uint8_t, 256> ambiguous{};
    std::array<std::uint8_t, 256> interior{}; // 1: some join mask of it has tubes
    std::vector<std::uint32_t> regions;       // [config · 64 + joinMask]: 4 bits a corner
    std::vector<std::uint16_t> tunnelFirst;   // [config · 64 + joinMask + 1]: into tunnels
    std::vector<TunnelCase> tunnels;
    Table() : cases(256 * 64), regions(256 * 64, 0), tunnelFirst(256 * 64 + 1, 0) {
        for (unsigned config = 0; config < 256; ++config)
            for (int f = 0; f < 6; ++f) {
                const auto& q = kCubeFaces[std::size_t(f)];
                const unsigned b0 = (config >> q[0]) & 1, b1 = (config >> q[1]) & 1,
                               b2 = (config >> q[2]) & 1, b3 = (config >> q[3]) & 1;
                if (b0 == b2 && b1 == b3 && b0 != b1) ambiguous[config] |= std::uint8_t(1 << f);
            }
        for (unsigned config = 0; config < 256; ++config)
            for (unsigned mask = 0; mask < 64; ++mask) {
                const unsigned i = config * 64 + mask, m = mask & ambiguous[config];
                cases[i] = buildCase(config, m);
                const auto r = cornerRegions(config, m);
                for (int c = 0; c < 8; ++c)
                    regions[i] |= std::uint32_t(r[std::size_t(c)]) << (4 * c);
                for (const TunnelCase& t : buildTunnels(config, m)) tunnels.push_back(t);
                tunnelFirst[i + 1] = std::uint16_t(tunnels.size());
                if (tunnelFirst[i + 1] > tunnelFirst[i]) interior[config] = 1;
            }
    }
};

const Table& table() {
    static const Table t; // built once, on first use (thread-safe), then read-only
    return t;
}

} // namespace

const CubeCase& cubeCase(unsigned config, unsigned joinMask) {
    return table().cases[(config & 255) * 64 + (joinMask & 63)];
}

unsigned ambiguousFaces(unsigned config) {
    return table().ambiguous[config & 255];
}

CubeCaseTable cubeCaseTable() {
    const Table& t = table();
    return {t.cases.data(),   t.ambiguous.data(),   t.interior.data(),
            t.regions.data(), t.tunnelFirst.data(), t.tunnels.data()};
}

int interiorJoins(const float v[8], std::array<std::array<std::uint8_t, 2>, 12>& pairs) {
    int n = 0;
    for (int axis = 0; axis < 3; ++axis) {
        const int bit = 1 << axis, u = axis == 0 ? 2 : 1, w = axis == 2 ? 2 : 4;
        // The four edges along the axis, by their lower corners, around the square of the
        // other two axes: A (0, 0), B (1, 0), C (1, 1), D (0, 1).
        const int lo[4] = {0, u, u | w, w};
        const auto at = [&](int e, float t) { return v[lo[e]] + t * (v[lo[e] | bit] - v[lo[e]]); };
        for (int d = 0; d < 2; ++d) {     // the diagonal (d, d + 2) joined …
            for (int s = 0; s < 2; ++s) { // … of inside (s = 0: ≥ 0) or outside corners
                // The t where the diagonal's edges have sign s and the others the other
                // sign: four half-lines of t, an interval.
                float t0 = 0.0f, t1 = 1.0f;
                for (int e = 0; e < 4; ++e) {
                    const bool wantInside = ((e - d) % 2 == 0) == (s == 0);
                    const float a = v[lo[e]], slope = v[lo[e] | bit] - v[lo[e]];
                    // wantInside: a + slope t ≥ 0; else a + slope t < 0 (taken as ≤ 0).
                    const float sign = wantInside ? 1.0f : -1.0f;
                    const float p = sign * a, q = sign * slope; // p + q t ≥ 0
                    if (q == 0.0f) {
                        if (p < 0.0f) t1 = -1.0f;
                    } else if (q > 0.0f) {
                        t0 = std::max(t0, -p / q);
                    } else {
                        t1 = std::min(t1, -p / q);
                    }
                }
                if (!(t0 < t1)) continue;
                // Joined where the diagonal's product exceeds the other's: Q(t) > 0, a
                // quadratic; its largest value on [t0, t1] at an end or at its vertex.
                const int e0 = d, e1 = d + 2, o0 = 1 - d, o1 = 3 - d;
                const auto Q = [&](float t) {
                    return at(e0, t) * at(e1, t) - at(o0, t) * at(o1, t);
                };
                const float sa0 = v[lo[e0] | bit] - v[lo[e0]], sa1 = v[lo[e1] | bit] - v[lo[e1]],
                            so0 = v[lo[o0] | bit] - v[lo[o0]], so1 = v[lo[o1] | bit] - v[lo[o1]];
                const float qa = sa0 * sa1 - so0 * so1;
                const float qb =
                    v[lo[e0]] * sa1 + v[lo[e1]] * sa0 - v[lo[o0]] * so1 - v[lo[o1]] * so0;
                float best = std::max(Q(t0), Q(t1));
                if (qa < 0.0f) {
                    const float tv = -qb / (2.0f * qa);
                    if (tv > t0 && tv < t1) best = std::max(best, Q(tv));
                }
                // Inside corners are joined at Q ≥ 0 (the face decider's rule), outside
                // ones at Q > 0. A join found on a face (t = 0 or 1) is one the regions
                // already hold, so the caller skips it.
                const bool joined = s == 0 ? best >= 0.0f : best > 0.0f;
                if (!joined) continue;
                // Each edge's corner on its sign-s stretch (the end where it has sign s).
                const auto corner = [&](int e) {
                    const bool inside0 = v[lo[e]] >= 0.0f;
                    return std::uint8_t(inside0 == (s == 0) ? lo[e] : lo[e] | bit);
                };
                pairs[std::size_t(n++)] = {corner(e0), corner(e1)};
            }
        }
    }
    return n;
}

} // namespace chiaro
