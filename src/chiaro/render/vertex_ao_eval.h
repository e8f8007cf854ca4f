#pragma once
// The evaluation harness of the object-space AO methods (`chiaro ao eval --vertex`): per
// vertex, each method's AO against the Embree ray-traced oracle at many rays (infinite max
// distance: the disks see the whole mesh), with RMSE, bias, the worst vertex and the time of
// each, and a sheet of the mesh drawn with each method's AO beside heat maps of its error.
// Methods: raytraced (at the bake's rays), disks (Bunnell, brute force), disks-hier (the
// tree), disks-tri (the tree with triangle leaves: the high-quality preset), disks-gpu (the
// brute force on the GPU), disks-gpu-hier (the tree walked on the GPU), hemicube (GPU gathering),
// prt (band 0 of a shadowed PRT bake: T0 / (pi Y0), equal to raytraced by construction, which the
// table shows).
#include "chiaro/ao/disks.h"
#include "chiaro/ao/hemicube.h"
#include "chiaro/core/image.h"
#include "chiaro/core/progress.h"
#include "chiaro/scene/camera.h"
#include "chiaro/scene/mesh.h"

#include <span>
#include <string>
#include <vector>

namespace chiaro::render {

/// The method names, in their order.
const std::vector<std::string>& vertexAoMethodNames();

struct VertexAoEvalParams {
    /// Default: all but the hemicube, which draws the mesh five times per vertex (15 ms a
    /// vertex of the 18.7k-triangle demo mesh on llvmpipe: minutes for 10k vertices).
    std::vector<std::string> methods = {"raytraced", "disks", "disks-hier", "prt"};
    int samples = 64;            ///< rays per vertex of raytraced and prt
    int referenceSamples = 1024; ///< of the oracle
    DiskAoParams disks;
    DiskHierarchyParams hierarchy;
    HemicubeParams hemicube;
    /// Throws UsageError for an unknown method (listing them), samples outside 1..65536.
    void validate() const;
};

struct VertexAoMethodResult {
    std::string name;
    std::vector<float> ao; ///< per vertex
    double seconds = 0;
    double rmse = 0, bias = 0, maxError = 0; ///< over the vertices in triangles
};

struct VertexAoEvaluation {
    std::vector<float> reference;
    double referenceSeconds = 0;
    std::size_t vertices = 0; ///< in triangles: those the metrics count
    std::vector<VertexAoMethodResult> methods;
};

/// Runs every method on `mesh` (with normals). The brute-force disks refuse more than
/// 200k vertices (O(n²)); drop them from the methods for larger meshes. disks-gpu and the
/// hemicube need a current GL context.
VertexAoEvaluation evaluateVertexAo(const Mesh& mesh, const VertexAoEvalParams& params,
                                    ProgressBar* progress = nullptr);

/// `values` (one per vertex, e.g. AO) drawn on the mesh from `camera` by the PRT pass (the
/// value as band 0), Gouraud-interpolated, 2×2 supersampled: RGBA with rgb = value ×
/// coverage, alpha = coverage. Needs a current GL context.
Image drawVertexValues(const Mesh& mesh, std::span<const float> values, const Camera& camera);

/// The AO picture of drawVertexValues on `background`: AO as display codes (sRGB), RGB.
Image vertexAoPicture(const Image& drawn, glm::vec3 background = glm::vec3(0.02f));

/// One row per method (the reference first): the mesh from `camera` with its AO, and below
/// it the heat map of |AO − reference| on 0..0.5, labelled; display-linear RGB. Draws on the
/// GPU (the PRT pass with the AO as band 0): needs a current GL context.
Image vertexAoSheet(const Mesh& mesh, const VertexAoEvaluation& evaluation, const Camera& camera);

/// Time per evaluation against vertex count (the scaling question: brute force
/// O(n²) against the tree), measured on evenly tessellated tori.
struct ScalingPoint {
    std::size_t vertices = 0;
    double seconds = 0;
};
struct ScalingSeries {
    std::string name;
    std::vector<ScalingPoint> points;
};
/// For each method (disks, disks-hier, disks-gpu, disks-gpu-hier, raytraced, prt; hemicube
/// too, slowly), one
/// evaluation per torus of `segments` (vertices ≈ segments² / 3), leaving a method out of the
/// larger tori once its next evaluation, predicted from the slope of its last two, would
/// take more than `budgetSeconds`. disks-gpu and hemicube need a GL context.
std::vector<ScalingSeries> measureScaling(const std::vector<std::string>& methods,
                                          const std::vector<int>& segments,
                                          const VertexAoEvalParams& params, double budgetSeconds,
                                          ProgressBar* progress = nullptr);
/// The series on log-log axes (seconds against vertices), with O(n) and O(n²) guides.
Image scalingPlot(const std::vector<ScalingSeries>& series, int width = 900, int height = 560);

} // namespace chiaro::render
