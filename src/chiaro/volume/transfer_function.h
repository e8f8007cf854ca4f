#pragma once
// Transfer functions for direct volume rendering: a value's albedo (linear RGB) and opacity,
// given as control points and interpolated linearly between them (the albedo, and the
// extinction σ = −ln(1 − α)/d that the opacity α per distance d stands for: interpolating σ
// keeps thin and thick regions consistent). Baked into a table the renderer samples
// (rgb albedo, a = σ per world unit). Presets for CT (Hounsfield units: bone; skin and bone)
// and MRI (values relative to the volume's 1st–99th percentiles).
//
// JSON (`volume render --transfer TF.json`):
//   {"unit distance": 1.0,        // the world distance the opacities are per (mm for CT)
//    "relative": false,           // true: values are fractions of the p1..p99 range
//    "points": [{"value": -1000, "color": [0, 0, 0], "opacity": 0},
//               {"value": 300, "color": [0.9, 0.85, 0.75], "opacity": 0.4}, ...]}
#include "chiaro/volume/volume.h"

#include <filesystem>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace chiaro {

struct TransferPoint {
    float value = 0;
    glm::vec3 color{1.0f}; ///< albedo, linear RGB in [0, 1]
    float opacity = 0;     ///< absorbed per `unitDistance`, [0, 1)
};

struct TransferFunction {
    std::string name;
    std::vector<TransferPoint> points; ///< ascending values
    float unitDistance = 1.0f;         ///< world units the opacities are per
    bool relative = false;             ///< values in [0, 1] of the volume's p1..p99

    /// Throws ParameterError ("transfer"): fewer than two points, values not ascending or
    /// not finite, colours outside [0, 1], opacities outside [0, 1), a unit distance ≤ 0.
    void validate() const;
    /// A relative function made absolute for `stats` (its p1..p99); an absolute one as is.
    TransferFunction resolved(const VolumeStats& stats) const;
    float lo() const { return points.front().value; }
    float hi() const { return points.back().value; }
    /// `entries` texels from lo() to hi() (texel centres at the ends): albedo, extinction per
    /// world unit of a volume whose world unit is `worldPerUnit` units of `unitDistance`'s.
    std::vector<glm::vec4> table(int entries = 1024, float worldPerUnit = 1.0f) const;
    /// The running integrals of `table` over value, at its texels (pre-integration,
    /// dvrPreintegrated): rgb A(v) = ∫ σ a dv, a Σ(v) = ∫ σ dv from lo() (trapezoids).
    static std::vector<glm::vec4> integral(const std::vector<glm::vec4>& table, float lo, float hi);
};

/// The presets' names: ct-bone, ct-skin, mri.
std::vector<std::string> transferPresetNames();
/// A preset by name; UsageError listing the names otherwise.
TransferFunction transferPreset(std::string_view name);
/// A transfer function file (the JSON above); IoError naming the file and the problem.
TransferFunction readTransferFunction(const std::filesystem::path& path);

} // namespace chiaro
