#include "chiaro/volume/cube_cases.h"

#include <algorithm>
#include <stdexcept>
#include <string>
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

CubeCase buildCase(unsigned config, unsigned joinMask) {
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
    CubeCase c;
    std::array<bool, 12> used{};
    for (int start = 0; start < 12; ++start) {
        if (next[std::size_t(start)] < 0 || used[std::size_t(start)]) continue;
        std::vector<int> loop;
        for (int e = start; !used[std::size_t(e)]; e = next[std::size_t(e)]) {
            used[std::size_t(e)] = true;
            loop.push_back(e);
        }
        // Each face's segment runs from where the face's counter-clockwise walk enters the
        // inside to where it leaves, so the loop turns counter-clockwise seen from the
        // outside (lower values): its triangles keep its order.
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
    return c;
}

struct Table {
    std::vector<CubeCase> cases; // [config · 64 + joinMask]
    std::array<std::uint8_t, 256> ambiguous{};
    Table() : cases(256 * 64) {
        for (unsigned config = 0; config < 256; ++config) {
            for (int f = 0; f < 6; ++f) {
                const auto& q = kCubeFaces[std::size_t(f)];
                const unsigned b0 = (config >> q[0]) & 1, b1 = (config >> q[1]) & 1,
                               b2 = (config >> q[2]) & 1, b3 = (config >> q[3]) & 1;
                if (b0 == b2 && b1 == b3 && b0 != b1) ambiguous[config] |= std::uint8_t(1 << f);
            }
            for (unsigned mask = 0; mask < 64; ++mask)
                cases[config * 64 + mask] = buildCase(config, mask & ambiguous[config]);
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
    return {table().cases.data(), table().ambiguous.data()};
}

} // namespace chiaro
