#include "chiaro/render/disk_ao_pass.h"

#include "chiaro/core/error.h"

#include <chrono>
#include <glm/vec4.hpp>

namespace chiaro::render {

DiskAoPass::DiskAoPass()
    : m_program(gpu::Program::compute(gpu::loadShader("passes/disks/disk_ao.comp"))) {}

std::vector<float> DiskAoPass::run(const DiskElements& e, const DiskAoParams& params,
                                   double* gpuMs) const {
    params.validate();
    const std::size_t n = e.size();
    if (n == 0) return {};
    if (n > std::size_t(1) << 26) throw Error("disk AO: more than 64M elements");
    constexpr float kInvPi = 0.318309886f; // as the CPU's term(): area × 1/π in float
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
    const gpu::Buffer &elements = m_elements, &a = m_a, &b = m_b;
    glUseProgram(m_program.id());
    m_program.set("uCount", int(n));
    m_program.set("uTerm", params.term == DiskTerm::Shadow ? 0 : 1);
    glFinish(); // the upload done: what is timed is the passes alone
    const auto start = std::chrono::steady_clock::now();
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
    if (gpuMs) {
        glFinish();
        *gpuMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count();
    }
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    std::vector<float> current(n);
    last->download(current.data(), n * sizeof(float));
    if (params.passes == 1) return current;
    std::vector<float> before(n);
    previous->download(before.data(), n * sizeof(float));
    return combineDiskPasses(params, before, current);
}

} // namespace chiaro::render
