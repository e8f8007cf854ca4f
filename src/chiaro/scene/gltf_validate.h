#pragma once
// glTF 2.0 validation before use: the checks the Khronos glTF-Validator reports as errors
// for what chiaro reads, done on tinygltf's model before any accessor is touched, so a
// file that lies (an index past its array, an accessor past its buffer, a node that is its
// own ancestor) is refused with one line instead of being read out of bounds.
//
// Checked: every index (buffer, bufferView, accessor, mesh, node, material, texture,
// image, sampler, camera, skin, light) within its array; each bufferView within its buffer,
// its stride 4..252 and a multiple of 4; each accessor's component type, type and
// normalisation as the specification allows, its count >= 1, its elements
// (offset + (count − 1) × stride + element size, computed without overflow) within its
// view and aligned to its component; sparse indices and values within their views;
// primitive attributes of the types the specification allows and of one count; index
// accessors unsigned scalars; the node graph a forest (no node with two parents, no
// cycles, scene roots without parents) no deeper than `maxDepth`.
#include <cstddef>
#include <string>

namespace tinygltf {
class Model;
}

namespace chiaro {

/// Throws IoError(source, "<where>: <problem>") at the first error found.
void validateGltf(const tinygltf::Model& model, const std::string& source, int maxDepth);

/// Bytes of one component of an accessor (UNSIGNED_SHORT: 2); 0 for a type glTF 2.0 has not.
std::size_t gltfComponentBytes(int componentType);

/// Bytes of one element of an accessor ("VEC3" of FLOAT: 12); 0 for an invalid pair.
std::size_t gltfElementBytes(int type, int componentType);

} // namespace chiaro
