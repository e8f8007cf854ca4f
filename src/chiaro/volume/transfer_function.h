#pragma once
// Transfer functions for direct volume rendering: a value's albedo (linear RGB) and opacity,
// given as control points and interpolated linearly between them (the albedo, and the
// extinction σ = −ln(1 − α)/d that the opacity α per distance d stands for: interpolating σ
// keeps thin and thick regions consistent). Baked into a table the renderer samples
// (rgb albedo, a = σ per world unit). Presets for CT (Hounsfield units: bone; skin and bone;
// tissue boundaries) and MRI (values relative to the volume's 1st–99th percentiles).
//
// Two-dimensional: over value × gradient magnitude |∇v| (Levoy 1988; Kniss, Kindlmann &
// Hansen 2001, "Interactive volume rendering using multi-dimensional transfer functions"),
// which tells a boundary between materials (a large gradient) from the materials themselves,
// and a boundary's inside from the value it passes through (a skin's value is crossed inside
// every air–bone edge: with |∇v| the skin's own, soft edge can be kept and the others not).
// Either or both of:
//  - gradient opacity (VTK's and 3D Slicer's): the points' opacity times m(|∇v|), piecewise
//    linear over its points and constant beyond them;
//  - triangle widgets (Kniss et al.'s): over |∇v| in [gradient lo, gradient hi], the values
//    within ±(width/2)·|∇v|/gradient hi of `value` (a triangle with its apex at (value, 0)),
//    their opacity falling linearly from the centre line to its sides; added to the points'
//    extinction (the albedo σ-weighted).
// Gradients are in value units per unit of the volume's world (HU per mm for a CT). The table
// then has kGradientRows rows over |∇v| in [0, gradientMax()].
//
// JSON (`volume render --transfer TF.json`):
//   {"unit distance": 1.0,        // the world distance the opacities are per (mm for CT)
//    "relative": false,           // true: values (and gradients, per world unit) are
//                                 // fractions of the p1..p99 range
//    "points": [{"value": -1000, "color": [0, 0, 0], "opacity": 0},
//               {"value": 300, "color": [0.9, 0.85, 0.75], "opacity": 0.4}, ...],
//    "gradient opacity": [{"gradient": 0, "scale": 0}, {"gradient": 50, "scale": 1}],
//    "widgets": [{"value": -300, "width": 700, "gradient": [20, 400],
//                 "color": [0.9, 0.6, 0.5], "opacity": 0.3}]}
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

/// A point of the gradient opacity: the opacity's factor at gradient magnitude `gradient`.
struct GradientPoint {
    float gradient = 0; ///< |∇v|, value units per world unit
    float scale = 1;    ///< in [0, 1]
};

/// Kniss et al.'s triangle widget over (value, |∇v|).
struct TriangleWidget {
    float value = 0;       ///< the centre line (the apex at |∇v| = 0)
    float width = 1;       ///< the values spanned at |∇v| = gradientHi
    float gradientLo = 0;  ///< |∇v| below this: nothing
    float gradientHi = 1;  ///< |∇v| above this: nothing
    glm::vec3 color{1.0f}; ///< albedo
    float opacity = 0;     ///< on the centre line, per `unitDistance`, [0, 1)
};

/// The rows of a two-dimensional table, over |∇v| in [0, gradientMax()].
inline constexpr int kGradientRows = 64;

struct TransferFunction {
    std::string name;
    std::vector<TransferPoint> points;          ///< ascending values
    std::vector<GradientPoint> gradientOpacity; ///< ascending gradients; empty: no factor
    std::vector<TriangleWidget> widgets;
    float unitDistance = 1.0f; ///< world units the opacities are per
    bool relative = false;     ///< values in [0, 1] of the volume's p1..p99

    /// Throws ParameterError ("transfer"): fewer than two points, values not ascending or
    /// not finite, colours outside [0, 1], opacities outside [0, 1), a unit distance ≤ 0;
    /// gradient points not ascending, negative or with a scale outside [0, 1]; a widget of
    /// no width or whose gradient range is empty or negative.
    void validate() const;
    /// A relative function made absolute for `stats` (its p1..p99); an absolute one as is.
    TransferFunction resolved(const VolumeStats& stats) const;
    /// The table's value range: the points', widened to the widgets' widest extents.
    float lo() const;
    float hi() const;
    /// Whether opacity depends on |∇v| (gradient opacity or widgets).
    bool twoDimensional() const { return !gradientOpacity.empty() || !widgets.empty(); }
    /// The table's rows: kGradientRows when two-dimensional, else 1.
    int rows() const { return twoDimensional() ? kGradientRows : 1; }
    /// The gradient axis' end: the largest gradient the function names (its last gradient
    /// point, its widgets' gradient hi), value units per world unit; 0 when one-dimensional.
    float gradientMax() const;
    /// `entries` × rows() texels, row by row: value from lo() to hi() along a row, |∇v| from
    /// 0 to gradientMax() over the rows (texel centres at the ends): albedo, and extinction
    /// per world unit of a volume whose world unit is `worldPerUnit` units of
    /// `unitDistance`'s.
    std::vector<glm::vec4> table(int entries = 1024, float worldPerUnit = 1.0f) const;
    /// The running integrals of `table` over value, row by row, at its texels
    /// (pre-integration, dvrPreintegrated): rgb A(v) = ∫ σ a dv, a Σ(v) = ∫ σ dv from lo()
    /// (trapezoids). `rows` as table()'s.
    static std::vector<glm::vec4> integral(const std::vector<glm::vec4>& table, float lo, float hi,
                                           int rows = 1);
};

/// The presets' names: ct-bone, ct-skin, ct-boundaries (two-dimensional), mri.
std::vector<std::string> transferPresetNames();
/// A preset by name; UsageError listing the names otherwise.
TransferFunction transferPreset(std::string_view name);
/// A transfer function file (the JSON above); IoError naming the file and the problem.
TransferFunction readTransferFunction(const std::filesystem::path& path);

} // namespace chiaro
