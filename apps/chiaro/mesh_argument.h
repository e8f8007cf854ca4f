#pragma once
// The MESH argument of the commands that bake: a mesh file or a generated mesh.
#include "chiaro/core/log.h"
#include "chiaro/io/output_set.h"
#include "chiaro/scene/mesh_import.h"

#include <functional>
#include <string>

namespace chiaro::cli {

/// A MESH argument: a file (importMesh with `options`, its warnings logged, the files it read
/// made inputs of `outputs`) or a generated one (builtin:demo, builtin:bumpy-sphere, ...).
/// `check` (if given) may refuse the mesh (throw) before its triangle and vertex counts are
/// logged, so that a refusal is the only line a failure prints.
Mesh loadMeshArgument(const std::string& path, const ImportOptions& options, const Logger& log,
                      OutputSet& outputs, const std::function<void(const Mesh&)>& check = {});

} // namespace chiaro::cli
