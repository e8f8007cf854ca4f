#include "chiaro/render/disk_ao_pass.h"

#include "chiaro/core/error.h"

#include <algorithm>
#include <chrono>
#include <fmt/format.h>
#include <glm/vec4.hpp>
#include <limits>

namespace chiaro::render {

namespace {
constexpr float kInvPi = 0.318309886f; // as the CPU's term(): area × 1/π in float
constexpr float kFloatMax = std::numeric_limits<float>::max(); // the shaders' "unlimited"
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point start) {
    glFinish();
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}
} // namespace

PackedDiskTree packDiskTree(const DiskTree& tree) {
    const std::size_t m = tree.nodes.size();
    PackedDiskTree p;
    p.nodes.resize(2 * m);
    p.links.resize(m);
    for (std::size_t i = 0; i < m; ++i) {
        const DiskTree::Node& node = tree.nodes[i];
        p.nodes[2 * i] = glm::vec4(node.position, node.area * kInvPi);
        p.nodes[2 * i + 1] = glm::vec4(node.normal, node.boundRadius);
        p.links[i] = glm::ivec2(node.skip, node.element);
    }
    return p;
}

DiskAoPass::DiskAoPass()
    : m_program(gpu::Program::compute(gpu::loadShader("passes/disks/disk_ao.comp"))),
      m_treeProgram(gpu::Program::compute(gpu::loadShader("passes/disks/disk_ao_tree.comp"))) {}

void DiskAoPass::upload(const DiskElements& e) const {
    const std::size_t n = e.size();
    if (n > std::size_t(1) << 26) throw Error("disk AO: more than 64M elements");
    // One invocation per element in groups of 64 (the tree) or 128 (the brute force), along x.
    GLint groups = 65535;
    glGetIntegeri_v(GL_MAX_COMPUTE_WORK_GROUP_COUNT, 0, &groups);
    if ((n + 63) / 64 > std::size_t(groups))
        throw Error(fmt::format("disk AO on the GPU: {} elements is more than this driver "
                                "dispatches ({} work groups of 64); use the CPU (--ao disks)",
                                n, groups));
    std::vector<glm::vec4> packed(2 * n);
    for (std::size_t i = 0; i < n; ++i) {
        packed[2 * i] = glm::vec4(e.positions[i], e.areas[i] * kInvPi);
        packed[2 * i + 1] = glm::vec4(e.normals[i], 0.0f);
    }
    if (n > m_capacity) { // the only allocation: a frame of no more elements makes none
        m_elements = gpu::Buffer(2 * n * sizeof(glm::vec4));
        m_a = gpu::Buffer(n * sizeof(float));
        m_b = gpu::Buffer(n * sizeof(float));
        m_capacity = n;
    }
    m_elements.upload(packed.data(), packed.size() * sizeof(glm::vec4));
}

std::vector<float> DiskAoPass::runTree(const DiskElements& e, const DiskTree& tree,
                                       const DiskAoParams& params, const DiskHierarchyParams& h,
                                       double* gpuMs) const {
    params.validate();
    h.validate();
    const std::size_t n = e.size();
    if (n == 0) return {};
    const std::vector<DiskTree::Node>& nodes = tree.nodes;
    if (nodes.size() != 2 * n - 1)
        throw std::logic_error("DiskAoPass: the tree is not these elements'");
    upload(e);
    const std::size_t m = nodes.size();
    const PackedDiskTree packed = packDiskTree(tree);
    if (m > m_nodeCapacity) {
        m_nodes = gpu::Buffer(2 * m * sizeof(glm::vec4));
        m_links = gpu::Buffer(m * sizeof(glm::ivec2));
        m_weights = gpu::Buffer(m * sizeof(float));
        m_nodeCapacity = m;
    }
    m_nodes.upload(packed.nodes.data(), packed.nodes.size() * sizeof(glm::vec4));
    m_links.upload(packed.links.data(), packed.links.size() * sizeof(glm::ivec2));
    std::vector<float> weights(m, 1.0f);
    m_weights.upload(weights.data(), m * sizeof(float));
    glUseProgram(m_treeProgram.id());
    m_treeProgram.set("uCount", int(n));
    m_treeProgram.set("uTerm", params.term == DiskTerm::Shadow ? 0 : 1);
    m_treeProgram.set("uEpsilon", h.epsilon);
    m_treeProgram.set("uBlendZone", h.blendZone);
    m_treeProgram.set("uMaxDistance", std::min(params.maxDistance, kFloatMax));
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, m_elements.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, m_nodes.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, m_links.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 3, m_weights.id());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 4, m_a.id());
    glFinish(); // the uploads done: what is timed is the passes (and the weights between)
    const auto start = Clock::now();
    std::vector<float> previous, current(n);
    for (int k = 0; k < params.passes; ++k) {
        if (k > 0) { // each node weighed by its elements' accessibility in the pass before
            diskTreeWeights(tree, current, weights);
            m_weights.upload(weights.data(), m * sizeof(float));
            previous = current;
        }
        glDispatchCompute(GLuint((n + 63) / 64), 1, 1);
        glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
        m_a.download(current.data(), n * sizeof(float));
    }
    if (gpuMs) *gpuMs = msSince(start);
    if (params.passes == 1) return current;
    return combineDiskPasses(params, previous, current);
}

std::vector<float> DiskAoPass::run(const DiskElements& e, const DiskAoParams& params,
                                   double* gpuMs) const {
    params.validate();
    const std::size_t n = e.size();
    if (n == 0) return {};
    upload(e);
    const gpu::Buffer &elements = m_elements, &a = m_a, &b = m_b;
    glUseProgram(m_program.id());
    m_program.set("uCount", int(n));
    m_program.set("uTerm", params.term == DiskTerm::Shadow ? 0 : 1);
    m_program.set("uMaxDistance2", params.maxDistance * params.maxDistance < kFloatMax
                                       ? params.maxDistance * params.maxDistance
                                       : kFloatMax);
    glFinish(); // the upload done: what is timed is the passes alone
    const auto start = Clock::now();
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, elements.id());
    const gpu::Buffer* last = nullptr;
    const gpu::Buffer* previous = nullptr;
    for (int k = 0; k < params.passes; ++k) {
        const gpu::Buffer& out = (k % 2 == 0) ? a : b;
        m_program.set("uWeighted", k > 0 ? 1 : 0);
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, last ? last->id() : b.id()); // pass 1: unread
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 2, out.id());
        glDispatchCompute(GLuint((n + 127) / 128), 1, 1);
        glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
        previous = last;
        last = &out;
    }
    if (gpuMs) *gpuMs = msSince(start);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    std::vector<float> current(n);
    last->download(current.data(), n * sizeof(float));
    if (params.passes == 1) return current;
    std::vector<float> before(n);
    previous->download(before.data(), n * sizeof(float));
    return combineDiskPasses(params, before, current);
}

} // namespace chiaro::render
