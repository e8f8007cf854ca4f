#include "chiaro/env/prefilter.h"

#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/core/parallel.h"

#include <cmath>
#include <fmt/format.h>

namespace chiaro::glsl {
#include "common/ibl.glsl"
#include "common/lighting.glsl"
#include "common/sampling.glsl"
} // namespace chiaro::glsl

namespace chiaro::env {

void PrefilterParams::validate() const {
    if (size < 4 || size > 2048 || (size & (size - 1)) != 0)
        throw ParameterError("prefilter size", "must be a power of two within 4..2048");
    if (levels < 1 || levels > int(std::log2(double(size))) + 1)
        throw ParameterError("prefilter levels", fmt::format("must be within 1..{} for size {}",
                                                             int(std::log2(size)) + 1, size));
    if (samples < 1 || samples > 65536)
        throw ParameterError("prefilter samples", "must be within 1..65536");
}

namespace {

glm::vec2 sobol(std::uint32_t i) {
    return {float(glsl::sobolDim0(i)) * 2.3283064e-10f, float(glsl::sobolDim1(i)) * 2.3283064e-10f};
}

} // namespace

std::vector<CubeMap> prefilterGgx(const CubeMap& source, const PrefilterParams& p) {
    p.validate();
    std::vector<CubeMap> mips; // the source's levels 1, 2, ...
    while ((mips.empty() ? source : mips.back()).size() > 1)
        mips.push_back((mips.empty() ? source : mips.back()).downsampled());
    auto level = [&](int l) -> const CubeMap& {
        return l == 0 ? source : mips[std::size_t(l - 1)];
    };
    const int top = int(mips.size());
    auto sampleLod = [&](glm::vec3 d, float lod) {
        const float l = std::min(lod, float(top));
        const int l0 = int(l);
        const int l1 = std::min(l0 + 1, top);
        return glm::mix(level(l0).sample(d), level(l1).sample(d), l - float(l0));
    };
    const float texel0 =
        float(4.0 * 3.14159265358979 / (6.0 * double(source.size()) * source.size()));
    std::vector<CubeMap> out;
    for (int level = 0; level < p.levels; ++level) {
        const int n = p.size >> level;
        CubeMap cube(n);
        const float roughness = glsl::prefilterRoughness(float(level), float(p.levels));
        const float alpha = roughness * roughness;
        for (int f = 0; f < 6; ++f)
            parallelRows(n, [&](int y0, int y1) {
                for (int y = y0; y < y1; ++y)
                    for (int x = 0; x < n; ++x) {
                        const glm::vec3 N = cube.texelDirection(f, x, y);
                        if (level == 0) {
                            cube.face(f).setRgb(x, y, sampleLod(N, 0.0f));
                            continue;
                        }
                        const glm::mat3 frame = glsl::tangentFrame(N);
                        glm::vec3 sum(0);
                        float weight = 0;
                        for (int i = 0; i < p.samples; ++i) {
                            const glm::vec3 h =
                                frame * glsl::ggxSampleHalfVector(sobol(std::uint32_t(i)), alpha);
                            const float nh = glm::dot(N, h);
                            const glm::vec3 l = 2.0f * nh * h - N; // v = n = r
                            const float nl = glm::dot(N, l);
                            if (nl <= 0) continue;
                            // pdf of l: D (n.h) / (4 v.h), with v.h = n.h here.
                            const float pdf = glsl::ggxDistribution(nh, alpha) * 0.25f;
                            const float lod =
                                glsl::filteredSampleLod(pdf, float(p.samples), texel0);
                            sum += sampleLod(l, lod) * nl;
                            weight += nl;
                        }
                        cube.face(f).setRgb(x, y, weight > 0 ? sum / weight : sampleLod(N, 0.0f));
                    }
            });
        out.push_back(std::move(cube));
    }
    return out;
}

Image dfgTable(int size, int samples) {
    Image t(size, size, 2);
    parallelRows(
        size,
        [&](int y0, int y1) {
            for (int j = y0; j < y1; ++j) {
                const float roughness = (float(j) + 0.5f) / float(size);
                const float alpha = roughness * roughness;
                for (int i = 0; i < size; ++i) {
                    const float nv = (float(i) + 0.5f) / float(size);
                    glm::dvec2 s(0);
                    for (int k = 0; k < samples; ++k)
                        s += glm::dvec2(glsl::dfgSample(nv, alpha, sobol(std::uint32_t(k))));
                    t.at(i, j, 0) = float(s.x / samples);
                    t.at(i, j, 1) = float(s.y / samples);
                }
            }
        },
        1);
    return t;
}

} // namespace chiaro::env
