#pragma once
// Disk AO on the GPU, for a mesh whose elements change every frame (a deforming mesh:
// recompute diskElements, and the tree, then run): chiaro/ao/disks.h's brute force (every
// emitter against every receiver, O(n²), the n-body pattern) and its tree (O(n log n): the
// tree built on the CPU, walked on the GPU, one invocation per receiver) as compute passes.
// Passes and their combination are the CPU's (combineDiskPasses, diskTreeWeights); the
// terms are common/disk_ao.glsl's, so the GPU gives the CPU's values (tests: 1e-5). Bent
// normals stay on the CPU for now.
#include "chiaro/ao/disks.h"
#include "chiaro/gpu/gl.h"
#include "chiaro/gpu/program.h"

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>
#include <vector>

namespace chiaro::render {

/// A disk tree as the GPU walks it (shaders/common/disk_tree_walk.glsl): two vec4 per node,
/// (position, A / π), (normal, bound radius), and one ivec2, (skip, element or −1).
struct PackedDiskTree {
    std::vector<glm::vec4> nodes;
    std::vector<glm::ivec2> links;
};
PackedDiskTree packDiskTree(const DiskTree& tree);

class DiskAoPass {
  public:
    DiskAoPass(); ///< compiles the pass; needs a current GL 4.5 context
    /// Accessibility of every element. `gpuMs`, when given, gets the passes' time: the wall
    /// time from the upload's end to the last dispatch's (glFinish on both sides; llvmpipe's
    /// GL_TIME_ELAPSED cannot be trusted around a first pass).
    /// Its buffers are kept and grow only: a run of no more elements than one before
    /// allocates nothing (a deforming mesh, frame after frame).
    std::vector<float> run(const DiskElements& elements, const DiskAoParams& params,
                           double* gpuMs = nullptr) const;
    /// diskAoHierarchy on the GPU: the same values (1e-5) for `tree` = buildDiskTree(elements).
    /// Passes after the first read the previous one back to weigh the nodes on the CPU.
    std::vector<float> runTree(const DiskElements& elements, const DiskTree& tree,
                               const DiskAoParams& params,
                               const DiskHierarchyParams& hierarchy = {},
                               double* gpuMs = nullptr) const;

  private:
    void upload(const DiskElements& elements) const; // the receivers, growing the buffers
    gpu::Program m_program, m_treeProgram;
    mutable gpu::Buffer m_elements, m_a, m_b, m_nodes, m_links, m_weights;
    mutable std::size_t m_capacity = 0, m_nodeCapacity = 0;
};

} // namespace chiaro::render
