#include "chiaro/env/environment.h"

#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/core/parallel.h"
#include "chiaro/env/cube_map.h"
#include "chiaro/io/image_io.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/trigonometric.hpp>

namespace chiaro::glsl {
#include "common/ibl.glsl"
#include "common/lighting.glsl"
} // namespace chiaro::glsl

namespace chiaro::env {

namespace fs = std::filesystem;

double equirectTexelSolidAngle(int y, int width, int height) {
    const double pi = 3.14159265358979323846;
    const double t0 = pi * double(y) / double(height), t1 = pi * double(y + 1) / double(height);
    return 2.0 * pi / double(width) * (std::cos(t0) - std::cos(t1));
}

std::uint64_t sanitizeEnvironment(Image& e, const std::string& what) {
    if (e.channels() < 3) throw Error(fmt::format("{}: an environment must be RGB", what));
    if (e.width() != 2 * e.height())
        throw Error(fmt::format("{}: an equirect environment must be 2:1 (got {}x{})", what,
                                e.width(), e.height()));
    if (e.width() < 8)
        throw Error(fmt::format("{}: {}x{} is too small for an environment (at least 8x4)", what,
                                e.width(), e.height()));
    std::uint64_t bad = 0;
    for (int y = 0; y < e.height(); ++y) {
        float* p = e.row(y);
        for (std::size_t i = 0; i < std::size_t(e.width()) * std::size_t(e.channels()); ++i)
            if (!(std::isfinite(p[i]) && p[i] >= 0)) {
                p[i] = 0;
                ++bad;
            }
    }
    return bad;
}

glm::vec3 equirectTexelDirection(int x, int y, int width, int height) {
    return glsl::equirectDirection(
        {(float(x) + 0.5f) / float(width), (float(y) + 0.5f) / float(height)});
}

glm::vec3 sampleEquirect(const Image& e, glm::vec3 d) {
    const glm::vec2 uv = glsl::equirectUv(glm::normalize(d));
    const int W = e.width(), H = e.height();
    const float fx = uv.x * float(W) - 0.5f, fy = uv.y * float(H) - 0.5f;
    const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
    const float ax = fx - float(x0), ay = fy - float(y0);
    auto at = [&](int x, int y) {
        x = ((x % W) + W) % W;
        y = std::clamp(y, 0, H - 1);
        return e.rgb(x, y);
    };
    return glm::mix(glm::mix(at(x0, y0), at(x0 + 1, y0), ax),
                    glm::mix(at(x0, y0 + 1), at(x0 + 1, y0 + 1), ax), ay);
}

Image downsampleEquirect(const Image& e, int maxWidth) {
    int k = 1;
    while (e.width() / k > maxWidth && (e.height() / k) % 2 == 0 && (e.width() / k) % 2 == 0)
        k *= 2;
    const int W = e.width() / k, H = e.height() / k;
    Image out(W, H, 3);
    parallelRows(H, [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < W; ++x) {
                glm::dvec3 sum(0);
                double weight = 0;
                for (int sy = y * k; sy < (y + 1) * k; ++sy) {
                    const double w = equirectTexelSolidAngle(sy, e.width(), e.height());
                    for (int sx = x * k; sx < (x + 1) * k; ++sx) {
                        sum += w * glm::dvec3(e.rgb(sx, sy));
                        weight += w;
                    }
                }
                out.setRgb(x, y, glm::vec3(sum / weight));
            }
    });
    return out;
}

Image rotateEquirect(const Image& e, float degrees) {
    Image out(e.width(), e.height(), 3);
    const float a = glm::radians(degrees), c = std::cos(a), s = std::sin(a);
    parallelRows(e.height(), [&](int y0, int y1) {
        for (int y = y0; y < y1; ++y)
            for (int x = 0; x < e.width(); ++x) {
                const glm::vec3 d = equirectTexelDirection(x, y, e.width(), e.height());
                // The texel that ends up in direction d came from d turned back by -degrees.
                const glm::vec3 src(c * d.x - s * d.z, d.y, s * d.x + c * d.z);
                out.setRgb(x, y, sampleEquirect(e, src));
            }
    });
    return out;
}

Image loadEnvironment(const fs::path& path, const EnvironmentOptions& options,
                      EnvironmentReport* report) {
    EnvironmentReport local;
    EnvironmentReport& r = report ? *report : local;
    const std::string name = path.string();
    if (options.nitsPerUnit && !(std::isfinite(*options.nitsPerUnit) && *options.nitsPerUnit > 0))
        throw UsageError("--environment-nits-per-unit must be > 0");
    ReadOptions ro;
    ro.maxPixels = options.maxPixels;
    ImageInfo info;
    Image file = readImage(path, ro, &info); // refuses missing files and huge headers
    r.fileWidth = file.width();
    r.fileHeight = file.height();
    const int W = file.width(), H = file.height();
    Image equirect;
    if (W == 2 * H) {
        r.layout = EnvironmentLayout::Equirect;
        equirect = std::move(file);
    } else if (3 * W == 4 * H && W % 4 == 0) {
        r.layout = EnvironmentLayout::HorizontalCross;
        {
            const CubeMap cube = crossToCube(file, false);
            equirect = cubeToEquirect(cube, 4 * cube.size(), 2 * cube.size());
        }
    } else if (4 * W == 3 * H && W % 3 == 0) {
        r.layout = EnvironmentLayout::VerticalCross;
        {
            const CubeMap cube = crossToCube(file, true);
            equirect = cubeToEquirect(cube, 4 * cube.size(), 2 * cube.size());
        }
    } else {
        throw IoError(name, fmt::format("{}x{} is neither a 2:1 equirect nor a 4:3 or 3:4 cube "
                                        "cross",
                                        W, H));
    }
    if (equirect.width() < 8)
        throw IoError(name,
                      fmt::format("{}x{} is too small for an environment (at least 8x4)", W, H));
    // Count before scaling, so that a huge but finite value times K is not reported.
    for (int y = 0; y < equirect.height(); ++y) {
        const float* p = equirect.row(y);
        for (std::size_t i = 0; i < std::size_t(equirect.width()) * 3; ++i) {
            if (!std::isfinite(p[i]))
                ++r.nonFinite;
            else if (p[i] < 0)
                ++r.negative;
        }
    }
    sanitizeEnvironment(equirect, name);
    if (options.nitsPerUnit) {
        if (!(std::isfinite(*options.nitsPerUnit) && *options.nitsPerUnit > 0))
            throw UsageError("--environment-nits-per-unit must be > 0");
        r.nitsPerUnit = *options.nitsPerUnit;
        r.nitsSource = "--environment-nits-per-unit";
    } else if (info.whiteLuminance) {
        r.nitsPerUnit = *info.whiteLuminance;
        r.nitsSource = "whiteLuminance";
    } else {
        r.nitsPerUnit = 179;
        r.nitsSource = "default";
    }
    const float k = float(r.nitsPerUnit);
    if (k != 1.0f)
        for (int y = 0; y < equirect.height(); ++y) {
            float* p = equirect.row(y);
            for (std::size_t i = 0; i < std::size_t(equirect.width()) * 3; ++i) {
                p[i] *= k;
                if (!std::isfinite(p[i])) { // a finite value times K past float's range
                    p[i] = 0;
                    ++r.nonFinite;
                }
            }
        }
    return equirect;
}

} // namespace chiaro::env
