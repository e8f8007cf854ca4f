#include "chiaro/volume/isosurface.h"

#include "chiaro/core/error.h"
#include "chiaro/volume/cube_cases.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace chiaro {

void IsosurfaceParams::validate() const {
    if (!std::isfinite(value))
        throw ParameterError("value", fmt::format("must be a finite number (got {})", value));
}

std::string_view isoTopologyName(IsoTopology t) {
    return t == IsoTopology::Classic ? "classic" : "asymptotic";
}

double meshArea(const Mesh& mesh) {
    double area = 0;
    for (const auto& t : mesh.triangles) {
        const glm::dvec3 a = mesh.positions[t.x], b = mesh.positions[t.y], c = mesh.positions[t.z];
        area += 0.5 * glm::length(glm::cross(b - a, c - a));
    }
    return area;
}

namespace {

/// A row's span of possible crossings: samples [lo, hi] (inclusive); empty when lo > hi.
struct Span {
    int lo = 1, hi = 0;
    bool empty() const { return lo > hi; }
};

// spread[b]: 4 bits (corners x = 0 of the rows (y, z) = (0,0), (1,0), (0,1), (1,1)) moved to
// the configuration's bits 0, 2, 4, 6.
constexpr std::array<std::uint8_t, 16> kSpread = [] {
    std::array<std::uint8_t, 16> s{};
    for (int b = 0; b < 16; ++b)
        s[std::size_t(b)] =
            std::uint8_t((b & 1) | ((b & 2) << 1) | ((b & 4) << 2) | ((b & 8) << 3));
    return s;
}();

class FlyingEdges {
  public:
    FlyingEdges(const Volume& v, const IsosurfaceParams& p)
        : m_v(v), m_p(p), m_nx(v.size.x), m_ny(v.size.y), m_nz(v.size.z) {}

    Mesh run(IsosurfaceStats& stats) {
        Mesh mesh;
        if (m_nx < 2 || m_ny < 2 || m_nz < 2) return mesh;
        classifyRows();   // pass 1
        countCrossings(); // pass 2
        const std::size_t xs = scan(m_xCount), ys = scan(m_yCount), zs = scan(m_zCount);
        const std::size_t triangles = scan(m_tCount); // pass 3
        const std::size_t centres = scan(m_cCount);
        const std::size_t vertices = xs + ys + zs + centres;
        if (vertices >= std::size_t(0xffffffffu))
            throw Error(
                fmt::format("the isosurface has {} vertices, past 32-bit indices", vertices));
        m_yBase = xs;
        m_zBase = xs + ys;
        m_cBase = xs + ys + zs;
        mesh.positions.resize(vertices);
        if (m_p.normals) mesh.normals.resize(vertices);
        mesh.triangles.resize(triangles);
        writeVertices(mesh); // pass 4
        writeTriangles(mesh);
        if (m_p.normals) fixZeroNormals(mesh);
        stats.vertices = vertices;
        stats.triangles = triangles;
        for (const auto a : m_ambiguous) stats.ambiguousFaces += a;
        return mesh;
    }

  private:
    std::size_t row(int j, int k) const { return std::size_t(k) * m_ny + j; }
    const float* samples(std::size_t r) const { return m_v.values.data() + r * m_nx; }
    const std::uint8_t* inside(std::size_t r) const { return m_inside.data() + r * m_nx; }

    // Pass 1: classification and trims of every x-row.
    void classifyRows() {
        const std::size_t rows = std::size_t(m_ny) * m_nz;
        m_inside.resize(rows * m_nx);
        m_trim.resize(rows);
        m_xCount.assign(rows + 1, 0);
        const float iso = m_p.value;
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, 16), [&](const auto& range) {
            for (std::size_t r = range.begin(); r < range.end(); ++r) {
                const float* s = samples(r);
                std::uint8_t* b = m_inside.data() + r * m_nx;
                for (int i = 0; i < m_nx; ++i) b[i] = s[i] >= iso;
                int first = -1, last = -1, count = 0;
                for (int i = 0; i + 1 < m_nx; ++i) {
                    if (b[i] == b[i + 1]) continue;
                    ++count;
                    if (first < 0) first = i;
                    last = i;
                }
                m_xCount[r] = std::size_t(count);
                // Samples [0, first] and [last + 1, nx − 1] are constant.
                m_trim[r] = first < 0 ? Span{m_nx - 1, 0} : Span{first, last + 1};
            }
        });
    }

    /// Where rows `rs` can differ from each other: the union of their trims, widened to the
    /// row's end where their constant ends differ.
    template <std::size_t N>
    Span spanOf(const std::array<std::size_t, N>& rs) const {
        Span s{m_nx - 1, 0};
        bool leftDiffers = false, rightDiffers = false;
        for (const std::size_t r : rs) {
            s.lo = std::min(s.lo, m_trim[r].lo);
            s.hi = std::max(s.hi, m_trim[r].hi);
            leftDiffers |= inside(r)[0] != inside(rs[0])[0];
            rightDiffers |= inside(r)[m_nx - 1] != inside(rs[0])[m_nx - 1];
        }
        if (leftDiffers) s.lo = 0;
        if (rightDiffers) s.hi = m_nx - 1;
        return s;
    }

    unsigned configuration(const std::array<const std::uint8_t*, 4>& b, int i) const {
        const unsigned c0 = unsigned(b[0][i] | b[1][i] << 1 | b[2][i] << 2 | b[3][i] << 3);
        const unsigned c1 =
            unsigned(b[0][i + 1] | b[1][i + 1] << 1 | b[2][i + 1] << 2 | b[3][i + 1] << 3);
        return unsigned(kSpread[c0]) | unsigned(kSpread[c1]) << 1;
    }

    /// The join mask of the asymptotic decider for the cube at (i, j, k).
    unsigned joinMask(unsigned config, int i, std::size_t r00) const {
        const unsigned faces = ambiguousFaces(config);
        if (!faces || m_p.topology == IsoTopology::Classic) return 0;
        float value[8];
        for (int c = 0; c < 8; ++c) {
            const std::size_t r = r00 + std::size_t((c >> 1) & 1) + std::size_t(c >> 2) * m_ny;
            value[c] = samples(r)[i + (c & 1)] - m_p.value;
        }
        unsigned mask = 0;
        for (int f = 0; f < 6; ++f) {
            if (!((faces >> f) & 1)) continue;
            const auto& q = kCubeFaces[std::size_t(f)];
            if (insideCornersJoined(value[q[0]], value[q[1]], value[q[2]], value[q[3]]))
                mask |= 1u << f;
        }
        return mask;
    }

    // Pass 2: y- and z-edge crossings between neighbouring rows; triangles per row of cubes.
    void countCrossings() {
        const int nx = m_nx, ny = m_ny, nz = m_nz;
        const std::size_t yPairs = std::size_t(ny - 1) * nz, zPairs = std::size_t(ny) * (nz - 1);
        const std::size_t cubeRows = std::size_t(ny - 1) * (nz - 1);
        m_yCount.assign(yPairs + 1, 0);
        m_zCount.assign(zPairs + 1, 0);
        m_tCount.assign(cubeRows + 1, 0);
        m_cCount.assign(cubeRows + 1, 0);
        m_ySpan.resize(yPairs);
        m_zSpan.resize(zPairs);
        m_cubeSpan.resize(cubeRows);
        m_ambiguous.assign(cubeRows, 0);
        auto countPair = [&](std::size_t a, std::size_t b, Span& span) {
            span = spanOf(std::array<std::size_t, 2>{a, b});
            const std::uint8_t *ba = inside(a), *bb = inside(b);
            std::size_t n = 0;
            for (int i = span.lo; i <= span.hi; ++i) n += ba[i] != bb[i];
            return n;
        };
        tbb::parallel_for(tbb::blocked_range<int>(0, nz, 1), [&](const auto& range) {
            for (int k = range.begin(); k < range.end(); ++k)
                for (int j = 0; j < ny; ++j) {
                    if (j + 1 < ny) {
                        const std::size_t p = std::size_t(k) * (ny - 1) + j;
                        m_yCount[p] = countPair(row(j, k), row(j + 1, k), m_ySpan[p]);
                    }
                    if (k + 1 < nz) {
                        const std::size_t p = row(j, k);
                        m_zCount[p] = countPair(row(j, k), row(j, k + 1), m_zSpan[p]);
                    }
                    if (j + 1 < ny && k + 1 < nz) countCubes(j, k);
                }
        });
        (void)nx;
    }

    void countCubes(int j, int k) {
        const std::size_t q = std::size_t(k) * (m_ny - 1) + j;
        const std::size_t r00 = row(j, k);
        const std::array<std::size_t, 4> rs = {r00, r00 + 1, r00 + m_ny, r00 + m_ny + 1};
        Span s = spanOf(rs);
        s.hi = std::min(s.hi, m_nx - 1); // cubes [lo, hi): the last sample starts none
        m_cubeSpan[q] = s;
        const std::array<const std::uint8_t*, 4> b = {inside(rs[0]), inside(rs[1]), inside(rs[2]),
                                                      inside(rs[3])};
        std::size_t triangles = 0, ambiguous = 0, centres = 0;
        for (int i = s.lo; i < s.hi; ++i) {
            const unsigned config = configuration(b, i);
            if (config == 0 || config == 255) continue;
            const unsigned faces = ambiguousFaces(config);
            ambiguous += std::size_t(__builtin_popcount(faces));
            const CubeCase& cc = cubeCase(config, faces ? joinMask(config, i, r00) : 0);
            triangles += cc.triangleCount;
            centres += cc.centreCount;
        }
        m_tCount[q] = triangles;
        m_cCount[q] = centres;
        m_ambiguous[q] = ambiguous;
    }

    /// Exclusive prefix sum in place; returns the total.
    static std::size_t scan(std::vector<std::size_t>& counts) {
        std::size_t sum = 0;
        for (auto& c : counts) {
            const std::size_t n = c;
            c = sum;
            sum += n;
        }
        return sum;
    }

    glm::vec3 gradient(int i, int j, int k) const {
        auto at = [&](int x, int y, int z) { return m_v.at(x, y, z); };
        auto diff = [](float lo, float hi, bool centred) {
            return centred ? 0.5f * (hi - lo) : hi - lo;
        };
        const int i0 = std::max(i - 1, 0), i1 = std::min(i + 1, m_nx - 1);
        const int j0 = std::max(j - 1, 0), j1 = std::min(j + 1, m_ny - 1);
        const int k0 = std::max(k - 1, 0), k1 = std::min(k + 1, m_nz - 1);
        return {diff(at(i0, j, k), at(i1, j, k), i1 - i0 == 2),
                diff(at(i, j0, k), at(i, j1, k), j1 - j0 == 2),
                diff(at(i, j, k0), at(i, j, k1), k1 - k0 == 2)};
    }

    /// The vertex on the edge from sample a to sample a + axis.
    void writeVertex(Mesh& mesh, std::size_t id, int i, int j, int k, int axis) const {
        const glm::ivec3 a(i, j, k);
        glm::ivec3 b = a;
        b[axis] += 1;
        const float va = m_v.at(a.x, a.y, a.z), vb = m_v.at(b.x, b.y, b.z);
        float t = (m_p.value - va) / (vb - va);
        if (!(t >= 0.0f)) t = 0.0f; // NaN samples: the vertex at the finite end
        if (!(t <= 1.0f)) t = 1.0f;
        glm::dvec3 index(a);
        index[axis] += t;
        mesh.positions[id] = glm::vec3(m_v.toWorld.apply(index));
        if (mesh.normals.empty()) return;
        const glm::vec3 g = glm::mix(gradient(a.x, a.y, a.z), gradient(b.x, b.y, b.z), t);
        // Gradients transform by the inverse transpose; the normal points down the gradient.
        const glm::vec3 n = -(m_normalMatrix * g);
        const float len = glm::length(n);
        mesh.normals[id] = len > 0 && std::isfinite(len) ? n / len : glm::vec3(0.0f);
    }

    void writeVertices(Mesh& mesh) {
        m_normalMatrix = glm::mat3(glm::transpose(glm::inverse(m_v.toWorld.axes)));
        const int ny = m_ny, nz = m_nz;
        tbb::parallel_for(tbb::blocked_range<int>(0, nz, 1), [&](const auto& range) {
            for (int k = range.begin(); k < range.end(); ++k)
                for (int j = 0; j < ny; ++j) {
                    const std::size_t r = row(j, k);
                    const std::uint8_t* b = inside(r);
                    std::size_t id = m_xCount[r];
                    for (int i = m_trim[r].lo; i < m_trim[r].hi; ++i)
                        if (b[i] != b[i + 1]) writeVertex(mesh, id++, i, j, k, 0);
                    if (j + 1 < ny) {
                        const std::size_t p = std::size_t(k) * (ny - 1) + j;
                        const std::uint8_t* c = inside(row(j + 1, k));
                        id = m_yBase + m_yCount[p];
                        for (int i = m_ySpan[p].lo; i <= m_ySpan[p].hi; ++i)
                            if (b[i] != c[i]) writeVertex(mesh, id++, i, j, k, 1);
                    }
                    if (k + 1 < nz) {
                        const std::uint8_t* c = inside(row(j, k + 1));
                        id = m_zBase + m_zCount[r];
                        for (int i = m_zSpan[r].lo; i <= m_zSpan[r].hi; ++i)
                            if (b[i] != c[i]) writeVertex(mesh, id++, i, j, k, 2);
                    }
                }
        });
    }

    void writeTriangles(Mesh& mesh) const {
        const int ny = m_ny, nz = m_nz;
        tbb::parallel_for(tbb::blocked_range<int>(0, nz - 1, 1), [&](const auto& range) {
            for (int k = range.begin(); k < range.end(); ++k)
                for (int j = 0; j + 1 < ny; ++j) writeCubeRow(mesh, j, k);
        });
    }

    void writeCubeRow(Mesh& mesh, int j, int k) const {
        const std::size_t q = std::size_t(k) * (m_ny - 1) + j;
        if (m_tCount[q + 1] == m_tCount[q]) return;
        const std::size_t r00 = row(j, k);
        const std::array<std::size_t, 4> rs = {r00, r00 + 1, r00 + m_ny, r00 + m_ny + 1};
        const std::array<const std::uint8_t*, 4> b = {inside(rs[0]), inside(rs[1]), inside(rs[2]),
                                                      inside(rs[3])};
        // The id of the next crossing on each of the cube row's edge lines: x-edges of the
        // rows (y, z) at index y + 2z; y-edges of the pairs at z = 0, 1; z-edges at y = 0, 1.
        std::size_t xc[4], yc[2], zc[2];
        for (int m = 0; m < 4; ++m) xc[m] = m_xCount[rs[std::size_t(m)]];
        for (int z = 0; z < 2; ++z) yc[z] = m_yBase + m_yCount[std::size_t(k + z) * (m_ny - 1) + j];
        for (int y = 0; y < 2; ++y) zc[y] = m_zBase + m_zCount[row(j + y, k)];
        std::size_t t = m_tCount[q];
        std::size_t centre = m_cBase + m_cCount[q];
        const Span s = m_cubeSpan[q];
        for (int i = s.lo; i < s.hi; ++i) {
            const unsigned c = configuration(b, i);
            if (c == 0 || c == 255) continue;
            const auto bit = [c](int corner) { return (c >> corner) & 1u; };
            std::uint32_t id[kCentreEdge + 2];
            for (int m = 0; m < 4; ++m) id[m] = std::uint32_t(xc[m]);
            for (int z = 0; z < 2; ++z) {
                const unsigned at0 = bit(4 * z) != bit(2 + 4 * z); // y-edge at x = 0
                id[4 + 2 * z] = std::uint32_t(yc[z]);
                id[5 + 2 * z] = std::uint32_t(yc[z] + at0);
            }
            for (int y = 0; y < 2; ++y) {
                const unsigned at0 = bit(2 * y) != bit(2 * y + 4); // z-edge at x = 0
                id[8 + 2 * y] = std::uint32_t(zc[y]);
                id[9 + 2 * y] = std::uint32_t(zc[y] + at0);
            }
            const unsigned faces = ambiguousFaces(c);
            const CubeCase& cc = cubeCase(c, faces ? joinMask(c, i, r00) : 0);
            for (int n = 0; n < cc.centreCount; ++n) {
                id[kCentreEdge + n] = std::uint32_t(centre);
                writeCentre(mesh, centre++, cc.centreEdges[std::size_t(n)], id);
            }
            for (int n = 0; n < cc.triangleCount; ++n) {
                const auto& e = cc.triangles[std::size_t(n)];
                mesh.triangles[t++] = {id[e[0]], id[e[1]], id[e[2]]};
            }
            for (int m = 0; m < 4; ++m) xc[m] += bit(2 * m) != bit(2 * m + 1);
            for (int z = 0; z < 2; ++z) yc[z] += bit(4 * z) != bit(2 + 4 * z);
            for (int y = 0; y < 2; ++y) zc[y] += bit(2 * y) != bit(2 * y + 4);
        }
    }

    /// A polygon's centre vertex: the mean of its edge vertices (cube_cases.h).
    static void writeCentre(Mesh& mesh, std::size_t vertex, unsigned edges,
                            const std::uint32_t* id) {
        glm::vec3 p(0.0f), n(0.0f);
        int count = 0;
        for (int e = 0; e < 12; ++e) {
            if (!((edges >> e) & 1)) continue;
            p += mesh.positions[id[e]];
            if (!mesh.normals.empty()) n += mesh.normals[id[e]];
            ++count;
        }
        mesh.positions[vertex] = p / float(count);
        if (!mesh.normals.empty()) {
            const float len = glm::length(n);
            mesh.normals[vertex] = len > 0 ? n / len : glm::vec3(0.0f);
        }
    }

    /// A vertex whose gradient vanished (a flat plateau at the value) takes the mean of its
    /// triangles' normals.
    void fixZeroNormals(Mesh& mesh) const {
        std::vector<std::uint32_t> zero;
        for (std::size_t v = 0; v < mesh.normals.size(); ++v)
            if (mesh.normals[v] == glm::vec3(0.0f)) zero.push_back(std::uint32_t(v));
        if (zero.empty()) return;
        std::vector<glm::vec3> sum(mesh.normals.size(), glm::vec3(0.0f));
        for (const auto& tri : mesh.triangles) {
            const glm::vec3 n = glm::cross(mesh.positions[tri.y] - mesh.positions[tri.x],
                                           mesh.positions[tri.z] - mesh.positions[tri.x]);
            for (const auto v : {tri.x, tri.y, tri.z}) sum[v] += n;
        }
        for (const auto v : zero) {
            const float len = glm::length(sum[v]);
            mesh.normals[v] = len > 0 ? sum[v] / len : glm::vec3(0, 0, 1);
        }
    }

    const Volume& m_v;
    const IsosurfaceParams& m_p;
    int m_nx, m_ny, m_nz;
    std::vector<std::uint8_t> m_inside;
    std::vector<Span> m_trim, m_ySpan, m_zSpan, m_cubeSpan;
    std::vector<std::size_t> m_xCount, m_yCount, m_zCount, m_tCount, m_cCount, m_ambiguous;
    std::size_t m_yBase = 0, m_zBase = 0, m_cBase = 0;
    glm::mat3 m_normalMatrix{1.0f};
};

} // namespace

Mesh extractIsosurface(const Volume& volume, const IsosurfaceParams& params,
                       IsosurfaceStats* stats) {
    params.validate();
    if (volume.values.size() != volume.voxelCount())
        throw UsageError("extractIsosurface: the volume's samples do not match its size");
    const auto t0 = std::chrono::steady_clock::now();
    IsosurfaceStats s;
    Mesh mesh = FlyingEdges(volume, params).run(s);
    s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (stats) {
        s.area = meshArea(mesh);
        *stats = s;
    }
    return mesh;
}

} // namespace chiaro
