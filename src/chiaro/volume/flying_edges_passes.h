// The passes of Flying Edges (isosurface.h), included twice: by isosurface.cpp for the
// baseline x86-64 and by isosurface_popcnt.cpp compiled for the POPCNT instruction (the
// passes count bits in every word; without the instruction a popcount is a library call and
// the extraction is 40% slower). extractIsosurface picks one at run time. Each inclusion
// puts the passes in its own namespace, CHIARO_FLYING_EDGES_NAMESPACE.
//
// Rows' samples are classified into bit masks (64 samples a word); every further pass works
// on words: a row's x-edge crossings are b ^ (b >> 1), the y- and z-edges' between two
// rows a ^ b, a cube row's crossed cubes their union, a vertex's index the count of
// crossings before it on its line (a popcount); only crossed cubes and crossing edges are
// visited.
#include "chiaro/core/error.h"
#include "chiaro/volume/cube_cases.h"
#include "chiaro/volume/isosurface.h"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <memory>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <vector>
#if defined(__SSE2__)
#include <immintrin.h>
#endif

#ifndef CHIARO_FLYING_EDGES_NAMESPACE
#error "define CHIARO_FLYING_EDGES_NAMESPACE before including flying_edges_passes.h"
#endif

namespace chiaro::CHIARO_FLYING_EDGES_NAMESPACE {

using Word = std::uint64_t;
constexpr int kBits = 64;

/// Set bits below bit `n` of a word (n in 0..64).
inline Word below(int n) {
    return n >= kBits ? ~Word(0) : (Word(1) << n) - 1;
}

/// Bits i and i + 1 of a row's mask, as bits 0 and 1.
inline unsigned twoBits(const Word* m, int i) {
    const int w = i / kBits, b = i % kBits;
    const Word lo = m[w] >> b;
    return unsigned(b == kBits - 1 ? (lo & 1) | ((m[w + 1] & 1) << 1) : lo & 3);
}

/// Crossings below bit i of a mask of W words, given its words' prefix counts.
inline std::size_t rank(const Word* m, const std::uint32_t* prefix, int i) {
    return prefix[i / kBits] + std::size_t(std::popcount(m[i / kBits] & below(i % kBits)));
}

/// The set bits of a mask of `words` words, in order: f(index).
template <class F>
void forEachBit(const Word* m, int words, F&& f) {
    for (int w = 0; w < words; ++w)
        for (Word x = m[w]; x; x &= x - 1) f(w * kBits + std::countr_zero(x));
}

/// Classifies `n` samples against `iso` into bits (sample i → bit i % 64 of word i / 64;
/// the last word's unused bits 0). SSE2, x86-64's baseline: four compares a movemask.
inline void classify(const float* __restrict s, int n, float iso, Word* __restrict out) {
    const int words = (n + kBits - 1) / kBits;
    for (int w = 0; w < words; ++w) {
        const int base = w * kBits, count = std::min(kBits, n - base);
        Word word = 0;
        int i = 0;
#if defined(__SSE2__)
        const __m128 t = _mm_set1_ps(iso);
        for (; i + 4 <= count; i += 4)
            word |= Word(_mm_movemask_ps(_mm_cmpge_ps(_mm_loadu_ps(s + base + i), t))) << i;
#endif
        for (; i < count; ++i) word |= Word(s[base + i] >= iso) << i;
        out[w] = word;
    }
}

// spread[b]: 4 bits (corners x = 0 of the rows (y, z) = (0,0), (1,0), (0,1), (1,1)) moved to
// the configuration's bits 0, 2, 4, 6.
constexpr std::array<std::uint8_t, 16> kSpread = [] {
    std::array<std::uint8_t, 16> s{};
    for (int b = 0; b < 16; ++b)
        s[std::size_t(b)] =
            std::uint8_t((b & 1) | ((b & 2) << 1) | ((b & 4) << 2) | ((b & 8) << 3));
    return s;
}();

/// The masks of one row of cubes: which of its 8 edge lines cross where, which cubes the
/// surface passes through, and the prefix counts that turn a crossing's place into its
/// vertex's rank on its line.
struct CubeRowMasks {
    int words = 0;
    // Lines: 0–3 x-edges of the rows (y, z) at y + 2z; 4–5 y-edges of the pairs at z = 0, 1;
    // 6–7 z-edges of the pairs at y = 0, 1.
    std::vector<Word> lines, active;
    std::vector<std::uint32_t> prefix;
    explicit CubeRowMasks(int w)
        : words(w), lines(8 * std::size_t(w)), active(std::size_t(w)), prefix(8 * std::size_t(w)) {}
    const Word* line(int l) const { return lines.data() + std::size_t(l) * words; }
    const std::uint32_t* prefixOf(int l) const { return prefix.data() + std::size_t(l) * words; }
};

class FlyingEdges {
  public:
    FlyingEdges(const Volume& v, const IsosurfaceParams& p)
        : m_v(v), m_p(p), m_nx(v.size.x), m_ny(v.size.y), m_nz(v.size.z),
          m_words((v.size.x + kBits - 1) / kBits), m_table(cubeCaseTable()) {}

    Mesh run(IsosurfaceStats& stats) {
        Mesh mesh;
        if (m_nx < 2 || m_ny < 2 || m_nz < 2) return mesh;
        using Clock = std::chrono::steady_clock;
        auto t = Clock::now();
        const auto lap = [&t] {
            const auto now = Clock::now();
            const double s = std::chrono::duration<double>(now - t).count();
            t = now;
            return s;
        };
        classifyRows(); // pass 1
        stats.classifySeconds = lap();
        countCrossings(); // pass 2
        stats.countSeconds = lap();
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
        stats.allocateSeconds = lap();
        writeVertices(mesh); // pass 4
        stats.verticesSeconds = lap();
        writeTriangles(mesh);
        if (m_p.normals) fixZeroNormals(mesh);
        stats.trianglesSeconds = lap();
        stats.vertices = vertices;
        stats.triangles = triangles;
        for (const auto a : m_ambiguous) stats.ambiguousFaces += a;
        return mesh;
    }

  private:
    std::size_t row(int j, int k) const { return std::size_t(k) * m_ny + j; }
    const float* samples(std::size_t r) const { return m_v.values.data() + r * m_nx; }
    /// Row r's classification: bit i set when sample i is inside.
    const Word* bits(std::size_t r) const { return m_bits.get() + r * m_words; }

    /// The row's x-edge crossings: bit i set when samples i and i + 1 differ (i < nx − 1).
    void xCrossings(std::size_t r, Word* out) const {
        const Word* b = bits(r);
        for (int w = 0; w < m_words; ++w) {
            const Word next = w + 1 < m_words ? b[w + 1] << (kBits - 1) : 0;
            out[w] = b[w] ^ ((b[w] >> 1) | next);
        }
        out[m_words - 1] &= below((m_nx - 1) - (m_words - 1) * kBits);
    }
    /// Where rows a and b differ (the crossings of the edges between them).
    void pairCrossings(std::size_t a, std::size_t b, Word* out) const {
        const Word *x = bits(a), *y = bits(b);
        for (int w = 0; w < m_words; ++w) out[w] = x[w] ^ y[w];
    }
    std::size_t popcount(const Word* m) const {
        std::size_t n = 0;
        for (int w = 0; w < m_words; ++w) n += std::size_t(std::popcount(m[w]));
        return n;
    }

    // Pass 1: every row's samples as bits.
    void classifyRows() {
        const std::size_t rows = std::size_t(m_ny) * m_nz;
        // Not value-initialised: classify() writes every word, in parallel, so the pages
        // are first touched by the threads that use them.
        m_bits.reset(new Word[rows * m_words]);
        m_uniform.reset(new std::uint8_t[rows]);
        const float iso = m_p.value;
        const Word full = below(m_nx - (m_words - 1) * kBits);
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, rows, 64), [&](const auto& range) {
            for (std::size_t r = range.begin(); r < range.end(); ++r) {
                Word* b = m_bits.get() + r * m_words;
                classify(samples(r), m_nx, iso, b);
                // 1: all outside, 2: all inside, 0: mixed.
                bool none = true, all = true;
                for (int w = 0; w < m_words; ++w) {
                    const Word f = w + 1 < m_words ? ~Word(0) : full;
                    none &= b[w] == 0;
                    all &= b[w] == f;
                }
                m_uniform[r] = none ? 1 : all ? 2 : 0;
            }
        });
    }

    /// The cubes of cube row (j, k) that the surface crosses: one of its x-edges crosses, or
    /// its rows differ at its first corner (then they differ somewhere, or an x-edge
    /// crosses). Masked to the nx − 1 cubes.
    void activeCubes(const std::size_t* rs, Word* active) const {
        const Word *b0 = bits(rs[0]), *b1 = bits(rs[1]), *b2 = bits(rs[2]), *b3 = bits(rs[3]);
        const int W = m_words;
        for (int w = 0; w < W; ++w) {
            const Word n0 = w + 1 < W ? b0[w + 1] << (kBits - 1) : 0;
            const Word n1 = w + 1 < W ? b1[w + 1] << (kBits - 1) : 0;
            const Word n2 = w + 1 < W ? b2[w + 1] << (kBits - 1) : 0;
            const Word n3 = w + 1 < W ? b3[w + 1] << (kBits - 1) : 0;
            // Bit i: any of the 8 corners of cube i differs from corner 0.
            const Word c0 = b0[w], c1 = (b0[w] >> 1) | n0;
            active[w] = (c0 ^ c1) | (c0 ^ b1[w]) | (c0 ^ ((b1[w] >> 1) | n1)) | (c0 ^ b2[w]) |
                        (c0 ^ ((b2[w] >> 1) | n2)) | (c0 ^ b3[w]) | (c0 ^ ((b3[w] >> 1) | n3));
        }
        active[W - 1] &= below((m_nx - 1) - (W - 1) * kBits);
    }

    /// The 8 lines' crossings, their prefix counts and the active cubes of cube row (j, k).
    void cubeRowMasks(int j, int k, CubeRowMasks& m) const {
        const std::size_t r00 = row(j, k);
        const std::size_t rs[4] = {r00, r00 + 1, r00 + m_ny, r00 + m_ny + 1};
        Word* l = m.lines.data();
        const int W = m_words;
        for (int q = 0; q < 4; ++q) xCrossings(rs[q], l + q * W);
        pairCrossings(rs[0], rs[1], l + 4 * W); // y-edges, z = 0
        pairCrossings(rs[2], rs[3], l + 5 * W); // y-edges, z = 1
        pairCrossings(rs[0], rs[2], l + 6 * W); // z-edges, y = 0
        pairCrossings(rs[1], rs[3], l + 7 * W); // z-edges, y = 1
        activeCubes(rs, m.active.data());
        for (int line = 0; line < 8; ++line) {
            std::uint32_t sum = 0;
            for (int w = 0; w < W; ++w) {
                m.prefix[std::size_t(line * W + w)] = sum;
                sum += std::uint32_t(std::popcount(l[line * W + w]));
            }
        }
    }

    unsigned configuration(const std::size_t* rs, int i) const {
        const unsigned a = twoBits(bits(rs[0]), i), b = twoBits(bits(rs[1]), i),
                       c = twoBits(bits(rs[2]), i), d = twoBits(bits(rs[3]), i);
        const unsigned c0 = (a & 1) | (b & 1) << 1 | (c & 1) << 2 | (d & 1) << 3;
        const unsigned c1 = (a >> 1) | (b >> 1) << 1 | (c >> 1) << 2 | (d >> 1) << 3;
        return unsigned(kSpread[c0]) | unsigned(kSpread[c1]) << 1;
    }

    /// The case of the cube at (i, j, k) of configuration `config`: with the asymptotic
    /// decider's joins on its ambiguous faces, and with MC33 its interior test's tube.
    const CubeCase& caseOf(unsigned config, int i, std::size_t r00) const {
        const unsigned faces = m_table.ambiguous[config];
        const bool decide = m_p.topology != IsoTopology::Classic && faces;
        const bool interior = m_p.topology == IsoTopology::Mc33 && m_table.interior[config];
        if (!decide && !interior) return m_table.cases[config * 64];
        float value[8];
        for (int c = 0; c < 8; ++c) {
            const std::size_t r = r00 + std::size_t((c >> 1) & 1) + std::size_t(c >> 2) * m_ny;
            value[c] = samples(r)[i + (c & 1)] - m_p.value;
        }
        unsigned mask = 0;
        if (decide)
            for (int f = 0; f < 6; ++f) {
                if (!((faces >> f) & 1)) continue;
                const auto& q = kCubeFaces[std::size_t(f)];
                if (insideCornersJoined(value[q[0]], value[q[1]], value[q[2]], value[q[3]]))
                    mask |= 1u << f;
            }
        const unsigned index = config * 64 + mask;
        const unsigned first = m_table.tunnelFirst[index], last = m_table.tunnelFirst[index + 1];
        if (interior && last > first) {
            std::array<std::array<std::uint8_t, 2>, 12> pairs;
            const int n = interiorJoins(value, pairs);
            const std::uint32_t regions = m_table.regions[index];
            for (int p = 0; p < n; ++p) {
                const unsigned ra = (regions >> (4 * pairs[std::size_t(p)][0])) & 15,
                               rb = (regions >> (4 * pairs[std::size_t(p)][1])) & 15;
                if (ra == rb) continue; // already one region on the cube's faces
                for (unsigned t = first; t < last; ++t) {
                    const TunnelCase& tc = m_table.tunnels[t];
                    if ((tc.regionA == ra && tc.regionB == rb) ||
                        (tc.regionA == rb && tc.regionB == ra))
                        return tc.cube;
                }
            }
        }
        return m_table.cases[index];
    }

    // Pass 2: crossings per row (x) and per pair of rows (y, z); triangles per cube row.
    void countCrossings() {
        const int ny = m_ny, nz = m_nz;
        const std::size_t rows = std::size_t(ny) * nz;
        const std::size_t cubeRows = std::size_t(ny - 1) * (nz - 1);
        m_xCount.assign(rows + 1, 0);
        m_yCount.assign(std::size_t(ny - 1) * nz + 1, 0);
        m_zCount.assign(std::size_t(ny) * (nz - 1) + 1, 0);
        m_tCount.assign(cubeRows + 1, 0);
        m_cCount.assign(cubeRows + 1, 0);
        m_ambiguous.assign(cubeRows, 0);
        tbb::parallel_for(tbb::blocked_range<int>(0, nz, 1), [&](const auto& range) {
            std::vector<Word> scratch(std::size_t(m_words), 0);
            CubeRowMasks masks(m_words);
            for (int k = range.begin(); k < range.end(); ++k)
                for (int j = 0; j < ny; ++j) {
                    const std::size_t r = row(j, k);
                    xCrossings(r, scratch.data());
                    m_xCount[r] = popcount(scratch.data());
                    if (j + 1 < ny) {
                        pairCrossings(r, row(j + 1, k), scratch.data());
                        m_yCount[std::size_t(k) * (ny - 1) + j] = popcount(scratch.data());
                    }
                    if (k + 1 < nz) {
                        pairCrossings(r, row(j, k + 1), scratch.data());
                        m_zCount[r] = popcount(scratch.data());
                    }
                    if (j + 1 < ny && k + 1 < nz) countCubes(j, k, masks);
                }
        });
    }

    void countCubes(int j, int k, CubeRowMasks& m) {
        const std::size_t q = std::size_t(k) * (m_ny - 1) + j;
        const std::size_t r00 = row(j, k);
        const std::size_t rs[4] = {r00, r00 + 1, r00 + m_ny, r00 + m_ny + 1};
        // Four rows all outside (or all inside): no cube crossed. Most of a scan's rows are
        // air.
        const std::uint8_t u = m_uniform[rs[0]];
        if (u && m_uniform[rs[1]] == u && m_uniform[rs[2]] == u && m_uniform[rs[3]] == u) {
            m_tCount[q] = m_cCount[q] = m_ambiguous[q] = 0;
            return;
        }
        activeCubes(rs, m.active.data()); // the lines are only needed to write
        std::size_t triangles = 0, ambiguous = 0, centres = 0;
        forEachBit(m.active.data(), m_words, [&](int i) {
            const unsigned config = configuration(rs, i);
            ambiguous += std::size_t(std::popcount(unsigned(m_table.ambiguous[config])));
            const CubeCase& cc = caseOf(config, i, r00);
            triangles += cc.triangleCount;
            centres += cc.centreCount;
        });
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

    /// The central-difference gradient at sample (i, j, k) of `s` (that sample's address),
    /// one-sided at the grid's faces.
    glm::vec3 gradient(const float* s, int i, int j, int k) const {
        const std::ptrdiff_t sy = m_nx, sz = std::ptrdiff_t(m_nx) * m_ny;
        const auto diff = [s](std::ptrdiff_t lo, std::ptrdiff_t hi, float scale) {
            return scale * (s[hi] - s[lo]);
        };
        const bool x0 = i == 0, x1 = i == m_nx - 1, y0 = j == 0, y1 = j == m_ny - 1, z0 = k == 0,
                   z1 = k == m_nz - 1;
        return {diff(x0 ? 0 : -1, x1 ? 0 : 1, x0 || x1 ? 1.0f : 0.5f),
                diff(y0 ? 0 : -sy, y1 ? 0 : sy, y0 || y1 ? 1.0f : 0.5f),
                diff(z0 ? 0 : -sz, z1 ? 0 : sz, z0 || z1 ? 1.0f : 0.5f)};
    }

    /// The vertex on the edge from sample (i, j, k) one step along `axis`.
    void writeVertex(Mesh& mesh, std::size_t id, int i, int j, int k, int axis) const {
        const std::ptrdiff_t step = axis == 0   ? 1
                                    : axis == 1 ? std::ptrdiff_t(m_nx)
                                                : std::ptrdiff_t(m_nx) * m_ny;
        const float* a = m_v.values.data() + m_v.index(i, j, k);
        const float va = a[0], vb = a[step];
        float t = (m_p.value - va) / (vb - va);
        if (!std::isfinite(va))
            t = 1.0f; // a NaN or infinite sample: the vertex at the other end
        else if (!std::isfinite(vb))
            t = 0.0f;
        else
            t = std::clamp(t, 0.0f, 1.0f);
        glm::vec3 index{float(i), float(j), float(k)};
        index[axis] += t;
        mesh.positions[id] = m_origin + m_axes * index;
        if (mesh.normals.empty()) return;
        glm::ivec3 b(i, j, k);
        b[axis] += 1;
        glm::vec3 g;
        if (i > 0 && j > 0 && k > 0 && b.x < m_nx - 1 && b.y < m_ny - 1 && b.z < m_nz - 1) {
            // Both ends inside the grid: central differences without the faces' cases (the
            // common case, and the one this loop spends its time on).
            const std::ptrdiff_t sy = m_nx, sz = std::ptrdiff_t(m_nx) * m_ny;
            const float* c = a + step;
            const glm::vec3 ga(a[1] - a[-1], a[sy] - a[-sy], a[sz] - a[-sz]);
            const glm::vec3 gb(c[1] - c[-1], c[sy] - c[-sy], c[sz] - c[-sz]);
            g = 0.5f * glm::mix(ga, gb, t);
        } else {
            g = glm::mix(gradient(a, i, j, k), gradient(a + step, b.x, b.y, b.z), t);
        }
        // Gradients transform by the inverse transpose; the normal points down the gradient.
        const glm::vec3 n = -(m_normalMatrix * g);
        const float len2 = glm::dot(n, n);
        mesh.normals[id] = len2 > 0 && std::isfinite(len2) ? n / std::sqrt(len2) : glm::vec3(0.0f);
    }

    void writeVertices(Mesh& mesh) {
        m_normalMatrix = glm::mat3(glm::transpose(glm::inverse(m_v.toWorld.axes)));
        m_axes = glm::mat3(m_v.toWorld.axes);
        m_origin = glm::vec3(m_v.toWorld.origin);
        const int ny = m_ny, nz = m_nz;
        tbb::parallel_for(tbb::blocked_range<int>(0, nz, 1), [&](const auto& range) {
            std::vector<Word> scratch(std::size_t(m_words), 0);
            for (int k = range.begin(); k < range.end(); ++k)
                for (int j = 0; j < ny; ++j) {
                    const std::size_t r = row(j, k);
                    std::size_t id = m_xCount[r];
                    xCrossings(r, scratch.data());
                    forEachBit(scratch.data(), m_words,
                               [&](int i) { writeVertex(mesh, id++, i, j, k, 0); });
                    if (j + 1 < ny) {
                        id = m_yBase + m_yCount[std::size_t(k) * (ny - 1) + j];
                        pairCrossings(r, row(j + 1, k), scratch.data());
                        forEachBit(scratch.data(), m_words,
                                   [&](int i) { writeVertex(mesh, id++, i, j, k, 1); });
                    }
                    if (k + 1 < nz) {
                        id = m_zBase + m_zCount[r];
                        pairCrossings(r, row(j, k + 1), scratch.data());
                        forEachBit(scratch.data(), m_words,
                                   [&](int i) { writeVertex(mesh, id++, i, j, k, 2); });
                    }
                }
        });
    }

    void writeTriangles(Mesh& mesh) const {
        const int ny = m_ny, nz = m_nz;
        tbb::parallel_for(tbb::blocked_range<int>(0, nz - 1, 1), [&](const auto& range) {
            CubeRowMasks masks(m_words);
            for (int k = range.begin(); k < range.end(); ++k)
                for (int j = 0; j + 1 < ny; ++j) writeCubeRow(mesh, j, k, masks);
        });
    }

    void writeCubeRow(Mesh& mesh, int j, int k, CubeRowMasks& m) const {
        const std::size_t q = std::size_t(k) * (m_ny - 1) + j;
        if (m_tCount[q + 1] == m_tCount[q]) return;
        cubeRowMasks(j, k, m);
        const std::size_t r00 = row(j, k);
        const std::size_t rs[4] = {r00, r00 + 1, r00 + m_ny, r00 + m_ny + 1};
        // The first vertex of each line: x-edges of the rows; y-edges of the pairs (j, k + z);
        // z-edges of the pairs (j + y, k).
        std::size_t first[8];
        for (int l = 0; l < 4; ++l) first[l] = m_xCount[rs[l]];
        for (int z = 0; z < 2; ++z)
            first[4 + z] = m_yBase + m_yCount[std::size_t(k + z) * (m_ny - 1) + j];
        for (int y = 0; y < 2; ++y) first[6 + y] = m_zBase + m_zCount[row(j + y, k)];
        const auto idOn = [&](int line, int i) {
            return std::uint32_t(first[line] + rank(m.line(line), m.prefixOf(line), i));
        };
        std::size_t t = m_tCount[q];
        std::size_t centre = m_cBase + m_cCount[q];
        forEachBit(m.active.data(), m_words, [&](int i) {
            const CubeCase& cc = caseOf(configuration(rs, i), i, r00);
            // Only the edges the case uses are looked up (each a rank in its line).
            std::uint32_t id[kCentreEdge + kMaxCentres];
            for (unsigned used = cc.edges; used; used &= used - 1) {
                const int e = std::countr_zero(used);
                if (e < 4)
                    id[e] = idOn(e, i);
                else if (e < 8)
                    id[e] = idOn(4 + ((e - 4) >> 1), i + ((e - 4) & 1));
                else
                    id[e] = idOn(6 + ((e - 8) >> 1), i + ((e - 8) & 1));
            }
            for (int n = 0; n < cc.centreCount; ++n) {
                id[kCentreEdge + n] = std::uint32_t(centre);
                writeCentre(mesh, centre++, cc.centreEdges[std::size_t(n)], id);
            }
            for (int n = 0; n < cc.triangleCount; ++n) {
                const auto& e = cc.triangles[std::size_t(n)];
                mesh.triangles[t++] = {id[e[0]], id[e[1]], id[e[2]]};
            }
        });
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
    int m_nx, m_ny, m_nz, m_words;
    std::unique_ptr<Word[]> m_bits;
    std::unique_ptr<std::uint8_t[]> m_uniform; ///< per row: 1 all outside, 2 all inside, 0 mixed
    std::vector<std::size_t> m_xCount, m_yCount, m_zCount, m_tCount, m_cCount, m_ambiguous;
    std::size_t m_yBase = 0, m_zBase = 0, m_cBase = 0;
    glm::mat3 m_normalMatrix{1.0f};
    glm::mat3 m_axes{1.0f};
    glm::vec3 m_origin{0.0f};
    CubeCaseTable m_table;
};

/// The four passes over `volume`.
inline Mesh flyingEdges(const Volume& volume, const IsosurfaceParams& params,
                        IsosurfaceStats& stats) {
    return FlyingEdges(volume, params).run(stats);
}

} // namespace chiaro::CHIARO_FLYING_EDGES_NAMESPACE
