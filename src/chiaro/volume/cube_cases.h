#pragma once
// The triangles of marching cubes, generated here from the faces' contours rather than
// typed in as the 256-entry table of Lorensen & Cline (1987): for each of the 256 corner
// configurations (and each choice on its ambiguous faces) the surface's segments on the six
// faces are chained into closed polygons and each polygon is fanned into triangles.
//
// Corners: bit c of a configuration is corner c = x + 2y + 4z, set when the sample is
// inside (value ≥ the iso value). Edges: 0–3 along x at (y, z) = index y + 2z, 4–7 along y
// at (x, z) = 4 + x + 2z, 8–11 along z at (x, y) = 8 + x + 2y.
//
// A face is *ambiguous* when its inside corners are diagonal (two crossings on each of
// its 4 edges). Its two inside corners are then either separated (the segments cut off
// each inside corner) or joined (they cut off the outside corners). Because the choice on a
// face depends only on that face's four samples, the two cubes sharing it agree and the
// surface is closed, whichever rule is used:
// - `separated` on every face: the classic table's shapes, the same triangle counts as
//   Lorensen's for every configuration without an ambiguous face;
// - the asymptotic decider (Nielson & Hamann 1991), the face test of Chernyaev's Marching
//   Cubes 33: joined when the bilinear interpolant's saddle is inside, so each face's
//   contour is the interpolant's own topology.
// Polygons are triangulated with no diagonal between two points of one face, so an edge
// between two cubes always has exactly two triangles; a polygon that allows no such
// triangulation (only with joins) is fanned around a centre vertex (CubeCase::centreEdges).
// Triangles wind counter-clockwise seen from outside (from lower values), so their normals
// point down the gradient, as the gradient normals do.
//
// Interior ambiguity (MC33's interior test): two loops that bound one surface region on their
// one side may be joined by a tube through the cube, when the trilinear interpolant joins
// the regions on their other sides inside the cube (interiorJoins). Each such pair has its
// own case (TunnelCase): the tube replaces the two disks. The choice depends on the cube's
// eight samples only and changes nothing on its faces, so neighbours need not agree.
#include <array>
#include <cstdint>

namespace chiaro {

/// Triangle corners ≥ kCentreEdge are not on an edge: kCentreEdge + n is the n-th centre
/// vertex of the case (CubeCase::centreEdges).
inline constexpr std::uint8_t kCentreEdge = 12;
/// Centre vertices a case may have: two fanned discs and a tube's waist of three.
inline constexpr int kMaxCentres = 5;

struct CubeCase {
    std::uint8_t triangleCount = 0;
    /// Edge indices (or centres). 12 suffice for discs; a tube takes up to 18.
    std::array<std::array<std::uint8_t, 3>, 18> triangles{};
    /// Polygons drawn as a fan around their centre: the mean of the points on the edges
    /// whose bits are set. Needed where every triangulation of a polygon would have a
    /// diagonal between two points of one face (a polygon that touches an ambiguous face
    /// twice), which the cube on that face's other side could draw too: the edge would
    /// then have four triangles. Only with joined faces (the asymptotic decider).
    /// A tube adds three: its waist (TunnelCase).
    std::uint8_t centreCount = 0;
    std::array<std::uint16_t, kMaxCentres> centreEdges{};
    std::uint16_t edges = 0; ///< the edges the triangles use (bit e for edge e)
};

/// The cube's faces in the order of `joinMask` bits: −x, +x, −y, +y, −z, +z; each face's
/// corners counter-clockwise seen from outside the cube.
inline constexpr std::array<std::array<std::uint8_t, 4>, 6> kCubeFaces = {{
    {0, 4, 6, 2},
    {1, 3, 7, 5},
    {0, 1, 5, 4},
    {2, 6, 7, 3},
    {0, 2, 3, 1},
    {4, 5, 7, 6},
}};

/// The triangles of corner configuration `config`, bit f of `joinMask` set where face f's
/// inside corners are joined (ignored on faces that are not ambiguous).
const CubeCase& cubeCase(unsigned config, unsigned joinMask = 0);

/// The faces of `config` that are ambiguous, as a mask of bits in kCubeFaces' order.
unsigned ambiguousFaces(unsigned config);

/// A case with a tube through the cube's interior (Marching Cubes 33's tunnels): two loops
/// joined by a tube rather than closed by two disks, joining surface regions `regionA` and
/// `regionB` (cornerRegion numbering) through the inside of the cube. The tube runs from
/// one loop to a waist of three centre vertices and on to the other, so no edge of it joins
/// two points of one face (which the cube beyond the face could draw too).
struct TunnelCase {
    std::uint8_t regionA = 0, regionB = 0;
    CubeCase cube;
};

/// The whole table, for inner loops: cases[config · 64 + joinMask], ambiguous[config];
/// interior[config]: 1 when some join mask of it allows a tube; regions[config · 64 +
/// joinMask]: each corner's region of the cube's surface (4 bits a corner, corner 0 lowest);
/// the tubes of (config, joinMask): tunnels[tunnelFirst[i] .. tunnelFirst[i + 1]), i =
/// config · 64 + joinMask.
struct CubeCaseTable {
    const CubeCase* cases;
    const std::uint8_t* ambiguous;
    const std::uint8_t* interior;
    const std::uint32_t* regions;
    const std::uint16_t* tunnelFirst;
    const TunnelCase* tunnels;
};
CubeCaseTable cubeCaseTable();

/// Marching Cubes 33's interior test (Chernyaev 1995; in the exact form of Custodio et al.
/// 2013's corrections, for any configuration): the trilinear interpolant of the corner
/// values `v` (minus the iso value, corner c = x + 2y + 4z) restricted to a plane across
/// the cube at height t along an axis is bilinear in the other two, with corner values
/// linear in t. Two corners' regions are joined through the interior when, for some t
/// across the cube, that cross-section is ambiguous with those two diagonal edges
/// of one sign and they are joined (the face decider's rule: their product exceeds the
/// other diagonal's). The product difference is quadratic in t, so the largest value over
/// the interval of t where the signs alternate is at its ends or its vertex: exact. Writes
/// the corner pairs (each the end of its edge that has the sign; 3 axes × 2 diagonals × 2
/// signs at most) and returns their count. Joins on the cube's faces (t = 0, 1) come out too:
/// their corners already share a region.
int interiorJoins(const float v[8], std::array<std::array<std::uint8_t, 2>, 12>& pairs);

/// The asymptotic decider on a face whose corner values, minus the iso value, are
/// a, b, c, d in cyclic order with a, c on one diagonal: true when the face's inside
/// corners are joined, i.e. the bilinear interpolant's saddle value is ≥ 0. Exact and
/// symmetric (the same answer whichever cube asks): compares a·c with b·d.
inline bool insideCornersJoined(float a, float b, float c, float d) {
    // Inside pair (a, c) ≥ 0, outside (b, d) < 0: saddle (ac − bd)/(a + c − b − d), whose
    // denominator is > 0, so joined ⇔ ac ≥ bd; the other way round the denominator is < 0
    // and joined ⇔ bd ≥ ac.
    const bool acInside = a >= 0.0f;
    return acInside ? a * c >= b * d : b * d >= a * c;
}

} // namespace chiaro
