#include "chiaro/volume/transfer_function.h"

#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/core/input_file.h"
#include "chiaro/volume/json_problem.h"
#include "chiaro/volume/volume_scene.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace chiaro {

namespace glsl {
#include "common/dvr.glsl"
} // namespace glsl

void TransferFunction::validate() const {
    if (points.size() < 2)
        throw ParameterError(
            "transfer", fmt::format("needs two control points or more (got {})", points.size()));
    if (!(unitDistance > 0 && std::isfinite(unitDistance)))
        throw ParameterError("transfer", "unit distance must be positive");
    for (std::size_t i = 0; i < points.size(); ++i) {
        const TransferPoint& p = points[i];
        if (!std::isfinite(p.value))
            throw ParameterError("transfer", fmt::format("point {}: value is not finite", i));
        if (i > 0 && !(p.value > points[i - 1].value))
            throw ParameterError("transfer",
                                 fmt::format("point {}: values must ascend ({} after {})", i,
                                             p.value, points[i - 1].value));
        for (int c = 0; c < 3; ++c)
            if (!(p.color[c] >= 0 && p.color[c] <= 1))
                throw ParameterError("transfer",
                                     fmt::format("point {}: colour must lie in [0, 1]", i));
        if (!(p.opacity >= 0 && p.opacity < 1))
            throw ParameterError(
                "transfer",
                fmt::format("point {}: opacity must lie in [0, 1) (got {})", i, p.opacity));
    }
    for (std::size_t i = 0; i < gradientOpacity.size(); ++i) {
        const GradientPoint& g = gradientOpacity[i];
        if (!(g.gradient >= 0 && std::isfinite(g.gradient)))
            throw ParameterError("transfer", fmt::format("gradient point {}: gradient must be "
                                                         "a number ≥ 0",
                                                         i));
        if (i > 0 && !(g.gradient > gradientOpacity[i - 1].gradient))
            throw ParameterError("transfer",
                                 fmt::format("gradient point {}: gradients must ascend", i));
        if (!(g.scale >= 0 && g.scale <= 1))
            throw ParameterError("transfer",
                                 fmt::format("gradient point {}: scale must lie in [0, 1]", i));
    }
    if (twoDimensional() && !(gradientMax() > 0))
        throw ParameterError("transfer", "a gradient opacity needs a point at a gradient above 0");
    for (std::size_t i = 0; i < widgets.size(); ++i) {
        const TriangleWidget& w = widgets[i];
        if (!std::isfinite(w.value) || !(w.width > 0 && std::isfinite(w.width)))
            throw ParameterError("transfer", fmt::format("widget {}: needs a finite value and a "
                                                         "positive width",
                                                         i));
        if (!(w.gradientLo >= 0 && w.gradientHi > w.gradientLo && std::isfinite(w.gradientHi)))
            throw ParameterError("transfer", fmt::format("widget {}: its gradient range must "
                                                         "satisfy 0 ≤ lo < hi",
                                                         i));
        for (int c = 0; c < 3; ++c)
            if (!(w.color[c] >= 0 && w.color[c] <= 1))
                throw ParameterError("transfer",
                                     fmt::format("widget {}: colour must lie in [0, 1]", i));
        if (!(w.opacity >= 0 && w.opacity < 1))
            throw ParameterError("transfer",
                                 fmt::format("widget {}: opacity must lie in [0, 1)", i));
    }
}

float TransferFunction::lo() const {
    float v = points.front().value;
    for (const auto& w : widgets) v = std::min(v, w.value - 0.5f * w.width);
    return v;
}

float TransferFunction::hi() const {
    float v = points.back().value;
    for (const auto& w : widgets) v = std::max(v, w.value + 0.5f * w.width);
    return v;
}

float TransferFunction::gradientMax() const {
    float g = gradientOpacity.empty() ? 0.0f : gradientOpacity.back().gradient;
    for (const auto& w : widgets) g = std::max(g, w.gradientHi);
    return g;
}

TransferFunction TransferFunction::resolved(const VolumeStats& stats) const {
    if (!relative) return *this;
    float p1 = stats.min, p99 = stats.max;
    for (const auto& q : stats.percentiles) {
        if (q.p == 1.0) p1 = q.value;
        if (q.p == 99.0) p99 = q.value;
    }
    if (!(p99 > p1)) p99 = p1 + 1;
    TransferFunction t = *this;
    t.relative = false;
    const float span = p99 - p1;
    for (auto& p : t.points) p.value = p1 + p.value * span;
    for (auto& g : t.gradientOpacity) g.gradient *= span;
    for (auto& w : t.widgets) {
        w.value = p1 + w.value * span;
        w.width *= span;
        w.gradientLo *= span;
        w.gradientHi *= span;
    }
    return t;
}

namespace {

/// The piecewise-linear factor of the gradient opacity at |∇v| = g (1 without points).
float gradientFactor(const std::vector<GradientPoint>& points, float g) {
    if (points.empty()) return 1.0f;
    if (g <= points.front().gradient) return points.front().scale;
    for (std::size_t i = 1; i < points.size(); ++i)
        if (g <= points[i].gradient) {
            const GradientPoint &a = points[i - 1], &b = points[i];
            return a.scale + (b.scale - a.scale) * (g - a.gradient) / (b.gradient - a.gradient);
        }
    return points.back().scale;
}

/// A triangle widget's opacity at (v, g): the tent across its width at g, zero outside its
/// gradient range.
float widgetOpacity(const TriangleWidget& w, float v, float g) {
    if (g < w.gradientLo || g > w.gradientHi) return 0.0f;
    const float half = 0.5f * w.width * g / w.gradientHi;
    if (half <= 0.0f) return 0.0f;
    return w.opacity * std::max(0.0f, 1.0f - std::abs(v - w.value) / half);
}

} // namespace

std::vector<glm::vec4> TransferFunction::table(int entries, float worldPerUnit) const {
    validate();
    const std::size_t n = std::size_t(std::max(entries, 2));
    const int rows = this->rows();
    std::vector<glm::vec4> out(n * std::size_t(rows));
    const float lo = this->lo(), hi = this->hi(), gMax = gradientMax();
    for (int r = 0; r < rows; ++r) {
        const float g = rows > 1 ? gMax * float(r) / float(rows - 1) : 0.0f;
        const float factor = gradientFactor(gradientOpacity, g);
        std::size_t k = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const float v = lo + (hi - lo) * float(i) / float(n - 1);
            while (k + 2 < points.size() && v > points[k + 1].value) ++k;
            const TransferPoint &a = points[k], &b = points[k + 1];
            const float t = std::clamp((v - a.value) / (b.value - a.value), 0.0f, 1.0f);
            // σ per unit distance, interpolated; the gradient's factor scales the opacity it
            // stands for (as VTK's gradient opacity scales the scalar opacity).
            const float sa = glsl::dvrExtinction(a.opacity, unitDistance),
                        sb = glsl::dvrExtinction(b.opacity, unitDistance);
            float sigma = sa + t * (sb - sa);
            if (factor != 1.0f)
                sigma = glsl::dvrExtinction(factor * glsl::dvrStepOpacity(sigma, unitDistance),
                                            unitDistance);
            const glm::vec3 base = glm::mix(a.color, b.color, t);
            glm::vec3 weighted = base * sigma;
            for (const TriangleWidget& w : widgets) {
                const float alpha = widgetOpacity(w, v, g);
                if (alpha <= 0.0f) continue;
                const float sw = glsl::dvrExtinction(alpha, unitDistance);
                sigma += sw;
                weighted += w.color * sw;
            }
            // Per world unit (a world unit is worldPerUnit of them).
            out[std::size_t(r) * n + i] =
                glm::vec4(sigma > 0.0f ? weighted / sigma : base, sigma * worldPerUnit);
        }
    }
    return out;
}

void VolumeRenderSettings::validate() const {
    if (!(step >= 0 && std::isfinite(step)))
        throw ParameterError("step",
                             fmt::format("must be positive, or 0 for automatic (got {})", step));
    if (!(terminate >= 0 && terminate < 1))
        throw ParameterError("terminate", fmt::format("must lie in [0, 1) (got {})", terminate));
    if (maxSteps < 1 || maxSteps > 1 << 20)
        throw ParameterError("max steps", fmt::format("must lie in 1..1048576 (got {})", maxSteps));
    if (!(surfaceGradient >= 0 && std::isfinite(surfaceGradient)))
        throw ParameterError("surface gradient", "must be positive, or 0 for automatic");
    if (transferEntries < 2 || transferEntries > 65536)
        throw ParameterError("transfer entries", "must lie in 2..65536");
    if (!(aoRadius >= 0 && std::isfinite(aoRadius)))
        throw ParameterError("ao radius", "must be positive, or 0 for automatic");
    if (lightResolution < 2 || lightResolution > 512)
        throw ParameterError("light resolution", "must lie in 2..512");
    if (brickSize < 0 || brickSize > 256)
        throw ParameterError("brick size", "must lie in 0..256 (0: no empty-space skipping)");
}

std::vector<glm::vec4> TransferFunction::integral(const std::vector<glm::vec4>& t, float lo,
                                                  float hi, int rows) {
    std::vector<glm::vec4> out(t.size(), glm::vec4(0.0f));
    const std::size_t n = t.size() / std::size_t(std::max(rows, 1));
    const double dv = double(hi - lo) / double(n - 1);
    for (std::size_t r = 0; r < std::size_t(std::max(rows, 1)); ++r) {
        const glm::vec4* row = t.data() + r * n;
        glm::dvec4 sum(0.0);
        for (std::size_t i = 1; i < n; ++i) {
            const glm::dvec4 a(glm::dvec3(row[i - 1]) * double(row[i - 1].w), row[i - 1].w);
            const glm::dvec4 b(glm::dvec3(row[i]) * double(row[i].w), row[i].w);
            sum += 0.5 * (a + b) * dv;
            out[r * n + i] = glm::vec4(sum);
        }
    }
    return out;
}

std::vector<std::string> transferPresetNames() {
    return {"ct-bone", "ct-skin", "ct-boundaries", "mri"};
}

TransferFunction transferPreset(std::string_view name) {
    TransferFunction t;
    t.name = std::string(name);
    t.unitDistance = 1.0f; // mm
    const glm::vec3 bone(0.92f, 0.86f, 0.74f), skin(0.85f, 0.55f, 0.45f), flesh(0.8f, 0.3f, 0.25f);
    if (name == "ct-bone") {
        t.points = {{-1024, bone, 0.0f},
                    {150, bone, 0.0f},
                    {350, bone, 0.25f},
                    {1000, bone, 0.6f},
                    {3071, glm::vec3(1.0f), 0.8f}};
    } else if (name == "ct-skin") {
        // Skin as a thin translucent shell (fat and air transparent), muscle faint, bone.
        t.points = {{-1024, skin, 0.0f},          {-600, skin, 0.0f}, {-400, skin, 0.08f},
                    {-200, skin, 0.0f},           {20, flesh, 0.0f},  {60, flesh, 0.004f},
                    {150, flesh, 0.0f},           {300, bone, 0.2f},  {1000, bone, 0.6f},
                    {3071, glm::vec3(1.0f), 0.8f}};
    } else if (name == "ct-boundaries") {
        // Two-dimensional: the air–skin boundary as a glassy shell (a triangle widget over
        // the values it passes through, −900 … 0 HU, where |∇v| is that of an edge: from 60
        // HU/mm, the phantom's and a CT's skin edge 200–500), and bone by its surfaces (its
        // opacity 0.1 inside, where |∇v| is small, full from 150 HU/mm).
        t.points = {{-1024, bone, 0.0f},
                    {150, bone, 0.0f},
                    {350, bone, 0.25f},
                    {1000, bone, 0.6f},
                    {3071, glm::vec3(1.0f), 0.8f}};
        t.gradientOpacity = {{0.0f, 0.1f}, {150.0f, 1.0f}};
        t.widgets = {{.value = -450,
                      .width = 900,
                      .gradientLo = 60,
                      .gradientHi = 500,
                      .color = glm::vec3(0.55f, 0.75f, 0.95f),
                      .opacity = 0.35f}};
    } else if (name == "mri") {
        t.relative = true;
        t.points = {{0.0f, glm::vec3(0.0f), 0.0f},
                    {0.2f, glm::vec3(0.6f), 0.0f},
                    {0.45f, glm::vec3(0.75f), 0.02f},
                    {0.75f, glm::vec3(0.9f), 0.08f},
                    {1.0f, glm::vec3(1.0f), 0.2f}};
    } else {
        std::string names;
        for (const auto& n : transferPresetNames()) names += (names.empty() ? "" : ", ") + n;
        throw UsageError(fmt::format("transfer preset \"{}\" is unknown ({})", name, names));
    }
    return t;
}

TransferFunction readTransferFunction(const std::filesystem::path& path) {
    const std::string name = path.string();
    const auto bytes = readInputFile(path, 16 << 20);
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(bytes.begin(), bytes.end());
    } catch (const nlohmann::json::exception& e) {
        throw IoError(name, "is not JSON: " + jsonProblem(e));
    }
    TransferFunction t;
    t.name = path.stem().string();
    try {
        if (!j.is_object() || !j.contains("points") || !j["points"].is_array())
            throw IoError(name, "needs \"points\": an array of {value, color, opacity}");
        if (j.contains("unit distance")) t.unitDistance = j["unit distance"].get<float>();
        if (j.contains("relative")) t.relative = j["relative"].get<bool>();
        for (const auto& p : j["points"]) {
            TransferPoint q;
            q.value = p.at("value").get<float>();
            const auto c = p.at("color");
            if (!c.is_array() || c.size() != 3)
                throw IoError(name, "a point's \"color\" must be three numbers");
            q.color = {c[0].get<float>(), c[1].get<float>(), c[2].get<float>()};
            q.opacity = p.at("opacity").get<float>();
            t.points.push_back(q);
        }
        if (j.contains("gradient opacity")) {
            if (!j["gradient opacity"].is_array())
                throw IoError(name, "\"gradient opacity\" must be an array of {gradient, scale}");
            for (const auto& g : j["gradient opacity"])
                t.gradientOpacity.push_back(
                    {g.at("gradient").get<float>(), g.at("scale").get<float>()});
        }
        if (j.contains("widgets")) {
            if (!j["widgets"].is_array())
                throw IoError(name, "\"widgets\" must be an array of {value, width, gradient, "
                                    "color, opacity}");
            for (const auto& w : j["widgets"]) {
                TriangleWidget q;
                q.value = w.at("value").get<float>();
                q.width = w.at("width").get<float>();
                const auto g = w.at("gradient");
                if (!g.is_array() || g.size() != 2)
                    throw IoError(name, "a widget's \"gradient\" must be [lo, hi]");
                q.gradientLo = g[0].get<float>();
                q.gradientHi = g[1].get<float>();
                const auto c = w.at("color");
                if (!c.is_array() || c.size() != 3)
                    throw IoError(name, "a widget's \"color\" must be three numbers");
                q.color = {c[0].get<float>(), c[1].get<float>(), c[2].get<float>()};
                q.opacity = w.at("opacity").get<float>();
                t.widgets.push_back(q);
            }
        }
    } catch (const nlohmann::json::exception& e) {
        throw IoError(name, jsonProblem(e));
    }
    try {
        t.validate();
    } catch (const ParameterError& e) {
        throw IoError(name, e.problem());
    }
    return t;
}

} // namespace chiaro
