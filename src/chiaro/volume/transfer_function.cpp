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
    for (auto& p : t.points) p.value = p1 + p.value * (p99 - p1);
    return t;
}

std::vector<glm::vec4> TransferFunction::table(int entries, float worldPerUnit) const {
    validate();
    std::vector<glm::vec4> out(std::size_t(std::max(entries, 2)));
    const float lo = this->lo(), hi = this->hi();
    std::size_t k = 0;
    for (std::size_t i = 0; i < out.size(); ++i) {
        const float v = lo + (hi - lo) * float(i) / float(out.size() - 1);
        while (k + 2 < points.size() && v > points[k + 1].value) ++k;
        const TransferPoint &a = points[k], &b = points[k + 1];
        const float t = std::clamp((v - a.value) / (b.value - a.value), 0.0f, 1.0f);
        // σ per unit distance, then per world unit (a world unit is worldPerUnit of them).
        const float sa = glsl::dvrExtinction(a.opacity, unitDistance),
                    sb = glsl::dvrExtinction(b.opacity, unitDistance);
        out[i] = glm::vec4(glm::mix(a.color, b.color, t), (sa + t * (sb - sa)) * worldPerUnit);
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
                                                  float hi) {
    std::vector<glm::vec4> out(t.size(), glm::vec4(0.0f));
    const double dv = double(hi - lo) / double(t.size() - 1);
    glm::dvec4 sum(0.0);
    for (std::size_t i = 1; i < t.size(); ++i) {
        const glm::dvec4 a(glm::dvec3(t[i - 1]) * double(t[i - 1].w), t[i - 1].w);
        const glm::dvec4 b(glm::dvec3(t[i]) * double(t[i].w), t[i].w);
        sum += 0.5 * (a + b) * dv;
        out[i] = glm::vec4(sum);
    }
    return out;
}

std::vector<std::string> transferPresetNames() {
    return {"ct-bone", "ct-skin", "mri"};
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
