#include "chiaro/ao/hemicube.h"

#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"

#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>

namespace chiaro::glsl {
#include "common/hemicube.glsl"
} // namespace chiaro::glsl

namespace chiaro {

void HemicubeParams::validate() const {
    if (resolution < 16 || resolution > 512 || (resolution & (resolution - 1)) != 0)
        throw ParameterError(
            "resolution",
            fmt::format("must be a power of two within 16..512 (got {})", resolution));
    if (!(maxDistance > 0.0f)) throw ParameterError("max distance", "must be positive");
    if (!(offset > 0.0f && offset < 0.01f))
        throw ParameterError("offset", "must be within (0, 0.01) of the bounding radius");
}

double hemicubeFaceWeight(int face, int res) {
    double sum = 0;
    const int rows = face == 0 ? res : res / 2;
    for (int j = 0; j < rows; ++j)
        for (int i = 0; i < res; ++i) sum += glsl::hemicubeTexelWeight(face, i, j, res);
    return sum;
}

HemicubeSample hemicubeReduce(std::span<const float> block, int res, float maxDistance) {
    if (block.size() != hemicubeBlockTexels(res))
        throw Error("hemicubeReduce: the block does not have 3 res² texels");
    double open = 0, back = 0, total = 0;
    glm::dvec3 bent(0.0);
    const int width = 3 * res;
    for (int k = 0; k < 3 * res * res; ++k) {
        const glsl::HemicubeTexel t = glsl::hemicubeTexel(k, res);
        const double w = glsl::hemicubeTexelWeight(t.face, t.i, t.j, res);
        const float d = block[std::size_t(t.block.y * width + t.block.x)];
        total += w;
        if (glsl::hemicubeOpen(d, maxDistance)) {
            open += w;
            bent += w * glm::dvec3(glsl::hemicubeTexelDirection(t.face, t.i, t.j, res));
        } else if (d < 0) {
            back += w;
        }
    }
    const double l = glm::length(bent);
    return {float(open / total), float(back / total),
            l > 0 ? glm::vec3(bent / l) : glm::vec3(0, 0, 1)};
}

} // namespace chiaro
