#include "chiaro/volume/phantom.h"

#include "chiaro/core/error.h"
#include "chiaro/core/parallel.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <numbers>

namespace chiaro {

void PhantomParams::validate() const {
    if (size < 16 || size > 1024)
        throw ParameterError("size", fmt::format("must be within 16..1024 (got {})", size));
    if (!(noise >= 0 && noise <= 200))
        throw ParameterError("noise", fmt::format("must be within 0..200 HU (got {})", noise));
}

namespace {

constexpr double kFieldOfView = 240.0; // mm

std::uint32_t hash(std::uint32_t x) {
    x ^= x >> 16;
    x *= 0x7feb352du;
    x ^= x >> 15;
    x *= 0x846ca68bu;
    x ^= x >> 16;
    return x;
}

double unit(std::uint32_t h) {
    return double(h >> 8) * (1.0 / 16777216.0);
}

/// Smooth value noise on a lattice of `cell` mm, in [−1, 1].
double valueNoise(glm::dvec3 p, double cell, std::uint32_t seed) {
    const glm::dvec3 q = p / cell;
    const glm::dvec3 f = glm::floor(q), t = q - f;
    const glm::dvec3 s = t * t * (3.0 - 2.0 * t);
    double sum = 0;
    for (int c = 0; c < 8; ++c) {
        const glm::ivec3 o(c & 1, (c >> 1) & 1, c >> 2);
        const glm::ivec3 g = glm::ivec3(f) + o;
        const std::uint32_t h =
            hash(std::uint32_t(g.x) * 73856093u ^ std::uint32_t(g.y) * 19349663u ^
                 std::uint32_t(g.z) * 83492791u ^ seed);
        const double w = (o.x ? s.x : 1 - s.x) * (o.y ? s.y : 1 - s.y) * (o.z ? s.z : 1 - s.z);
        sum += w * (2 * unit(h) - 1);
    }
    return sum;
}

/// Signed distance (approximate, exact on the axes) to an ellipsoid: < 0 inside.
double ellipsoid(glm::dvec3 p, glm::dvec3 centre, glm::dvec3 radii) {
    const glm::dvec3 q = (p - centre) / radii;
    const double k = glm::length(q);
    return (k - 1.0) * std::min({radii.x, radii.y, radii.z});
}
double sphere(glm::dvec3 p, glm::dvec3 c, double r) {
    return glm::length(p - c) - r;
}
/// A capped cylinder along z: radius r, z within [z0, z1].
double cylinderZ(glm::dvec3 p, glm::dvec2 c, double r, double z0, double z1) {
    const double radial = glm::length(glm::dvec2(p.x, p.y) - c) - r;
    const double axial = std::max(z0 - p.z, p.z - z1);
    return std::max(radial, axial);
}

/// Coverage of a solid with signed distance d, blurred over `w` mm (partial volume): a
/// smooth step, so that the samples near a surface vary smoothly along it (a linear ramp
/// clamped at one voxel leaves terraces in isosurfaces cut at an angle to the grid).
double cover(double d, double w) {
    const double t = std::clamp(0.5 - d / w, 0.0, 1.0);
    return t * t * (3 - 2 * t);
}

struct Sample {
    double hu = -1000;
    void paint(double coverage, double value) { hu += coverage * (value - hu); }
};

double headHu(glm::dvec3 p, double voxel, std::uint32_t seed) {
    const double w = 2.0 * voxel; // a scanner's blur: about two voxels
    const double texture = valueNoise(p, 9.0, seed * 7 + 1);
    Sample s;
    // Skin and the soft tissue of the head and neck; a thin layer of fat under the skin.
    const double head = ellipsoid(p, {0, 0, 12}, {76, 93, 100}) + 2.0 * texture;
    const double neck = cylinderZ(p, {0, 12}, 46, -130, -40);
    const double body = std::min(head, neck);
    if (body > 2 * w) return -1000; // air: everything else lies inside the body
    s.paint(cover(body, w), -90);
    s.paint(cover(body + 4, w), 40 + 8 * texture);
    // The skull: a shell 6 mm thick with a cancellous middle, open at the foramen magnum
    // and the eye sockets, above the skull base.
    const glm::dvec3 skullC{0, 2, 16}, skullR{68, 85, 90};
    const double thickness = 6.5 + 1.5 * valueNoise(p, 25.0, seed * 7 + 2);
    const double outer = ellipsoid(p, skullC, skullR);
    const double inner = outer + thickness;
    double skull = std::max(outer, -inner);
    skull = std::max(skull, -(p.z + 28)); // above the skull base
    for (const double side : {-1.0, 1.0}) // the orbits
        skull = std::max(skull, -sphere(p, {31 * side, -72, 4}, 19));
    skull = std::max(skull, -cylinderZ(p, {0, 22}, 17, -200, 0));       // foramen magnum
    skull = std::max(skull, -ellipsoid(p, {0, -86, -8}, {11, 14, 16})); // nasal opening
    // The skull base: a plate closing the cranium from below, behind the face.
    const double base = std::max(std::abs(p.z + 24) - 4, ellipsoid(p, {0, 8, -24}, {60, 70, 40}));
    const double baseHoled = std::max(base, -cylinderZ(p, {0, 22}, 17, -200, 0));
    const double bone = std::min(skull, baseHoled);
    s.paint(cover(bone, w), 1250 + 120 * texture);
    s.paint(cover(std::max(bone, -(std::max(outer + 2.0, -(inner - 2.0)))), w), 420);
    // The brain, the ventricles' fluid.
    const double brain = std::max(inner + 2.5, -(p.z + 20));
    s.paint(cover(brain, w), 34 + 6 * valueNoise(p, 6.0, seed * 7 + 3));
    for (const double side : {-1.0, 1.0})
        s.paint(cover(ellipsoid(p, {9 * side, 8, 30}, {6, 26, 11}), w), 8);
    // The eyes in their sockets; the maxillary sinuses (air).
    for (const double side : {-1.0, 1.0}) {
        s.paint(cover(sphere(p, {31 * side, -74, 4}, 12), w), 15);
        s.paint(cover(ellipsoid(p, {22 * side, -62, -22}, {13, 14, 12}), w), -950);
    }
    // The jaw: a U of bone (half a torus) and its teeth.
    {
        const glm::dvec3 q = p - glm::dvec3(0, -28, -58);
        const double ring =
            glm::length(glm::dvec2(glm::length(glm::dvec2(q.x, q.y * 1.2)) - 44, q.z)) - 7;
        const double jaw = std::max(ring, q.y); // the front half
        s.paint(cover(jaw, w), 1100 + 100 * texture);
        for (int t = 0; t < 12; ++t) {
            const double a = std::numbers::pi * (t + 0.5) / 12.0;
            const glm::dvec3 c{44 * std::cos(a), -28 - 44 / 1.2 * std::sin(a), -45};
            s.paint(cover(sphere(p, c, 4.2), w), 2400);
        }
    }
    // The cervical spine: seven vertebral bodies (cortical rim, cancellous core) with discs.
    for (int v = 0; v < 7; ++v) {
        const double z1 = -48 - v * 17.0, z0 = z1 - 13;
        const double vert = cylinderZ(p, {0, 24}, 12, z0, z1);
        s.paint(cover(vert, w), 900);
        s.paint(cover(vert + 2.2, w), 300);
        s.paint(cover(cylinderZ(p, {0, 24}, 11, z0 - 4, z0), w), 80); // disc
        // The spinous process behind it.
        s.paint(cover(cylinderZ(p, {0, 52}, 4.5, z0 + 3, z1 - 2), w), 800);
    }
    return s.hu;
}

} // namespace

Volume makeHeadPhantom(const PhantomParams& params) {
    params.validate();
    const int n = params.size;
    Volume v;
    v.size = glm::ivec3(n);
    v.storedType = VoxelType::Int16;
    v.space = "left-posterior-superior";
    v.units = "mm";
    const double h = kFieldOfView / n;
    v.toWorld.axes = glm::dmat3(h);
    v.toWorld.origin = glm::dvec3(-kFieldOfView / 2 + h / 2);
    v.values.resize(v.voxelCount());
    parallelRows(
        n,
        [&](int k0, int k1) {
            for (int k = k0; k < k1; ++k)
                for (int j = 0; j < n; ++j)
                    for (int i = 0; i < n; ++i) {
                        const glm::dvec3 p = v.toWorld.apply({i, j, k});
                        double hu = headHu(p, h, params.seed);
                        if (params.noise > 0) {
                            // Approximately normal: the sum of four uniforms, unit variance.
                            std::uint32_t x =
                                hash(std::uint32_t(v.index(i, j, k)) ^ (params.seed * 0x9e3779b9u));
                            double g = 0;
                            for (int r = 0; r < 4; ++r) {
                                x = hash(x + std::uint32_t(r));
                                g += unit(x);
                            }
                            hu += params.noise * (g - 2.0) * std::sqrt(3.0);
                        }
                        // As an int16 scanner stores it.
                        v.values[v.index(i, j, k)] =
                            float(std::round(std::clamp(hu, -1024.0, 3071.0)));
                    }
        },
        1);
    return v;
}

} // namespace chiaro
