#include "chiaro/gpu/program.h"

#include "chiaro/core/error.h"

#include <algorithm>
#include <cstring>
#include <fmt/format.h>
#include <glm/gtc/type_ptr.hpp>
#include <vector>

namespace chiaro::gpu {

namespace {

GLuint compileStage(GLenum stage, const ShaderSource& source) {
    const GLuint shader = glCreateShader(stage);
    const char* text = source.text.c_str();
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    GLint ok = 0;
    glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
    if (!ok) {
        GLint length = 0;
        glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
        std::string log(std::size_t(std::max(length, 1)), '\0');
        glGetShaderInfoLog(shader, GLsizei(log.size()), nullptr, log.data());
        glDeleteShader(shader);
        log.resize(std::strlen(log.c_str()));
        throw Error(fmt::format("shader {} does not compile:\n{}",
                                source.files.empty() ? "?" : source.files.front(),
                                mapShaderLog(log, source.files)));
    }
    return shader;
}

GLuint link(const std::vector<GLuint>& shaders, const std::string& name) {
    const GLuint program = glCreateProgram();
    detail::countGlObjectCreated();
    for (GLuint s : shaders) glAttachShader(program, s);
    glLinkProgram(program);
    for (GLuint s : shaders) glDeleteShader(s);
    GLint ok = 0;
    glGetProgramiv(program, GL_LINK_STATUS, &ok);
    if (!ok) {
        GLint length = 0;
        glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
        std::string log(std::size_t(std::max(length, 1)), '\0');
        glGetProgramInfoLog(program, GLsizei(log.size()), nullptr, log.data());
        glDeleteProgram(program);
        throw Error(fmt::format("program {} does not link: {}", name, log.c_str()));
    }
    return program;
}

} // namespace

Program Program::compute(const ShaderSource& source) {
    return Program(link({compileStage(GL_COMPUTE_SHADER, source)}, source.files.front()));
}

Program Program::graphics(const ShaderSource& vertex, const ShaderSource& fragment) {
    const GLuint vs = compileStage(GL_VERTEX_SHADER, vertex);
    GLuint fs = 0;
    try {
        fs = compileStage(GL_FRAGMENT_SHADER, fragment);
    } catch (...) {
        glDeleteShader(vs);
        throw;
    }
    return Program(link({vs, fs}, vertex.files.front() + " + " + fragment.files.front()));
}

Program::Program(GLuint id) : GlName(id) {
    GLint count = 0, maxLength = 0;
    glGetProgramInterfaceiv(id, GL_UNIFORM, GL_ACTIVE_RESOURCES, &count);
    glGetProgramInterfaceiv(id, GL_UNIFORM, GL_MAX_NAME_LENGTH, &maxLength);
    std::string name(std::size_t(std::max(maxLength, 1)), '\0');
    for (GLint i = 0; i < count; ++i) {
        const GLenum prop = GL_LOCATION;
        GLint location = -1;
        glGetProgramResourceiv(id, GL_UNIFORM, GLuint(i), 1, &prop, 1, nullptr, &location);
        if (location < 0) continue; // a member of a uniform block
        GLsizei length = 0;
        glGetProgramResourceName(id, GL_UNIFORM, GLuint(i), GLsizei(name.size()), &length,
                                 name.data());
        m_locations.emplace_back(name.substr(0, std::size_t(length)), location);
    }
}

GLint Program::uniform(const char* name) const {
    for (const auto& [n, location] : m_locations)
        if (n == name) return location;
    return -1;
}
void Program::set(const char* name, int v) const {
    glProgramUniform1i(id(), uniform(name), v);
}
void Program::set(const char* name, unsigned v) const {
    glProgramUniform1ui(id(), uniform(name), v);
}
void Program::set(const char* name, float v) const {
    glProgramUniform1f(id(), uniform(name), v);
}
void Program::set(const char* name, glm::ivec2 v) const {
    glProgramUniform2i(id(), uniform(name), v.x, v.y);
}
void Program::set(const char* name, glm::vec2 v) const {
    glProgramUniform2f(id(), uniform(name), v.x, v.y);
}
void Program::set(const char* name, glm::vec3 v) const {
    glProgramUniform3f(id(), uniform(name), v.x, v.y, v.z);
}
void Program::set(const char* name, glm::vec4 v) const {
    glProgramUniform4f(id(), uniform(name), v.x, v.y, v.z, v.w);
}
void Program::set(const char* name, const glm::mat4& v) const {
    glProgramUniformMatrix4fv(id(), uniform(name), 1, GL_FALSE, glm::value_ptr(v));
}

glm::ivec3 Program::workGroupSize() const {
    GLint s[3] = {1, 1, 1};
    glGetProgramiv(id(), GL_COMPUTE_WORK_GROUP_SIZE, s);
    return {s[0], s[1], s[2]};
}

int Program::blockMemberOffset(const char* name) const {
    const GLuint index = glGetProgramResourceIndex(id(), GL_UNIFORM, name);
    if (index == GL_INVALID_INDEX) return -1;
    const GLenum prop = GL_OFFSET;
    GLint offset = -1;
    glGetProgramResourceiv(id(), GL_UNIFORM, index, 1, &prop, 1, nullptr, &offset);
    return offset;
}

void dispatch2D(const Program& program, int width, int height) {
    const glm::ivec3 g = program.workGroupSize();
    glUseProgram(program.id());
    glDispatchCompute(GLuint((width + g.x - 1) / g.x), GLuint((height + g.y - 1) / g.y), 1);
}

} // namespace chiaro::gpu
