#include "chiaro/scene/gltf_import.h"

#include "chiaro/core/error.h"
#include "chiaro/core/input_file.h"
#include "chiaro/scene/gltf_document.h"
#include "chiaro/scene/gltf_validate.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>
#include <tiny_gltf.h>

namespace chiaro {

namespace {

glm::mat4 nodeMatrix(const tinygltf::Node& n) {
    if (n.matrix.size() == 16) {
        glm::mat4 m;
        for (int i = 0; i < 16; ++i) glm::value_ptr(m)[i] = float(n.matrix[std::size_t(i)]);
        return m; // column-major in both
    }
    glm::mat4 m(1.0f);
    if (n.translation.size() == 3)
        m = glm::translate(m, glm::vec3(float(n.translation[0]), float(n.translation[1]),
                                        float(n.translation[2])));
    if (n.rotation.size() == 4)
        m *= glm::mat4_cast(glm::quat(float(n.rotation[3]), float(n.rotation[0]),
                                      float(n.rotation[1]), float(n.rotation[2])));
    if (n.scale.size() == 3)
        m = glm::scale(m, glm::vec3(float(n.scale[0]), float(n.scale[1]), float(n.scale[2])));
    return m;
}

// Where the bytes of element `i` of accessor `a` start (validated: within its view).
const unsigned char* element(const tinygltf::Model& model, const tinygltf::Accessor& a,
                             std::size_t i) {
    const tinygltf::BufferView& v = model.bufferViews[std::size_t(a.bufferView)];
    const std::size_t size = gltfElementBytes(a.type, a.componentType);
    const std::size_t stride = v.byteStride ? v.byteStride : size;
    return model.buffers[std::size_t(v.buffer)].data.data() + v.byteOffset + a.byteOffset +
           i * stride;
}

// One component as a float, normalised integers scaled (the attribute types validateGltf
// lets through for the attributes read here: FLOAT, normalised UNSIGNED_BYTE and _SHORT).
float component(const unsigned char* p, int componentType, int c) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return float(p[c]) / 255.0f;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
        std::uint16_t u;
        std::memcpy(&u, p + c * 2, 2);
        return float(u) / 65535.0f;
    }
    default: {
        float f;
        std::memcpy(&f, p + c * 4, 4);
        return f;
    }
    }
}

std::uint32_t unsignedAt(const unsigned char* p, int componentType) {
    if (componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE) return p[0];
    if (componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
        std::uint16_t u;
        std::memcpy(&u, p, 2);
        return u;
    }
    std::uint32_t u;
    std::memcpy(&u, p, 4);
    return u;
}

// Reads validated accessor `index` as `components` floats per element, sparse
// substitution applied (an accessor without a bufferView starts as zeros).
std::vector<float> readFloats(const tinygltf::Model& model, int index, int components,
                              const std::string& source) {
    const tinygltf::Accessor& a = model.accessors[std::size_t(index)];
    std::vector<float> out(a.count * std::size_t(components), 0.0f);
    if (a.bufferView >= 0)
        for (std::size_t i = 0; i < a.count; ++i) {
            const unsigned char* p = element(model, a, i);
            for (int c = 0; c < components; ++c)
                out[i * std::size_t(components) + std::size_t(c)] =
                    component(p, a.componentType, c);
        }
    if (!a.sparse.isSparse) return out;
    const auto& s = a.sparse;
    const auto& iv = model.bufferViews[std::size_t(s.indices.bufferView)];
    const auto& vv = model.bufferViews[std::size_t(s.values.bufferView)];
    const unsigned char* indices = model.buffers[std::size_t(iv.buffer)].data.data() +
                                   iv.byteOffset + std::size_t(s.indices.byteOffset);
    const unsigned char* values = model.buffers[std::size_t(vv.buffer)].data.data() +
                                  vv.byteOffset + std::size_t(s.values.byteOffset);
    const std::size_t indexBytes = gltfComponentBytes(s.indices.componentType);
    const std::size_t valueBytes = gltfElementBytes(a.type, a.componentType);
    for (std::size_t k = 0; k < std::size_t(s.count); ++k) {
        const std::uint32_t target = unsignedAt(indices + k * indexBytes, s.indices.componentType);
        if (target >= a.count)
            throw IoError(source, fmt::format("accessors[{}].sparse: index {} past its {} elements",
                                              index, target, a.count));
        for (int c = 0; c < components; ++c)
            out[target * std::size_t(components) + std::size_t(c)] =
                component(values + k * valueBytes, a.componentType, c);
    }
    return out;
}

// Reads a validated index accessor; every index must name one of `vertices` vertices.
std::vector<std::uint32_t> readIndices(const tinygltf::Model& model, int index,
                                       std::size_t vertices, const std::string& where,
                                       const std::string& source) {
    const tinygltf::Accessor& a = model.accessors[std::size_t(index)];
    if (a.bufferView < 0 || a.sparse.isSparse)
        throw IoError(source, where + ": a sparse index accessor is not supported");
    std::vector<std::uint32_t> out(a.count);
    for (std::size_t i = 0; i < a.count; ++i) {
        out[i] = unsignedAt(element(model, a, i), a.componentType);
        if (out[i] >= vertices)
            throw IoError(source, fmt::format("{}: index {} names vertex {}, past the {} vertices",
                                              where, i, out[i], vertices));
    }
    return out;
}

// The scene's nodes in depth-first order with their world matrices, without recursion
// (validateGltf has checked that the graph is a forest no deeper than its limit).
std::vector<std::pair<int, glm::mat4>> sceneNodes(const tinygltf::Model& model) {
    std::vector<std::pair<int, glm::mat4>> out, stack;
    const int sceneIndex = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (std::size_t(sceneIndex) >= model.scenes.size()) return out;
    const auto& roots = model.scenes[std::size_t(sceneIndex)].nodes;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it) stack.emplace_back(*it, glm::mat4(1));
    while (!stack.empty()) {
        auto [index, parent] = stack.back();
        stack.pop_back();
        const tinygltf::Node& node = model.nodes[std::size_t(index)];
        const glm::mat4 world = parent * nodeMatrix(node);
        out.emplace_back(index, world);
        for (auto it = node.children.rbegin(); it != node.children.rend(); ++it)
            stack.emplace_back(*it, world);
    }
    return out;
}

// Triangles the scene will have, from the accessors' counts: checked against the limit
// before any vertex is read.
std::uint64_t sceneTriangles(const tinygltf::Model& model,
                             const std::vector<std::pair<int, glm::mat4>>& nodes) {
    std::uint64_t total = 0;
    for (const auto& [index, world] : nodes) {
        const int mesh = model.nodes[std::size_t(index)].mesh;
        if (mesh < 0) continue;
        for (const auto& prim : model.meshes[std::size_t(mesh)].primitives) {
            if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;
            const auto pos = prim.attributes.find("POSITION");
            if (pos == prim.attributes.end()) continue;
            const int counted = prim.indices >= 0 ? prim.indices : pos->second;
            total += model.accessors[std::size_t(counted)].count / 3;
        }
    }
    return total;
}

} // namespace

RenderScene loadGltfScene(const std::filesystem::path& path, const GltfOptions& options,
                          GltfReport* report) {
    const std::vector<unsigned char> bytes = readInputFile(path, options.maxFileBytes);
    const std::filesystem::path folder =
        path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
    RenderScene scene = loadGltfScene(bytes, folder, path.string(), options, report);
    if (report) {
        std::error_code ec;
        report->files.insert(report->files.begin(), std::filesystem::weakly_canonical(path, ec));
    }
    return scene;
}

RenderScene loadGltfScene(std::span<const unsigned char> bytes, const std::filesystem::path& folder,
                          const std::string& source, const GltfOptions& options,
                          GltfReport* reportOut) {
    const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
    std::vector<std::filesystem::path> files;
    const tinygltf::Model model = parseGltf(bytes, binary, folder, source, options, &files);
    validateGltf(model, source, options.maxNodeDepth);
    const auto nodes = sceneNodes(model);
    if (const std::uint64_t t = sceneTriangles(model, nodes); t > options.maxTriangles)
        throw IoError(source, fmt::format("{} triangles, more than the limit of {}", t,
                                          options.maxTriangles));
    GltfReport report;
    report.files = std::move(files);
    RenderScene scene;
    scene.name = source;
    int flatNormalPrimitives = 0;
    // glTF texture index → RenderScene::textures index (-1: missing or undecodable).
    std::vector<int> textureMap(model.textures.size(), -2);
    auto texture = [&](int gltfTexture) -> int {
        if (gltfTexture < 0 || std::size_t(gltfTexture) >= model.textures.size()) return -1;
        int& slot = textureMap[std::size_t(gltfTexture)];
        if (slot != -2) return slot;
        slot = -1;
        const int image = model.textures[std::size_t(gltfTexture)].source;
        if (image < 0) return slot;
        const tinygltf::Image& img = model.images[std::size_t(image)];
        const std::string name = img.uri.empty() ? img.name : img.uri;
        if (img.width <= 0 || img.height <= 0 || img.component != 4 || img.bits != 8 ||
            img.image.size() != std::size_t(img.width) * std::size_t(img.height) * 4) {
            report.warnings.push_back(
                fmt::format("texture '{}' is missing or cannot be decoded: its "
                            "factor is used alone (flat)",
                            name));
            return slot;
        }
        scene.textures.push_back({img.width, img.height, img.image, name});
        slot = int(scene.textures.size()) - 1;
        return slot;
    };

    for (const auto& [nodeIndex, world] : nodes) {
        const tinygltf::Node& node = model.nodes[std::size_t(nodeIndex)];
        if (node.mesh >= 0) {
            ++report.meshes;
            const auto& primitives = model.meshes[std::size_t(node.mesh)].primitives;
            for (std::size_t primIndex = 0; primIndex < primitives.size(); ++primIndex) {
                const auto& prim = primitives[primIndex];
                if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) {
                    report.warnings.push_back("a non-triangle primitive was skipped");
                    continue;
                }
                const auto pos = prim.attributes.find("POSITION");
                if (pos == prim.attributes.end()) continue;
                Mesh mesh;
                const std::vector<float> p = readFloats(model, pos->second, 3, source);
                for (std::size_t i = 0; i + 2 < p.size(); i += 3)
                    mesh.positions.emplace_back(p[i], p[i + 1], p[i + 2]);
                if (auto n = prim.attributes.find("NORMAL"); n != prim.attributes.end()) {
                    const std::vector<float> v = readFloats(model, n->second, 3, source);
                    for (std::size_t i = 0; i + 2 < v.size(); i += 3)
                        mesh.normals.emplace_back(v[i], v[i + 1], v[i + 2]);
                }
                if (auto t = prim.attributes.find("TEXCOORD_0"); t != prim.attributes.end()) {
                    const std::vector<float> v = readFloats(model, t->second, 2, source);
                    for (std::size_t i = 0; i + 1 < v.size(); i += 2)
                        mesh.uvs.emplace_back(v[i], 1.0f - v[i + 1]);
                }
                std::vector<std::uint32_t> idx;
                if (prim.indices >= 0)
                    idx = readIndices(
                        model, prim.indices, mesh.positions.size(),
                        fmt::format("meshes[{}].primitives[{}].indices", node.mesh, primIndex),
                        source);
                else
                    for (std::uint32_t i = 0; i < mesh.positions.size(); ++i) idx.push_back(i);
                for (std::size_t i = 0; i + 2 < idx.size(); i += 3)
                    mesh.triangles.emplace_back(idx[i], idx[i + 1], idx[i + 2]);
                MeshReport mr;
                try {
                    cleanMesh(mesh, mr, source);
                } catch (const IoError&) {
                    report.warnings.push_back("a primitive without valid triangles was skipped");
                    continue;
                }
                report.cleaning.inputTriangles += mr.inputTriangles;
                report.cleaning.nonFinite += mr.nonFinite;
                report.cleaning.degenerate += mr.degenerate;
                report.cleaning.badIndex += mr.badIndex;
                // Without NORMAL the glTF 2.0 specification asks for flat normals (crease 0):
                // smoothing across a model's hard edges (Sponza's steps and plinths) would
                // bend the shading hemisphere into the geometry.
                if (!mesh.hasNormals()) {
                    computeNormals(mesh, 0.0f);
                    ++flatNormalPrimitives;
                    report.cleaning.normalsComputed = true;
                }
                Material m;
                if (prim.material >= 0) {
                    const auto& gm = model.materials[std::size_t(prim.material)];
                    const auto& pbr = gm.pbrMetallicRoughness;
                    if (pbr.baseColorFactor.size() >= 3)
                        m.baseColor =
                            glm::vec3(float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]),
                                      float(pbr.baseColorFactor[2]));
                    m.metallic = float(pbr.metallicFactor);
                    m.roughness = float(pbr.roughnessFactor);
                    if (auto sp = gm.extensions.find("KHR_materials_specular");
                        sp != gm.extensions.end() && sp->second.Has("specularFactor"))
                        m.specular = float(sp->second.Get("specularFactor").GetNumberAsDouble());
                    // Transmission, IOR and volume (environment-only refraction; the
                    // transmission and thickness textures are not read).
                    auto number = [&](const char* ext, const char* key, float fallback) {
                        auto e = gm.extensions.find(ext);
                        if (e == gm.extensions.end() || !e->second.Has(key)) return fallback;
                        const double v = e->second.Get(key).GetNumberAsDouble();
                        return std::isfinite(v) ? float(v) : fallback;
                    };
                    m.transmission =
                        std::clamp(number("KHR_materials_transmission", "transmissionFactor", 0.0f),
                                   0.0f, 1.0f);
                    m.ior = std::clamp(number("KHR_materials_ior", "ior", 1.5f), 1.0f, 3.0f);
                    m.thick = number("KHR_materials_volume", "thicknessFactor", 0.0f) > 0.0f;
                    float strength = 1.0f;
                    if (auto e = gm.extensions.find("KHR_materials_emissive_strength");
                        e != gm.extensions.end() && e->second.Has("emissiveStrength"))
                        strength = float(e->second.Get("emissiveStrength").GetNumberAsDouble());
                    if (gm.emissiveFactor.size() >= 3) // read as luminance, cd/m²
                        m.emissive = strength * glm::vec3(float(gm.emissiveFactor[0]),
                                                          float(gm.emissiveFactor[1]),
                                                          float(gm.emissiveFactor[2]));
                    m.baseColorTexture = texture(pbr.baseColorTexture.index);
                    m.metallicRoughnessTexture = texture(pbr.metallicRoughnessTexture.index);
                    m.normalTexture = texture(gm.normalTexture.index);
                    m.normalScale = float(gm.normalTexture.scale);
                    m.emissiveTexture = texture(gm.emissiveTexture.index);
                    m.occlusionTexture = texture(gm.occlusionTexture.index);
                    m.occlusionStrength = float(gm.occlusionTexture.strength);
                }
                ++report.primitives;
                report.triangles += mesh.triangleCount();
                scene.objects.push_back({std::move(mesh), m, world});
            }
        }
        if (node.camera >= 0) {
            const auto& c = model.cameras[std::size_t(node.camera)];
            if (c.type == "perspective") {
                Camera cam;
                cam.eye = glm::vec3(world * glm::vec4(0, 0, 0, 1));
                cam.target = cam.eye + glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)));
                cam.up = glm::normalize(glm::vec3(world * glm::vec4(0, 1, 0, 0)));
                cam.fovYDegrees = float(c.perspective.yfov * 180.0 / 3.14159265358979);
                scene.cameras.push_back(cam); // every camera, for the viewer to choose
                if (!scene.camera) scene.camera = cam;
                report.camera = true;
            }
        }
        if (auto e = node.extensions.find("KHR_lights_punctual");
            e != node.extensions.end() && e->second.Has("light")) {
            const int li = e->second.Get("light").GetNumberAsInt();
            {
                const auto& gl = model.lights[std::size_t(li)];
                Light l;
                l.type = gl.type == "directional" ? Light::Type::Directional
                         : gl.type == "spot"      ? Light::Type::Spot
                                                  : Light::Type::Point;
                l.position = glm::vec3(world * glm::vec4(0, 0, 0, 1));
                l.direction = glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)));
                if (gl.color.size() >= 3)
                    l.colour =
                        glm::vec3(float(gl.color[0]), float(gl.color[1]), float(gl.color[2]));
                l.intensity = float(gl.intensity);
                l.range = float(gl.range);
                l.innerConeDegrees = float(gl.spot.innerConeAngle * 180.0 / 3.14159265358979);
                l.outerConeDegrees = float(gl.spot.outerConeAngle * 180.0 / 3.14159265358979);
                try { // a bad value in the file is the file's fault: an input error (exit 2)
                    l.validate(fmt::format("light '{}'", gl.name));
                } catch (const UsageError& e) {
                    throw IoError(source, e.what());
                }
                scene.lights.push_back(l);
                ++report.lights;
            }
        }
    }
    if (scene.objects.empty()) throw IoError(source, "the scene has no meshes with triangles");
    if (flatNormalPrimitives > 0)
        report.warnings.push_back(fmt::format(
            "{} primitive(s) without normals: flat normals computed", flatNormalPrimitives));
    if (reportOut) *reportOut = report;
    return scene;
}

} // namespace chiaro
