#include "chiaro/ao/texel_bake.h"

#include "chiaro/core/error.h"

#include <cmath>
#include <fmt/format.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

namespace chiaro {

namespace {

// Twice the signed area of (a, b, p): the edge function of edge a→b at p.
float edge(glm::vec2 a, glm::vec2 b, glm::vec2 p) {
    return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

} // namespace

void TexelBakeParams::validate() const {
    if (resolution < 1 || resolution > kMaxAoMapResolution)
        throw ParameterError("resolution", fmt::format("must be within 1..{} (got {})",
                                                       kMaxAoMapResolution, resolution));
    if (padding < 0 || padding > 256)
        throw ParameterError("padding", fmt::format("must be within 0..256 (got {})", padding));
}

TexelPoints rasteriseUvAtlas(const Mesh& mesh, int resolution) {
    if (!mesh.hasUvs())
        throw UsageError("the mesh has no texture coordinates (UVs): an AO map needs them "
                         "(bake per vertex instead)");
    TexelBakeParams{resolution}.validate();
    const int W = resolution, H = resolution;
    // Per texel: the triangle and barycentrics it takes, and how well it is covered
    // (2: centre inside, 1: partly covered). Earlier triangles win ties, so the result
    // does not depend on anything but the mesh (overlapping UVs keep the first).
    struct Texel {
        std::uint32_t triangle = 0;
        float b1 = 0, b2 = 0;
        std::uint8_t cover = 0;
    };
    std::vector<Texel> texels(std::size_t(W) * std::size_t(H));
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const glm::uvec3 tri = mesh.triangles[t];
        // UVs repeat (glTF's default wrap; the DamagedHelmet's v runs from 1 to 2): move
        // each triangle by whole tiles so its centroid lies in [0,1)², and wrap the
        // texels of any part that sticks out.
        const glm::vec2 tile =
            glm::floor((mesh.uvs[tri.x] + mesh.uvs[tri.y] + mesh.uvs[tri.z]) / 3.0f);
        // Texel space: x right, y down from the top row.
        auto toTexel = [&](glm::vec2 uv) {
            uv -= tile;
            return glm::vec2(uv.x * float(W), (1.0f - uv.y) * float(H));
        };
        const glm::vec2 a = toTexel(mesh.uvs[tri.x]), b = toTexel(mesh.uvs[tri.y]),
                        c = toTexel(mesh.uvs[tri.z]);
        const float area = edge(a, b, c);
        if (!(std::fabs(area) > 1e-12f) || !std::isfinite(area)) continue; // no UV area
        const float inv = 1.0f / area;
        const glm::vec2 lo = glm::min(a, glm::min(b, c)), hi = glm::max(a, glm::max(b, c));
        // A triangle wider than a tile would cover the whole map: at most one tile's worth.
        const int x0 = std::max(-W, int(std::floor(lo.x - 0.5f)));
        const int y0 = std::max(-H, int(std::floor(lo.y - 0.5f)));
        const int x1 = std::min(x0 + W, std::min(2 * W, int(std::ceil(hi.x + 0.5f))));
        const int y1 = std::min(y0 + H, std::min(2 * H, int(std::ceil(hi.y + 0.5f))));
        // Half the texel's extent across each edge: an edge function above −slack at the
        // centre means the texel square reaches the edge's inner side.
        auto slack = [](glm::vec2 p, glm::vec2 q) {
            return 0.5f * (std::fabs(q.x - p.x) + std::fabs(q.y - p.y));
        };
        // In normalised (barycentric) units, as the edge functions below.
        const float ia = std::fabs(inv);
        const float s0 = slack(b, c) * ia, s1 = slack(c, a) * ia, s2 = slack(a, b) * ia;
        for (int y = y0; y <= y1; ++y)
            for (int x = x0; x <= x1; ++x) {
                const glm::vec2 p(float(x) + 0.5f, float(y) + 0.5f);
                // Oriented so that inside is positive whatever the UV winding.
                float e0 = edge(b, c, p) * inv, e1 = edge(c, a, p) * inv, e2 = edge(a, b, p) * inv;
                std::uint8_t cover;
                if (e0 >= 0.0f && e1 >= 0.0f && e2 >= 0.0f)
                    cover = 2;
                else if (e0 >= -s0 && e1 >= -s1 && e2 >= -s2)
                    cover = 1;
                else
                    continue;
                const int wx = (x % W + W) % W, wy = (y % H + H) % H;
                Texel& tx = texels[std::size_t(wy) * std::size_t(W) + std::size_t(wx)];
                if (cover <= tx.cover) continue;
                if (cover == 1) {
                    // Clamp into the triangle: a point of it near the texel centre.
                    e0 = std::max(e0, 0.0f);
                    e1 = std::max(e1, 0.0f);
                    e2 = std::max(e2, 0.0f);
                    const float sum = e0 + e1 + e2;
                    e1 /= sum;
                    e2 /= sum;
                }
                tx = {std::uint32_t(t), e1, e2, cover};
            }
    }

    TexelPoints out;
    out.width = W;
    out.height = H;
    for (std::size_t i = 0; i < texels.size(); ++i) {
        const Texel& tx = texels[i];
        if (!tx.cover) continue;
        const glm::uvec3 tri = mesh.triangles[tx.triangle];
        const glm::vec3 p0 = mesh.positions[tri.x];
        const glm::vec3 p =
            p0 + tx.b1 * (mesh.positions[tri.y] - p0) + tx.b2 * (mesh.positions[tri.z] - p0);
        const float b0 = 1.0f - tx.b1 - tx.b2;
        glm::vec3 n =
            b0 * mesh.normals[tri.x] + tx.b1 * mesh.normals[tri.y] + tx.b2 * mesh.normals[tri.z];
        glm::vec3 ng = faceNormal(mesh, tx.triangle);
        const float ln = glm::length(n);
        n = ln > 0.0f ? n / ln : ng;
        if (glm::dot(ng, n) < 0.0f) ng = -ng;
        out.points.push_back({p, n, ng});
        out.texels.push_back(std::uint32_t(i));
    }
    return out;
}

void dilate(Image& image, std::vector<std::uint8_t>& covered, int passes) {
    const int W = image.width(), H = image.height(), C = image.channels();
    std::vector<std::uint8_t> next = covered;
    for (int pass = 0; pass < passes; ++pass) {
        bool grew = false;
        for (int y = 0; y < H; ++y)
            for (int x = 0; x < W; ++x) {
                const std::size_t i = std::size_t(y) * std::size_t(W) + std::size_t(x);
                if (covered[i]) continue;
                float sum[4] = {0, 0, 0, 0};
                int count = 0;
                for (int dy = -1; dy <= 1; ++dy)
                    for (int dx = -1; dx <= 1; ++dx) {
                        const int nx = x + dx, ny = y + dy;
                        if (nx < 0 || ny < 0 || nx >= W || ny >= H) continue;
                        if (!covered[std::size_t(ny) * std::size_t(W) + std::size_t(nx)]) continue;
                        for (int c = 0; c < C; ++c) sum[c] += image.at(nx, ny, c);
                        ++count;
                    }
                if (!count) continue;
                for (int c = 0; c < C; ++c) image.at(x, y, c) = sum[c] / float(count);
                next[i] = 1;
                grew = true;
            }
        covered = next;
        if (!grew) break;
    }
}

AoMaps aoMapsFromPoints(const TexelPoints& tp, std::span<const float> ao,
                        std::span<const glm::vec3> bent, std::span<const std::uint8_t> valid,
                        const TexelBakeParams& texel) {
    AoMaps maps;
    maps.coveredTexels = tp.points.size();
    maps.ao = Image(tp.width, tp.height, 1);
    const std::size_t texels = std::size_t(tp.width) * std::size_t(tp.height);
    std::vector<std::uint8_t> covered(texels, 0), invalid(texels, 0);
    for (std::size_t i = 0; i < tp.points.size(); ++i) {
        if (!valid.empty() && !valid[i]) {
            invalid[tp.texels[i]] = 1;
            ++maps.invalidTexels;
            continue;
        }
        maps.ao.data()[tp.texels[i]] = ao[i];
        covered[tp.texels[i]] = 1;
    }
    std::vector<std::uint8_t> coveredBent = covered;
    dilate(maps.ao, covered, texel.padding);
    for (std::size_t i = 0; i < covered.size(); ++i)
        if (!covered[i]) maps.ao.data()[i] = invalid[i] ? 0.0f : 1.0f;
    if (!bent.empty()) {
        maps.bent = Image(tp.width, tp.height, 3);
        for (std::size_t i = 0; i < tp.points.size(); ++i) {
            if (!valid.empty() && !valid[i]) continue;
            const std::uint32_t t = tp.texels[i];
            maps.bent.setRgb(int(t % std::uint32_t(tp.width)), int(t / std::uint32_t(tp.width)),
                             bent[i]);
        }
        dilate(maps.bent, coveredBent, texel.padding);
        for (int y = 0; y < tp.height; ++y) // dilation averages: renormalise
            for (int x = 0; x < tp.width; ++x) {
                const glm::vec3 v = maps.bent.rgb(x, y);
                const float l = glm::length(v);
                maps.bent.setRgb(x, y, l > 0.0f ? v / l : glm::vec3(0.0f));
            }
    }
    return maps;
}

AoMaps bakeAoMaps(const EmbreeScene& scene, const Mesh& mesh, const AoParams& params,
                  const TexelBakeParams& texel, ProgressBar* progress) {
    texel.validate();
    params.validate();
    const TexelPoints tp = rasteriseUvAtlas(mesh, texel.resolution);
    if (tp.points.empty())
        throw Error("the mesh's UVs cover no texel of the map (all UV triangles are degenerate "
                    "or outside [0,1])");
    std::vector<float> ao(tp.points.size());
    std::vector<glm::vec3> bent(texel.bentNormals ? tp.points.size() : 0);
    const AoStats stats = AoTracer(scene, params).trace(tp.points, ao, bent, tp.texels, progress);
    AoMaps maps = aoMapsFromPoints(tp, ao, bent, {}, texel);
    maps.stats = stats;
    return maps;
}

} // namespace chiaro
