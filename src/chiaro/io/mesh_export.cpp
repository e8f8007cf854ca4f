#include "chiaro/io/mesh_export.h"

#include "chiaro/core/error.h"
#include "chiaro/core/file_name.h"
#include "chiaro/io/atomic_file.h"
#include "chiaro/io/image_io.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <glm/vec4.hpp>
#include <iterator>
#include <sstream>
#include <tiny_gltf.h>
#include <unistd.h>

namespace chiaro {

namespace fs = std::filesystem;

namespace {

void checkSizes(const MeshExport& m) {
    const std::size_t n = m.positions.size();
    auto ok = [n](std::size_t k) { return k == 0 || k == n; };
    if (n == 0 || m.triangles.empty()) throw Error("mesh export: no vertices or no triangles");
    if (!ok(m.normals.size()) || !ok(m.uvs.size()) || !ok(m.ao.size()) || !ok(m.bent.size()))
        throw Error("mesh export: an attribute does not have one value per vertex");
    if (m.occlusionMap && m.uvs.empty()) throw Error("mesh export: an AO map needs UVs");
    for (const VertexProperty& e : m.extra)
        if (e.components < 1 || e.values.size() != n * std::size_t(e.components) || e.name.empty())
            throw Error(fmt::format("mesh export: the attribute '{}' does not have {} values per "
                                    "vertex",
                                    e.name, e.components));
}

template <class T>
void put(std::string& out, const T& v) {
    const auto* p = reinterpret_cast<const char*>(&v);
    out.append(p, sizeof(T));
}

void writeBytes(const fs::path& path, const std::string& bytes) {
    writeWholeFile(path, bytes);
}

// PNG bytes of an 8-bit encoding of `image`, through a temporary file (OpenImageIO
// writes files; glTF wants the bytes).
std::vector<unsigned char> pngBytes(const Image& image) {
    static std::atomic<unsigned> counter{0};
    const fs::path tmp = fs::temp_directory_path() /
                         fmt::format("chiaro-{}-{}.png", ::getpid(), counter.fetch_add(1));
    WriteOptions wo;
    wo.encode.transfer = Transfer::Linear; // AO maps hold data, not colour
    writeImage(tmp, image, wo);
    std::ifstream in(tmp, std::ios::binary);
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), {});
    std::error_code ec;
    fs::remove(tmp, ec);
    if (bytes.empty()) throw Error("mesh export: cannot encode the AO map as PNG");
    return bytes;
}

} // namespace

void writePly(const fs::path& path, const MeshExport& m, PlyFormat format) {
    checkSizes(m);
    const bool hasAo = !m.ao.empty(), hasBent = !m.bent.empty(), hasN = !m.normals.empty();
    std::string out = fmt::format("ply\nformat {} 1.0\n",
                                  format == PlyFormat::Binary ? "binary_little_endian" : "ascii");
    if (m.comments.empty())
        out += "comment chiaro: ambient occlusion (accessibility, 1 = open) and bent normals\n";
    for (const std::string& c : m.comments) out += "comment " + c + "\n";
    out += fmt::format("element vertex {}\nproperty float x\nproperty float y\nproperty float z\n",
                       m.positions.size());
    if (hasN) out += "property float nx\nproperty float ny\nproperty float nz\n";
    if (hasAo) out += "property float ao\n";
    if (hasBent) out += "property float bnx\nproperty float bny\nproperty float bnz\n";
    std::size_t columns = 3 + (hasN ? 3 : 0) + (hasAo ? 1 : 0) + (hasBent ? 3 : 0);
    for (const VertexProperty& e : m.extra) {
        for (int c = 0; c < e.components; ++c)
            out += fmt::format("property float {}{}\n", e.name, c);
        columns += std::size_t(e.components);
    }
    out += fmt::format("element face {}\nproperty list uchar uint vertex_indices\nend_header\n",
                       m.triangles.size());
    static_assert(std::endian::native == std::endian::little, "PLY writer assumes little endian");
    std::vector<float> row(columns);
    for (std::size_t v = 0; v < m.positions.size(); ++v) {
        std::size_t k = 0;
        for (int c = 0; c < 3; ++c) row[k++] = m.positions[v][c];
        if (hasN)
            for (int c = 0; c < 3; ++c) row[k++] = m.normals[v][c];
        if (hasAo) row[k++] = m.ao[v];
        if (hasBent)
            for (int c = 0; c < 3; ++c) row[k++] = m.bent[v][c];
        for (const VertexProperty& e : m.extra)
            for (std::size_t c = 0; c < std::size_t(e.components); ++c)
                row[k++] = e.values[v * std::size_t(e.components) + c];
        if (format == PlyFormat::Binary) {
            out.append(reinterpret_cast<const char*>(row.data()), k * sizeof(float));
        } else {
            for (std::size_t i = 0; i < k; ++i)
                out += fmt::format("{}{:.9g}", i ? " " : "", row[i]);
            out += '\n';
        }
    }
    for (const auto& t : m.triangles) {
        if (format == PlyFormat::Binary) {
            put(out, std::uint8_t(3));
            put(out, std::uint32_t(t.x));
            put(out, std::uint32_t(t.y));
            put(out, std::uint32_t(t.z));
        } else {
            out += fmt::format("3 {} {} {}\n", t.x, t.y, t.z);
        }
    }
    writeBytes(path, out);
}

void writeGltf(const fs::path& path, const MeshExport& m) {
    const std::string ext = lowerExtension(path);
    if (ext != ".gltf" && ext != ".glb")
        throw UsageError(fmt::format("{}: a glTF file must end in .gltf or .glb", path.string()));
    checkSizes(m);

    tinygltf::Model model;
    model.asset.version = "2.0";
    model.asset.generator = "chiaro";
    model.buffers.emplace_back();
    auto& data = model.buffers[0].data;
    // Appends a block to the buffer (4-byte aligned) and returns its buffer view.
    auto addView = [&](const void* bytes, std::size_t size, int target) {
        while (data.size() % 4) data.push_back(0);
        tinygltf::BufferView view;
        view.buffer = 0;
        view.byteOffset = data.size();
        view.byteLength = size;
        view.target = target;
        const auto* p = static_cast<const unsigned char*>(bytes);
        data.insert(data.end(), p, p + size);
        model.bufferViews.push_back(view);
        return int(model.bufferViews.size() - 1);
    };
    auto addAccessor = [&](const void* bytes, std::size_t count, int type, int components,
                           int componentType, int target) {
        const std::size_t size = count * std::size_t(components) * 4; // float or uint32
        tinygltf::Accessor a;
        a.bufferView = addView(bytes, size, target);
        a.componentType = componentType;
        a.count = count;
        a.type = type;
        model.accessors.push_back(a);
        return int(model.accessors.size() - 1);
    };
    const std::size_t n = m.positions.size();
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    const int pos = addAccessor(m.positions.data(), n, TINYGLTF_TYPE_VEC3, 3,
                                TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TARGET_ARRAY_BUFFER);
    glm::vec3 lo = m.positions[0], hi = m.positions[0];
    for (const auto& p : m.positions) {
        lo = glm::vec3(std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z));
        hi = glm::vec3(std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z));
    }
    model.accessors[std::size_t(pos)].minValues = {lo.x, lo.y, lo.z};
    model.accessors[std::size_t(pos)].maxValues = {hi.x, hi.y, hi.z};
    prim.attributes["POSITION"] = pos;
    if (!m.normals.empty())
        prim.attributes["NORMAL"] =
            addAccessor(m.normals.data(), n, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_COMPONENT_TYPE_FLOAT,
                        TINYGLTF_TARGET_ARRAY_BUFFER);
    if (!m.uvs.empty()) {
        // glTF puts the UV origin at the top-left of the image.
        std::vector<glm::vec2> flipped(m.uvs.begin(), m.uvs.end());
        for (auto& uv : flipped) uv.y = 1.0f - uv.y;
        prim.attributes["TEXCOORD_0"] =
            addAccessor(flipped.data(), n, TINYGLTF_TYPE_VEC2, 2, TINYGLTF_COMPONENT_TYPE_FLOAT,
                        TINYGLTF_TARGET_ARRAY_BUFFER);
    }
    if (!m.ao.empty()) {
        std::vector<glm::vec3> grey(n);
        for (std::size_t i = 0; i < n; ++i) grey[i] = glm::vec3(m.ao[i]);
        prim.attributes["COLOR_0"] =
            addAccessor(grey.data(), n, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_COMPONENT_TYPE_FLOAT,
                        TINYGLTF_TARGET_ARRAY_BUFFER);
    }
    if (!m.bent.empty()) // application-specific attributes start with an underscore
        prim.attributes["_BENT_NORMAL"] =
            addAccessor(m.bent.data(), n, TINYGLTF_TYPE_VEC3, 3, TINYGLTF_COMPONENT_TYPE_FLOAT,
                        TINYGLTF_TARGET_ARRAY_BUFFER);
    for (const VertexProperty& e : m.extra) {
        std::string name = "_";
        for (char c : e.name) name += char(std::toupper(static_cast<unsigned char>(c)));
        const std::size_t comps = std::size_t(e.components);
        for (std::size_t g = 0; g * 4 < comps; ++g) {
            std::vector<glm::vec4> packed(n, glm::vec4(0.0f));
            for (std::size_t i = 0; i < n; ++i)
                for (std::size_t c = 0; c < 4 && 4 * g + c < comps; ++c)
                    packed[i][int(c)] = e.values[i * comps + 4 * g + c];
            prim.attributes[fmt::format("{}_{}", name, g)] =
                addAccessor(packed.data(), n, TINYGLTF_TYPE_VEC4, 4, TINYGLTF_COMPONENT_TYPE_FLOAT,
                            TINYGLTF_TARGET_ARRAY_BUFFER);
        }
    }
    prim.indices =
        addAccessor(m.triangles.data(), m.triangles.size() * 3, TINYGLTF_TYPE_SCALAR, 1,
                    TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);

    tinygltf::Material material;
    material.name = "chiaro_ao";
    material.pbrMetallicRoughness.baseColorFactor = {1.0, 1.0, 1.0, 1.0};
    material.pbrMetallicRoughness.metallicFactor = 0.0;
    material.pbrMetallicRoughness.roughnessFactor = 1.0;
    if (m.occlusionMap) {
        const std::vector<unsigned char> png = pngBytes(*m.occlusionMap);
        tinygltf::Image image;
        image.name = "ambient_occlusion";
        image.mimeType = "image/png";
        image.bufferView = addView(png.data(), png.size(), 0);
        model.images.push_back(image);
        tinygltf::Sampler sampler;
        sampler.magFilter = TINYGLTF_TEXTURE_FILTER_LINEAR;
        sampler.minFilter = TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_LINEAR;
        sampler.wrapS = sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
        model.samplers.push_back(sampler);
        tinygltf::Texture texture;
        texture.source = 0;
        texture.sampler = 0;
        model.textures.push_back(texture);
        material.occlusionTexture.index = 0; // glTF reads occlusion from the red channel
        material.occlusionTexture.strength = 1.0;
    }
    model.materials.push_back(material);
    prim.material = 0;
    tinygltf::Mesh mesh;
    mesh.name = "baked";
    mesh.primitives.push_back(prim);
    model.meshes.push_back(mesh);
    tinygltf::Node node;
    node.mesh = 0;
    model.nodes.push_back(node);
    tinygltf::Scene scene;
    scene.nodes.push_back(0);
    model.scenes.push_back(scene);
    model.defaultScene = 0;

    tinygltf::TinyGLTF writer;
    std::ostringstream os;
    if (!writer.WriteGltfSceneToStream(&model, os, /*prettyPrint=*/true, ext == ".glb"))
        throw IoError(path.string(), "cannot serialise the glTF");
    writeBytes(path, os.str());
}

} // namespace chiaro
