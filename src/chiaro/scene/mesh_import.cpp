#include "chiaro/scene/mesh_import.h"

#include "chiaro/core/error.h"
#include "chiaro/core/file_name.h"
#include "chiaro/core/input_file.h"
#include "chiaro/scene/gltf_import.h"
#include "chiaro/scene/ply_reader.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <cstdio>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <memory>

namespace chiaro {

namespace {

glm::mat4 toGlm(const aiMatrix4x4& m) {
    // assimp is row-major (a1..a4 is the first row); glm is column-major.
    return glm::mat4(m.a1, m.b1, m.c1, m.d1, m.a2, m.b2, m.c2, m.d2, m.a3, m.b3, m.c3, m.d3, m.a4,
                     m.b4, m.c4, m.d4);
}

void appendNode(const aiScene& scene, const aiNode& node, const glm::mat4& parent, Mesh& out,
                bool& allHaveUvs, bool& allHaveNormals, std::size_t maxTriangles,
                const std::string& source) {
    const glm::mat4 world = parent * toGlm(node.mTransformation);
    const glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(world)));
    for (unsigned i = 0; i < node.mNumMeshes; ++i) {
        const aiMesh& m = *scene.mMeshes[node.mMeshes[i]];
        if (!(m.mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
        if (out.triangles.size() + m.mNumFaces > maxTriangles)
            throw IoError(source, fmt::format("more than {} triangles (the limit)", maxTriangles));
        const auto base = std::uint32_t(out.positions.size());
        const bool uvs = m.HasTextureCoords(0), normals = m.HasNormals();
        allHaveUvs = allHaveUvs && uvs;
        allHaveNormals = allHaveNormals && normals;
        for (unsigned v = 0; v < m.mNumVertices; ++v) {
            const aiVector3D p = m.mVertices[v];
            out.positions.push_back(glm::vec3(world * glm::vec4(p.x, p.y, p.z, 1.0f)));
            if (normals) {
                const aiVector3D n = m.mNormals[v];
                const glm::vec3 wn = normalMatrix * glm::vec3(n.x, n.y, n.z);
                const float l = glm::length(wn);
                out.normals.push_back(l > 0.0f ? wn / l : glm::vec3(0.0f));
            } else {
                out.normals.push_back(glm::vec3(0.0f));
            }
            out.uvs.push_back(uvs ? glm::vec2(m.mTextureCoords[0][v].x, m.mTextureCoords[0][v].y)
                                  : glm::vec2(0.0f));
        }
        for (unsigned f = 0; f < m.mNumFaces; ++f) {
            const aiFace& face = m.mFaces[f];
            if (face.mNumIndices != 3) continue; // points and lines of a mixed mesh
            out.triangles.emplace_back(base + face.mIndices[0], base + face.mIndices[1],
                                       base + face.mIndices[2]);
        }
    }
    for (unsigned c = 0; c < node.mNumChildren; ++c)
        appendNode(scene, *node.mChildren[c], world, out, allHaveUvs, allHaveNormals, maxTriangles,
                   source);
}

// assimp triangulates a polygon in time quadratic in its corners: an OBJ face of a million
// vertices ran for minutes. Real faces have a handful, so a face of more than kMaxObjFace is
// refused before assimp sees the file (one pass over its lines, no allocation).
constexpr std::size_t kMaxObjFace = 10000;

void checkObjFaces(const std::filesystem::path& path) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!f) return; // assimp reports it
    std::size_t line = 1, corners = 0;
    bool face = false, atStart = true, inToken = false;
    for (int c; (c = std::getc(f.get())) != EOF;) {
        if (c == '\n') {
            ++line;
            face = false;
            atStart = true;
            inToken = false;
            continue;
        }
        if (atStart) {
            atStart = false;
            face = c == 'f';
            corners = 0;
            inToken = true; // the 'f' itself
            continue;
        }
        if (!face) continue;
        const bool space = c == ' ' || c == '\t' || c == '\r';
        if (!space && !inToken && ++corners > kMaxObjFace)
            throw IoError(path.string(), fmt::format("line {}: a face of more than {} vertices",
                                                     line, kMaxObjFace));
        inToken = !space;
    }
}

// What every importer but glTF's does last (glTF cleans per primitive and gives flat
// normals itself): drop the file's normals when asked, clean, and compute the missing ones.
void finishImport(Mesh& mesh, MeshReport& report, const ImportOptions& options,
                  const std::string& source) {
    if (options.recomputeNormals) mesh.normals.clear();
    cleanMesh(mesh, report, source);
    if (!mesh.hasNormals()) {
        computeNormals(mesh, options.creaseDegrees);
        report.normalsComputed = true;
    }
}

// glTF goes through the one glTF importer the renderer uses (gltf_import.h), so a file
// without NORMAL gets the flat normals the specification asks for here too.
Mesh importGltfMesh(const std::filesystem::path& path, const ImportOptions& options,
                    MeshReport& report) {
    GltfReport g;
    GltfOptions go;
    go.maxTriangles = options.maxTriangles;
    go.allowExternalFiles = options.allowExternalFiles;
    const RenderScene scene = loadGltfScene(path, go, &g);
    Mesh mesh = scene.worldMesh();
    report = g.cleaning;
    report.notes = g.warnings;
    report.files = g.files;
    if (options.recomputeNormals) {
        mesh.normals.clear();
        computeNormals(mesh, options.creaseDegrees);
        report.normalsComputed = true;
    }
    return mesh;
}

} // namespace

void ImportOptions::validate() const {
    if (!(creaseDegrees >= 0.0f && creaseDegrees <= 180.0f))
        throw ParameterError("crease",
                             fmt::format("must be within 0..180 degrees (got {})", creaseDegrees));
}

Mesh importMesh(const std::filesystem::path& path, const ImportOptions& options,
                MeshReport* reportOut) {
    options.validate();
    const std::string source = path.string();
    checkInputFile(path);
    const std::string ext = lowerExtension(source);
    if (ext == ".gltf" || ext == ".glb") {
        MeshReport report;
        Mesh mesh = importGltfMesh(path, options, report);
        if (reportOut) *reportOut = report;
        return mesh;
    }
    if (ext == ".ply") { // our own strict reader: assimp's crashes and hangs on bad files
        PlyReport pr;
        Mesh mesh = readPly(path, options.maxTriangles, &pr);
        MeshReport report;
        if (pr.smallFaces)
            report.notes.push_back(
                fmt::format("dropped {} face(s) of fewer than 3 vertices", pr.smallFaces));
        finishImport(mesh, report, options, source);
        report.files = {path};
        if (reportOut) *reportOut = report;
        return mesh;
    }

    if (ext == ".obj") checkObjFaces(path);
    Assimp::Importer importer;
    // Keep what we need and nothing else; points and lines are sorted out and dropped.
    importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                                aiPrimitiveType_POINT | aiPrimitiveType_LINE);
    const unsigned flags =
        aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType;
    const aiScene* scene = importer.ReadFile(source, flags);
    if (!scene || !scene->mRootNode || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
        const std::string why = importer.GetErrorString();
        // SortByPType removed every mesh: the file had only points or lines.
        if (why.find("No meshes remaining") != std::string::npos)
            throw IoError(source, "the mesh has no triangles (only points or lines)");
        throw IoError(source, fmt::format("cannot read mesh: {}", why));
    }

    Mesh mesh;
    bool allHaveUvs = true, allHaveNormals = true;
    appendNode(*scene, *scene->mRootNode, glm::mat4(1.0f), mesh, allHaveUvs, allHaveNormals,
               options.maxTriangles, source);
    if (!allHaveUvs) mesh.uvs.clear();
    if (!allHaveNormals) mesh.normals.clear();

    MeshReport report;
    finishImport(mesh, report, options, source);
    report.files = {path}; // OBJ's .mtl is not read: materials are not used
    if (reportOut) *reportOut = report;
    return mesh;
}

} // namespace chiaro
