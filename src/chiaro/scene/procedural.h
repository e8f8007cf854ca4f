#pragma once
// Meshes made from formulas: the analytic scenes of the AO tests, the ≥1M-triangle
// benchmark mesh and the demo scene. Each surface is a parametric grid whose UVs fill a
// given rectangle of the texture atlas, so generated meshes can be baked in texel mode.
#include "chiaro/scene/mesh.h"

#include <functional>
#include <glm/vec4.hpp>
#include <string_view>

namespace chiaro {

/// Rectangle of the UV atlas: (u0, v0, u1, v1).
using UvRect = glm::vec4;
inline constexpr UvRect kFullAtlas{0.0f, 0.0f, 1.0f, 1.0f};

/// A (nu × nv)-cell grid of the surface p(s, t), s and t in [0, 1]; the face normal is
/// along ∂p/∂s × ∂p/∂t. Normals are computed (smooth, welded by position).
Mesh makeParametric(int nu, int nv, const std::function<glm::vec3(float, float)>& p,
                    UvRect chart = kFullAtlas);

/// The parallelogram origin + s·edgeU + t·edgeV, facing edgeU × edgeV.
Mesh makeQuad(glm::vec3 origin, glm::vec3 edgeU, glm::vec3 edgeV, int cells = 1,
              UvRect chart = kFullAtlas);
/// A sphere, outward normals, `segments` around and segments/2 from pole to pole.
Mesh makeSphere(glm::vec3 centre, float radius, int segments = 64, UvRect chart = kFullAtlas);
/// An axis-aligned box made of six quads (normals outward), each face its own chart in
/// `chart` split 3 × 2.
Mesh makeBox(glm::vec3 lo, glm::vec3 hi, UvRect chart = kFullAtlas);
/// A torus lying in the xz plane around `centre`.
Mesh makeTorus(glm::vec3 centre, float majorRadius, float minorRadius, int segments = 96,
               UvRect chart = kFullAtlas);

/// Benchmark mesh: a bumpy (displaced) sphere of radius 1 resting on a 6 × 6 ground plane,
/// with about `triangles` triangles (2 · segments²/2 on the sphere).
Mesh makeBumpySphereOnPlane(std::size_t triangles);

/// The demo scene: a ground plane with a sphere, a torus, a box and a small sphere in the
/// box's corner, every part in its own atlas chart (so texel bakes have no overlaps).
/// About 1 unit = 1 metre; the scene spans 6 units.
Mesh makeDemoScene();

/// The deforming test mesh: a tube 3 long and 0.25 in radius on a floor, bent by `phase`
/// (0: lying flat, 1: a half-circle arch on its ends) on a floor of 0.125 m quads; 3.2k
/// vertices. Per frame, a new mesh with the same topology, as an animated mesh gives it.
Mesh makeDeformingBar(float phase);

/// The generated meshes the CLI accepts as `builtin:NAME`: "demo" (makeDemoScene),
/// "bumpy-sphere" (the 1M-triangle benchmark mesh) and "sphere-on-plane" (a unit sphere 5
/// cm above a 6 m floor, 1.8k vertices: small enough for the hemicube on llvmpipe) and
/// "deforming" (makeDeformingBar at phase 0.5). Throws
/// UsageError for another name.
Mesh builtinMesh(std::string_view name);
/// Whether a mesh argument names a built-in mesh ("builtin:..."); `name` gets the part
/// after the colon.
bool isBuiltinMesh(std::string_view argument, std::string_view* name = nullptr);

} // namespace chiaro
