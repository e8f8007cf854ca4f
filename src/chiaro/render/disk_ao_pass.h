#pragma once
// Disk AO on the GPU: the brute force of chiaro/ao/disks.h (every emitter against every
// receiver, O(n²)) as a compute pass, for a mesh whose elements change every frame (a
// deforming mesh: recompute diskElements, run). Passes and their combination are the CPU's
// (combineDiskPasses); the terms are common/disk_ao.glsl's, so the GPU gives the CPU's
// values (test: 1e-5). Bent normals and the tree stay on the CPU for now.
#include "chiaro/ao/disks.h"
#include "chiaro/gpu/gl.h"
#include "chiaro/gpu/program.h"

#include <vector>

namespace chiaro::render {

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

  private:
    gpu::Program m_program;
    mutable gpu::Buffer m_elements, m_a, m_b;
    mutable std::size_t m_capacity = 0;
};

} // namespace chiaro::render
