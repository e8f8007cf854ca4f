#include "chiaro/scene/gltf_import.h"

#include "chiaro/core/error.h"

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

// Reads accessor `index` as `components` floats per element (normalised integers scaled).
std::vector<float> readFloats(const tinygltf::Model& model, int index, int components,
                              const std::string& source) {
    if (index < 0 || std::size_t(index) >= model.accessors.size())
        throw IoError(source, "accessor index out of range");
    const tinygltf::Accessor& a = model.accessors[std::size_t(index)];
    if (a.bufferView < 0)
        return std::vector<float>(a.count * std::size_t(components), 0.0f); // sparse-only: zeros
    const tinygltf::BufferView& v = model.bufferViews[std::size_t(a.bufferView)];
    const tinygltf::Buffer& b = model.buffers[std::size_t(v.buffer)];
    const int comps = tinygltf::GetNumComponentsInType(std::uint32_t(a.type));
    const int size = tinygltf::GetComponentSizeInBytes(std::uint32_t(a.componentType));
    if (comps < components || size <= 0) throw IoError(source, "unexpected accessor type");
    const std::size_t stride = v.byteStride ? v.byteStride : std::size_t(comps * size);
    const std::size_t start = v.byteOffset + a.byteOffset;
    if (a.count > 0 && start + (a.count - 1) * stride + std::size_t(comps * size) > b.data.size())
        throw IoError(source, "accessor runs past its buffer");
    std::vector<float> out(a.count * std::size_t(components));
    for (std::size_t i = 0; i < a.count; ++i) {
        const unsigned char* p = b.data.data() + start + i * stride;
        for (int c = 0; c < components; ++c) {
            float f = 0;
            switch (a.componentType) {
            case TINYGLTF_COMPONENT_TYPE_FLOAT:
                std::memcpy(&f, p + c * 4, 4);
                break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                f = float(p[c]) / 255.0f;
                break;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                std::uint16_t u;
                std::memcpy(&u, p + c * 2, 2);
                f = float(u) / 65535.0f;
                break;
            }
            default:
                throw IoError(source, "unsupported accessor component type");
            }
            out[i * std::size_t(components) + std::size_t(c)] = f;
        }
    }
    return out;
}

std::vector<std::uint32_t> readIndices(const tinygltf::Model& model, int index,
                                       const std::string& source) {
    const tinygltf::Accessor& a = model.accessors.at(std::size_t(index));
    const tinygltf::BufferView& v = model.bufferViews.at(std::size_t(a.bufferView));
    const tinygltf::Buffer& b = model.buffers.at(std::size_t(v.buffer));
    const int size = tinygltf::GetComponentSizeInBytes(std::uint32_t(a.componentType));
    const std::size_t stride = v.byteStride ? v.byteStride : std::size_t(size);
    const std::size_t start = v.byteOffset + a.byteOffset;
    if (a.count > 0 && start + (a.count - 1) * stride + std::size_t(size) > b.data.size())
        throw IoError(source, "index accessor runs past its buffer");
    std::vector<std::uint32_t> out(a.count);
    for (std::size_t i = 0; i < a.count; ++i) {
        const unsigned char* p = b.data.data() + start + i * stride;
        if (size == 1)
            out[i] = p[0];
        else if (size == 2) {
            std::uint16_t u;
            std::memcpy(&u, p, 2);
            out[i] = u;
        } else
            std::memcpy(&out[i], p, 4);
    }
    return out;
}

} // namespace

RenderScene loadGltfScene(const std::filesystem::path& path, GltfReport* reportOut) {
    const std::string source = path.string();
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) throw IoError(source, "no such file");
    if (std::filesystem::is_directory(path, ec)) throw IoError(source, "is a folder");
    if (std::filesystem::file_size(path, ec) == 0) throw IoError(source, "empty file");
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    const bool binary = path.extension() == ".glb" || path.extension() == ".GLB";
    const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, source)
                           : loader.LoadASCIIFromFile(&model, &err, &warn, source);
    if (!ok) {
        std::string why = err.empty() ? "invalid glTF" : err;
        while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
        std::replace(why.begin(), why.end(), '\n', ' ');
        throw IoError(source, fmt::format("cannot read glTF: {}", why));
    }
    GltfReport report;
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
        const int source = model.textures[std::size_t(gltfTexture)].source;
        if (source < 0 || std::size_t(source) >= model.images.size()) return slot;
        const tinygltf::Image& img = model.images[std::size_t(source)];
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

    auto visit = [&](auto&& self, int nodeIndex, const glm::mat4& parent) -> void {
        if (nodeIndex < 0 || std::size_t(nodeIndex) >= model.nodes.size()) return;
        const tinygltf::Node& node = model.nodes[std::size_t(nodeIndex)];
        const glm::mat4 world = parent * nodeMatrix(node);
        if (node.mesh >= 0 && std::size_t(node.mesh) < model.meshes.size()) {
            ++report.meshes;
            for (const auto& prim : model.meshes[std::size_t(node.mesh)].primitives) {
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
                    idx = readIndices(model, prim.indices, source);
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
                if (prim.material >= 0 && std::size_t(prim.material) < model.materials.size()) {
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
        if (node.camera >= 0 && !scene.camera && std::size_t(node.camera) < model.cameras.size()) {
            const auto& c = model.cameras[std::size_t(node.camera)];
            if (c.type == "perspective") {
                Camera cam;
                cam.eye = glm::vec3(world * glm::vec4(0, 0, 0, 1));
                cam.target = cam.eye + glm::normalize(glm::vec3(world * glm::vec4(0, 0, -1, 0)));
                cam.up = glm::normalize(glm::vec3(world * glm::vec4(0, 1, 0, 0)));
                cam.fovYDegrees = float(c.perspective.yfov * 180.0 / 3.14159265358979);
                scene.camera = cam;
                report.camera = true;
            }
        }
        if (auto e = node.extensions.find("KHR_lights_punctual");
            e != node.extensions.end() && e->second.Has("light")) {
            const int li = e->second.Get("light").GetNumberAsInt();
            if (li >= 0 && std::size_t(li) < model.lights.size()) {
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
        for (int child : node.children) self(self, child, world);
    };
    const int sceneIndex = model.defaultScene >= 0 ? model.defaultScene : 0;
    if (std::size_t(sceneIndex) < model.scenes.size())
        for (int n : model.scenes[std::size_t(sceneIndex)].nodes) visit(visit, n, glm::mat4(1.0f));
    if (scene.objects.empty()) throw IoError(source, "the scene has no meshes with triangles");
    if (flatNormalPrimitives > 0)
        report.warnings.push_back(fmt::format(
            "{} primitive(s) without normals: flat normals computed", flatNormalPrimitives));
    if (reportOut) *reportOut = report;
    return scene;
}

} // namespace chiaro
