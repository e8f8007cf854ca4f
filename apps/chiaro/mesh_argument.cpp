#include "mesh_argument.h"

#include "chiaro/scene/procedural.h"

namespace chiaro::cli {

Mesh loadMeshArgument(const std::string& path, const ImportOptions& options, const Logger& log,
                      OutputSet& outputs, const std::function<void(const Mesh&)>& check) {
    options.validate(); // before the mesh is read
    MeshReport report;
    std::string_view builtin;
    Mesh mesh =
        isBuiltinMesh(path, &builtin) ? builtinMesh(builtin) : importMesh(path, options, &report);
    for (const auto& w : report.warnings()) log.warn("{}: {}", path, w);
    outputs.addInputs(report.files);
    if (check) check(mesh);
    log.info("{}: {} triangles, {} vertices{}", path, mesh.triangleCount(), mesh.vertexCount(),
             report.normalsComputed ? " (normals computed)" : "");
    return mesh;
}

} // namespace chiaro::cli
