#include "chiaro/scene/gltf_validate.h"

#include "chiaro/core/error.h"

#include <fmt/format.h>
#include <limits>
#include <tiny_gltf.h>
#include <vector>

namespace chiaro {

namespace {

// One error, where it is (a JSON pointer-like path, as glTF-Validator prints them).
[[noreturn]] void fail(const std::string& source, const std::string& where,
                       const std::string& problem) {
    throw IoError(source, fmt::format("{}: {}", where, problem));
}

// `index` must name an element of an array of `size` (optional ones pass -1).
void checkIndex(const std::string& source, const std::string& where, const char* what,
                long long index, std::size_t size, bool optional = true) {
    if (index == -1 && optional) return;
    if (index < 0 || std::size_t(index) >= size)
        fail(source, where,
             fmt::format("{} {} does not exist (the file has {})", what, index, size));
}

} // namespace

std::size_t gltfComponentBytes(int componentType) {
    switch (componentType) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
        return 1;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
        return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
        return 4;
    default:
        return 0; // DOUBLE and INT are not glTF 2.0 accessor types
    }
}

namespace {

std::size_t componentsOf(int type) {
    switch (type) {
    case TINYGLTF_TYPE_SCALAR:
        return 1;
    case TINYGLTF_TYPE_VEC2:
        return 2;
    case TINYGLTF_TYPE_VEC3:
        return 3;
    case TINYGLTF_TYPE_VEC4:
    case TINYGLTF_TYPE_MAT2:
        return 4;
    case TINYGLTF_TYPE_MAT3:
        return 9;
    case TINYGLTF_TYPE_MAT4:
        return 16;
    default:
        return 0;
    }
}

// [offset, offset + bytes) within [0, size), without overflow.
bool within(std::size_t offset, std::size_t bytes, std::size_t size) {
    return offset <= size && bytes <= size - offset;
}

// Elements at offset, offset + stride, … (count of them, each `element` bytes) within a
// range of `size` bytes, without overflow.
bool elementsWithin(std::size_t offset, std::size_t count, std::size_t stride, std::size_t element,
                    std::size_t size) {
    if (count == 0) return true;
    if (!within(offset, element, size)) return false;
    const std::size_t room = size - offset - element; // bytes left after the first element
    return stride == 0 ? true : (count - 1) <= room / stride;
}

void checkBufferViews(const tinygltf::Model& m, const std::string& source) {
    for (std::size_t i = 0; i < m.bufferViews.size(); ++i) {
        const auto& v = m.bufferViews[i];
        const std::string where = fmt::format("bufferViews[{}]", i);
        checkIndex(source, where, "buffer", v.buffer, m.buffers.size(), false);
        if (v.byteLength == 0) fail(source, where, "byteLength must be at least 1");
        const std::size_t size = m.buffers[std::size_t(v.buffer)].data.size();
        if (!within(v.byteOffset, v.byteLength, size))
            fail(source, where,
                 fmt::format("bytes {}..+{} run past buffer {} ({} bytes)", v.byteOffset,
                             v.byteLength, v.buffer, size));
        if (v.byteStride != 0 && (v.byteStride < 4 || v.byteStride > 252 || v.byteStride % 4))
            fail(source, where,
                 fmt::format("byteStride {} is not a multiple of 4 within 4..252", v.byteStride));
    }
}

void checkAccessors(const tinygltf::Model& m, const std::string& source) {
    for (std::size_t i = 0; i < m.accessors.size(); ++i) {
        const auto& a = m.accessors[i];
        const std::string where = fmt::format("accessors[{}]", i);
        const std::size_t comp = gltfComponentBytes(a.componentType);
        if (comp == 0)
            fail(source, where,
                 fmt::format("componentType {} is not one of glTF's", a.componentType));
        if (componentsOf(a.type) == 0) fail(source, where, "type is not one of glTF's");
        if (a.normalized && (a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                             a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
            fail(source, where, "a float or 32-bit accessor cannot be normalized");
        if (a.count == 0) fail(source, where, "count must be at least 1");
        const std::size_t element = gltfElementBytes(a.type, a.componentType);
        checkIndex(source, where, "bufferView", a.bufferView, m.bufferViews.size());
        if (a.bufferView >= 0) {
            const auto& v = m.bufferViews[std::size_t(a.bufferView)];
            const std::size_t stride = v.byteStride ? v.byteStride : element;
            if (a.byteOffset % comp || v.byteOffset % comp)
                fail(source, where, "byteOffset is not a multiple of the component size");
            if (!elementsWithin(a.byteOffset, a.count, stride, element, v.byteLength))
                fail(source, where,
                     fmt::format("{} elements of {} bytes (stride {}) from byte {} run past "
                                 "bufferView {} ({} bytes)",
                                 a.count, element, stride, a.byteOffset, a.bufferView,
                                 v.byteLength));
        }
        if (!a.sparse.isSparse) continue;
        const auto& s = a.sparse;
        const std::string sw = where + ".sparse";
        if (s.count < 1 || std::size_t(s.count) > a.count)
            fail(source, sw, fmt::format("count {} is not within 1..{}", s.count, a.count));
        checkIndex(source, sw + ".indices", "bufferView", s.indices.bufferView,
                   m.bufferViews.size(), false);
        checkIndex(source, sw + ".values", "bufferView", s.values.bufferView, m.bufferViews.size(),
                   false);
        const std::size_t ib = gltfComponentBytes(s.indices.componentType);
        if (ib == 0 || s.indices.componentType == TINYGLTF_COMPONENT_TYPE_BYTE ||
            s.indices.componentType == TINYGLTF_COMPONENT_TYPE_SHORT ||
            s.indices.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
            fail(source, sw + ".indices", "componentType must be an unsigned integer type");
        if (s.indices.byteOffset < 0 || s.values.byteOffset < 0)
            fail(source, sw, "byteOffset is negative");
        const auto& iv = m.bufferViews[std::size_t(s.indices.bufferView)];
        const auto& vv = m.bufferViews[std::size_t(s.values.bufferView)];
        if (!elementsWithin(std::size_t(s.indices.byteOffset), std::size_t(s.count), ib, ib,
                            iv.byteLength))
            fail(source, sw + ".indices", "runs past its bufferView");
        if (!elementsWithin(std::size_t(s.values.byteOffset), std::size_t(s.count), element,
                            element, vv.byteLength))
            fail(source, sw + ".values", "runs past its bufferView");
    }
}

// Attribute accessor types the specification allows, for the attributes chiaro reads.
bool attributeAllowed(const std::string& name, const tinygltf::Accessor& a) {
    const int c = a.componentType;
    if (name == "POSITION" || name == "NORMAL")
        return a.type == TINYGLTF_TYPE_VEC3 && c == TINYGLTF_COMPONENT_TYPE_FLOAT;
    if (name.rfind("TEXCOORD_", 0) == 0)
        return a.type == TINYGLTF_TYPE_VEC2 &&
               (c == TINYGLTF_COMPONENT_TYPE_FLOAT ||
                (a.normalized && (c == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ||
                                  c == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT)));
    return true; // attributes chiaro does not read are only index-checked
}

void checkMeshes(const tinygltf::Model& m, const std::string& source) {
    for (std::size_t i = 0; i < m.meshes.size(); ++i) {
        const auto& mesh = m.meshes[i];
        if (mesh.primitives.empty())
            fail(source, fmt::format("meshes[{}]", i), "has no primitives");
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            const auto& prim = mesh.primitives[p];
            const std::string where = fmt::format("meshes[{}].primitives[{}]", i, p);
            if (prim.mode < -1 || prim.mode > TINYGLTF_MODE_TRIANGLE_FAN)
                fail(source, where, fmt::format("mode {} is not one of glTF's", prim.mode));
            checkIndex(source, where, "material", prim.material, m.materials.size());
            std::size_t count = 0;
            for (const auto& [name, index] : prim.attributes) {
                checkIndex(source, where + ".attributes." + name, "accessor", index,
                           m.accessors.size(), false);
                const auto& a = m.accessors[std::size_t(index)];
                if (!attributeAllowed(name, a))
                    fail(source, where + ".attributes." + name,
                         "accessor type or componentType is not one the specification allows");
                if (count != 0 && a.count != count)
                    fail(source, where, "attributes have different counts");
                count = a.count;
            }
            checkIndex(source, where, "indices accessor", prim.indices, m.accessors.size());
            if (prim.indices >= 0) {
                const auto& a = m.accessors[std::size_t(prim.indices)];
                if (a.type != TINYGLTF_TYPE_SCALAR || a.normalized ||
                    (a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
                     a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
                     a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT))
                    fail(source, where + ".indices",
                         "must be an accessor of unsigned, not normalized scalars");
                if (a.bufferView >= 0 && m.bufferViews[std::size_t(a.bufferView)].byteStride)
                    fail(source, where + ".indices", "an index bufferView cannot have a stride");
            }
        }
    }
}

void checkTexture(const tinygltf::Model& m, const std::string& source, const std::string& where,
                  int index) {
    checkIndex(source, where, "texture", index, m.textures.size());
}

void checkMaterialsAndTextures(const tinygltf::Model& m, const std::string& source) {
    for (std::size_t i = 0; i < m.materials.size(); ++i) {
        const auto& mat = m.materials[i];
        const std::string where = fmt::format("materials[{}]", i);
        checkTexture(m, source, where + ".baseColorTexture",
                     mat.pbrMetallicRoughness.baseColorTexture.index);
        checkTexture(m, source, where + ".metallicRoughnessTexture",
                     mat.pbrMetallicRoughness.metallicRoughnessTexture.index);
        checkTexture(m, source, where + ".normalTexture", mat.normalTexture.index);
        checkTexture(m, source, where + ".occlusionTexture", mat.occlusionTexture.index);
        checkTexture(m, source, where + ".emissiveTexture", mat.emissiveTexture.index);
    }
    for (std::size_t i = 0; i < m.textures.size(); ++i) {
        const std::string where = fmt::format("textures[{}]", i);
        checkIndex(source, where, "image", m.textures[i].source, m.images.size());
        checkIndex(source, where, "sampler", m.textures[i].sampler, m.samplers.size());
    }
    for (std::size_t i = 0; i < m.images.size(); ++i)
        checkIndex(source, fmt::format("images[{}]", i), "bufferView", m.images[i].bufferView,
                   m.bufferViews.size());
}

void checkNodes(const tinygltf::Model& m, const std::string& source, int maxDepth) {
    const std::size_t n = m.nodes.size();
    std::vector<int> parent(n, -1);
    for (std::size_t i = 0; i < n; ++i) {
        const auto& node = m.nodes[i];
        const std::string where = fmt::format("nodes[{}]", i);
        checkIndex(source, where, "mesh", node.mesh, m.meshes.size());
        checkIndex(source, where, "camera", node.camera, m.cameras.size());
        checkIndex(source, where, "skin", node.skin, m.skins.size());
        if (node.matrix.size() != 0 && node.matrix.size() != 16)
            fail(source, where, "matrix must have 16 numbers");
        for (int c : node.children) {
            checkIndex(source, where + ".children", "node", c, n, false);
            if (std::size_t(c) == i) fail(source, where, "is its own child");
            if (parent[std::size_t(c)] != -1)
                fail(source, where,
                     fmt::format("node {} already has a parent (node {}): the node graph must "
                                 "be a forest",
                                 c, parent[std::size_t(c)]));
            parent[std::size_t(c)] = int(i);
        }
        if (auto e = node.extensions.find("KHR_lights_punctual");
            e != node.extensions.end() && e->second.Has("light")) {
            const auto& l = e->second.Get("light");
            checkIndex(source, where + ".extensions.KHR_lights_punctual", "light",
                       l.IsNumber() ? (long long)l.GetNumberAsInt() : -2, m.lights.size(), false);
        }
    }
    // Depth of every node by walking up its parents: a walk longer than the node count is a
    // cycle (every node has at most one parent, so cycles are the only way to loop).
    std::vector<int> depth(n, -1);
    std::vector<std::size_t> path;
    for (std::size_t i = 0; i < n; ++i) {
        path.clear();
        std::size_t at = i;
        while (depth[at] < 0 && parent[at] != -1 && path.size() <= n) {
            path.push_back(at);
            at = std::size_t(parent[at]);
        }
        if (path.size() > n) fail(source, fmt::format("nodes[{}]", i), "is part of a cycle");
        int d = depth[at] >= 0 ? depth[at] : 0;
        if (depth[at] < 0) depth[at] = 0;
        for (auto it = path.rbegin(); it != path.rend(); ++it) depth[*it] = ++d;
        if (d > maxDepth)
            fail(source, fmt::format("nodes[{}]", i),
                 fmt::format("is nested {} deep, more than the limit of {}", d, maxDepth));
    }
    for (std::size_t s = 0; s < m.scenes.size(); ++s)
        for (int root : m.scenes[s].nodes) {
            const std::string where = fmt::format("scenes[{}].nodes", s);
            checkIndex(source, where, "node", root, n, false);
            if (parent[std::size_t(root)] != -1)
                fail(source, where,
                     fmt::format("node {} is a child of node {}, not a root", root,
                                 parent[std::size_t(root)]));
        }
    checkIndex(source, "scene", "scene", m.defaultScene, m.scenes.size());
    for (std::size_t i = 0; i < m.skins.size(); ++i) {
        const std::string where = fmt::format("skins[{}]", i);
        for (int j : m.skins[i].joints) checkIndex(source, where + ".joints", "node", j, n, false);
        checkIndex(source, where, "skeleton", m.skins[i].skeleton, n);
        checkIndex(source, where, "inverseBindMatrices accessor", m.skins[i].inverseBindMatrices,
                   m.accessors.size());
    }
    for (std::size_t i = 0; i < m.animations.size(); ++i) {
        const auto& an = m.animations[i];
        const std::string where = fmt::format("animations[{}]", i);
        for (const auto& s : an.samplers) {
            checkIndex(source, where + ".samplers", "input accessor", s.input, m.accessors.size(),
                       false);
            checkIndex(source, where + ".samplers", "output accessor", s.output, m.accessors.size(),
                       false);
        }
        for (const auto& c : an.channels) {
            checkIndex(source, where + ".channels", "sampler", c.sampler, an.samplers.size(),
                       false);
            checkIndex(source, where + ".channels", "target node", c.target_node, n);
        }
    }
}

} // namespace

std::size_t gltfElementBytes(int type, int componentType) {
    return componentsOf(type) * gltfComponentBytes(componentType);
}

void validateGltf(const tinygltf::Model& model, const std::string& source, int maxDepth) {
    checkBufferViews(model, source);
    checkAccessors(model, source);
    checkMeshes(model, source);
    checkMaterialsAndTextures(model, source);
    checkNodes(model, source, maxDepth);
}

} // namespace chiaro
