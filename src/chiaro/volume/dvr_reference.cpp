#include "chiaro/volume/dvr_reference.h"

#include "chiaro/core/parallel.h"

#include <algorithm>
#include <cmath>

namespace chiaro {

namespace glsl {
#include "common/dvr.glsl"
} // namespace glsl

namespace {

/// GL's linear filtering of a 3-D texture of `size` texels at texel-space point x (texel
/// centres at integers), clamped to the edge; `at(i, j, k)` reads a texel.
template <class At>
auto trilinear(glm::vec3 x, glm::ivec3 size, At&& at) {
    const glm::vec3 c = glm::clamp(x, glm::vec3(0.0f), glm::vec3(size - 1));
    const glm::ivec3 i0 = glm::min(glm::ivec3(glm::floor(c)), size - 1);
    const glm::ivec3 i1 = glm::min(i0 + 1, size - 1);
    const glm::vec3 f = c - glm::vec3(i0);
    const auto x00 = glm::mix(at(i0.x, i0.y, i0.z), at(i1.x, i0.y, i0.z), f.x);
    const auto x10 = glm::mix(at(i0.x, i1.y, i0.z), at(i1.x, i1.y, i0.z), f.x);
    const auto x01 = glm::mix(at(i0.x, i0.y, i1.z), at(i1.x, i0.y, i1.z), f.x);
    const auto x11 = glm::mix(at(i0.x, i1.y, i1.z), at(i1.x, i1.y, i1.z), f.x);
    return glm::mix(glm::mix(x00, x10, f.y), glm::mix(x01, x11, f.y), f.z);
}

/// The volume's samples at index-space point q.
float trilinear(const Volume& v, glm::vec3 q) {
    return trilinear(q, v.size, [&](int i, int j, int k) { return v.at(i, j, k); });
}

/// GL's linear filtering of the transfer table (`entries` × `rows` texels, row by row) at
/// coordinate (u, w) in [0, 1]², clamped to the edge.
glm::vec4 transferAt(std::span<const glm::vec4> t, int entries, int rows, float u, float w) {
    const float x = std::clamp(u * float(entries) - 0.5f, 0.0f, float(entries - 1));
    const float y = std::clamp(w * float(rows) - 0.5f, 0.0f, float(rows - 1));
    const int i = std::min(int(x), entries - 2);
    const int j0 = std::min(int(y), rows - 1), j1 = std::min(j0 + 1, rows - 1);
    const auto rowAt = [&](int j) {
        const glm::vec4* r = t.data() + std::size_t(j) * entries;
        return glm::mix(r[i], r[i + 1], x - float(i));
    };
    return glm::mix(rowAt(j0), rowAt(j1), y - float(j0));
}

} // namespace

std::vector<glm::vec4> dvrReference(const Volume& volume, std::span<const glm::vec4> transfer,
                                    std::span<const glm::vec4> integral,
                                    const glsl::VolumeParams& p, int width, int height,
                                    std::span<const glm::vec2> light,
                                    std::span<const float> viewDepth) {
    const glm::ivec3 ls(p.lightSize);
    // The light volume at texture coordinate u (GL's: texel centres at (i + 1/2) / size).
    const auto lightAt = [&](glm::vec3 u) {
        return trilinear(u * glm::vec3(ls) - 0.5f, ls, [&](int i, int j, int k) {
            return light[(std::size_t(k) * ls.y + j) * ls.x + i];
        });
    };
    std::vector<glm::vec4> out(std::size_t(width) * height, glm::vec4(0, 0, 0, 1));
    const glm::vec3 size(p.size);
    const glm::vec2 ndcToView(p.invProjection[0][0], p.invProjection[1][1]);
    const glm::vec3 origin(p.viewToWorld[3]);
    const glm::mat3 toWorld(p.viewToWorld), gradientToWorld(p.gradientToWorld);
    parallelRows(height, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < width; ++x) {
                const glm::vec2 ndc =
                    (glm::vec2(x, y) + 0.5f) / glm::vec2(width, height) * 2.0f - 1.0f;
                const glm::vec3 dv = glm::normalize(glm::vec3(ndc * ndcToView, -1.0f));
                const glm::vec3 d = glm::normalize(toWorld * dv);
                glm::vec2 span = glsl::dvrBoxInterval(p.worldToIndex, size, origin, d);
                const float z = viewDepth.empty() ? 0.0f : viewDepth[std::size_t(y) * width + x];
                if (z > 0.0f) span.y = std::min(span.y, z / -dv.z);
                if (!(span.x < span.y)) continue;
                int n = int(std::ceil((span.y - span.x) / p.step));
                float step = p.step;
                if (n > p.maxSteps) {
                    n = p.maxSteps;
                    step = (span.y - span.x) / float(n);
                }
                const bool pre = p.preintegrate != 0;
                const float j =
                    p.jitter && !pre ? glsl::dvrJitter(glm::ivec2(x, y), p.frame) : 0.5f;
                const float hi = p.transferLo + 1.0f / p.transferScale;
                const auto tableAt = [&](float v) {
                    return glsl::dvrTransferCoordinate(v, p.transferLo, p.transferScale,
                                                       p.transferEntries);
                };
                const auto indexAt = [&](float t) {
                    return glm::vec3(p.worldToIndex * glm::vec4(origin + t * d, 1.0f));
                };
                const int entries = int(p.transferEntries), rows = int(p.transferRows);
                const bool twoD = rows > 1;
                const auto tfAt = [&](std::span<const glm::vec4> t, float v, float row) {
                    return transferAt(t, entries, rows, tableAt(v), row);
                };
                const auto gradientAt = [&](glm::vec3 q) {
                    return glm::vec3(trilinear(volume, q + glm::vec3(1, 0, 0)) -
                                         trilinear(volume, q - glm::vec3(1, 0, 0)),
                                     trilinear(volume, q + glm::vec3(0, 1, 0)) -
                                         trilinear(volume, q - glm::vec3(0, 1, 0)),
                                     trilinear(volume, q + glm::vec3(0, 0, 1)) -
                                         trilinear(volume, q - glm::vec3(0, 0, 1)));
                };
                float vf = pre ? trilinear(volume, indexAt(span.x)) : 0.0f;
                glm::vec3 C(0.0f);
                float T = 1.0f;
                for (int i = 0; i < n && T >= p.terminate; ++i) {
                    const float a = span.x + float(i) * step,
                                b = std::min(span.x + float(i + 1) * step, span.y);
                    const float len = b - a;
                    if (len <= 0.0f) break; // rounding: a last step past the end
                    const glm::vec3 q = indexAt(pre ? b : a + j * len);
                    const float value = trilinear(volume, q);
                    glm::vec3 g(0.0f), gw(0.0f);
                    float m = 0.0f;
                    if (twoD) {
                        g = gradientAt(q);
                        gw = gradientToWorld * (0.5f * g);
                        m = glm::length(gw);
                    }
                    const float row =
                        glsl::dvrGradientCoordinate(m, p.gradientScale, p.transferRows);
                    glm::vec4 tf;
                    if (pre) {
                        const glm::vec4 mid = tfAt(transfer, 0.5f * (vf + value), row);
                        const float sigmaLo = transferAt(transfer, entries, rows, 0.0f, row).w;
                        const float sigmaHi = transferAt(transfer, entries, rows, 1.0f, row).w;
                        const glm::vec4 r = glsl::dvrPreintegrated(
                            len, vf, value, tfAt(integral, vf, row), tfAt(integral, value, row),
                            mid, p.transferLo, hi, sigmaLo, sigmaHi);
                        tf = glm::vec4(glm::vec3(r), r.w / len);
                        vf = value;
                    } else {
                        tf = tfAt(transfer, value, row);
                    }
                    if (tf.w <= 0.0f) continue;
                    const float alpha = glsl::dvrStepOpacity(tf.w, len);
                    glm::vec3 L = glm::vec3(tf) * glm::vec3(p.ambient);
                    if (p.shading) {
                        if (!twoD) {
                            g = gradientAt(q);
                            gw = gradientToWorld * (0.5f * g);
                            m = glm::length(gw);
                        }
                        const glm::vec3 normal = m > 0.0f ? -gw / m : glm::vec3(0.0f);
                        glm::vec2 lv(1.0f);
                        if (p.lightVolume && !light.empty())
                            lv = lightAt(glsl::dvrLightCoordinate(
                                glsl::dvrLightPoint(q, g, size, glm::vec3(p.lightSize)), size,
                                glm::vec3(p.lightSize)));
                        L = glsl::dvrSampleRadiance(
                            glm::vec3(tf), normal, glsl::dvrSurfaceWeight(m, p.surfaceGradient),
                            glm::vec3(p.toSun), glm::vec3(p.sunIlluminance) * (p.toSun.w * lv.x),
                            glm::vec3(p.ambient) * lv.y);
                    }
                    C += T * alpha * L;
                    T *= 1.0f - alpha;
                }
                out[std::size_t(y) * width + x] = glm::vec4(C, T);
            }
    });
    return out;
}

} // namespace chiaro
