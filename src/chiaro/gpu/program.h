#pragma once
// Linked GLSL programs from embedded sources. Compile and link errors become
// chiaro::Error with the driver's log rewritten to name the original file and line.
#include "chiaro/gpu/gl.h"
#include "chiaro/gpu/shader_source.h"

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>
#include <string>
#include <utility>
#include <vector>

namespace chiaro::gpu {

class Program : public GlName<detail::DeleteProgram> {
  public:
    Program() = default;
    /// A compute program.
    static Program compute(const ShaderSource& source);
    /// A vertex + fragment program.
    static Program graphics(const ShaderSource& vertex, const ShaderSource& fragment);

    /// Uniform location by name (-1 when the compiler removed it), from the table of active
    /// uniforms read once at link time: setting a uniform asks the driver nothing.
    GLint uniform(const char* name) const;
    void set(const char* name, int v) const;
    void set(const char* name, unsigned v) const;
    void set(const char* name, float v) const;
    void set(const char* name, glm::vec2 v) const;
    void set(const char* name, glm::ivec2 v) const;
    void set(const char* name, glm::vec3 v) const;
    void set(const char* name, glm::vec4 v) const;
    void set(const char* name, const glm::mat4& v) const;

    /// Work-group size of a compute program.
    glm::ivec3 workGroupSize() const;
    /// Byte offset of a uniform-block member ("block.member" as GLSL names it) as the driver
    /// lays it out, -1 when there is none: tests hold it against the C++ mirror's offsetof.
    int blockMemberOffset(const char* name) const;

  private:
    explicit Program(GLuint id);
    std::vector<std::pair<std::string, GLint>> m_locations; // active default-block uniforms
};

/// glDispatchCompute with enough groups to cover width × height invocations.
void dispatch2D(const Program& program, int width, int height);

} // namespace chiaro::gpu
