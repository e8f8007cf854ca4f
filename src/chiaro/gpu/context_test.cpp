#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/gpu/program.h"

#include <cstdlib>
#include <gtest/gtest.h>

using namespace chiaro;
using namespace chiaro::gpu;

TEST(GpuContext, HeadlessWithoutADisplay) {
    ::unsetenv("DISPLAY");
    ::unsetenv("WAYLAND_DISPLAY");
    EglContext context;
    const ContextInfo& info = context.info();
    std::cout << "EGL " << info.platform << ": " << info.renderer << " (" << info.vendor << "), "
              << info.version << "\n";
    EXPECT_NE(info.version.find("4."), std::string::npos);
    GLint major = 0, minor = 0, profile = 0;
    glGetIntegerv(GL_MAJOR_VERSION, &major);
    glGetIntegerv(GL_MINOR_VERSION, &minor);
    glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
    EXPECT_GE(major * 10 + minor, 45);
    EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
    EXPECT_NO_THROW(context.check("nothing"));
}

TEST(GpuContext, GlErrorsBecomeExceptions) {
    EglContext context;
    glBindBuffer(GL_TEXTURE_2D, 0); // not a buffer target: GL_INVALID_ENUM
    EXPECT_THROW(context.check("binding a buffer to a texture target"), Error);
    EXPECT_NO_THROW(context.check("after the error was reported"));
}

TEST(GpuContext, DevicePlatformAloneFailsClearlyWithoutHardware) {
    try {
        EglContext context(ContextOptions{Platform::Device, true});
        std::cout << "hardware EGL device: " << context.info().renderer << "\n";
        EXPECT_FALSE(context.info().software);
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("EGL"), std::string::npos) << e.what();
    }
}

TEST(Shaders, CompileErrorsNameTheFileAndLine) {
    EglContext context;
    // Line 4 of the test source, after an include of a real shared header.
    const ShaderSource src = resolveShader(
        "broken.comp",
        "#include \"common/color.glsl\"\nlayout(local_size_x = 1) in;\nvoid main() {\n"
        "    float x = undefined_thing;\n}\n");
    try {
        Program::compute(src);
        FAIL() << "compiled";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("broken.comp:4"), std::string::npos) << e.what();
    }
    EXPECT_THROW(loadShader("no/such.comp"), Error);
}

TEST(Shaders, ComputeRoundTripThroughAStorageBuffer) {
    EglContext context;
    const ShaderSource src = resolveShader(
        "double.comp", "layout(local_size_x = 64) in;\nlayout(std430, binding = 0) buffer B { "
                       "float v[]; };\nvoid main() { uint i = gl_GlobalInvocationID.x; v[i] = "
                       "2.0 * v[i] + float(i); }\n");
    const Program p = Program::compute(src);
    std::vector<float> data(256);
    for (std::size_t i = 0; i < data.size(); ++i) data[i] = float(i) * 0.5f;
    Buffer b(data.size() * sizeof(float), data.data());
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, b.id());
    glUseProgram(p.id());
    glDispatchCompute(4, 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    std::vector<float> out(data.size());
    b.download(out.data(), out.size() * sizeof(float));
    context.check("compute round trip");
    for (std::size_t i = 0; i < out.size(); ++i)
        EXPECT_EQ(out[i], 2.0f * float(i) * 0.5f + float(i));
}

// Uniform locations come from the table read at link time, and match the driver's own
// answer; a block member or a name the compiler removed has none.
TEST(Shaders, UniformLocationsAreReadOnceAtLinkTime) {
    EglContext context;
    const ShaderSource src = resolveShader(
        "scale.comp", "layout(local_size_x = 64) in;\nlayout(std430, binding = 0) buffer B { "
                      "float v[]; };\nlayout(std140, binding = 0) uniform P { float offset; };\n"
                      "uniform float uScale;\nuniform ivec2 uSize;\nuniform float uUnused;\n"
                      "void main() { uint i = gl_GlobalInvocationID.x; v[i] = uScale * v[i] + "
                      "offset + float(uSize.x); }\n");
    const Program p = Program::compute(src);
    for (const char* name : {"uScale", "uSize"}) {
        EXPECT_GE(p.uniform(name), 0) << name;
        EXPECT_EQ(p.uniform(name), glGetUniformLocation(p.id(), name)) << name;
    }
    EXPECT_EQ(p.uniform("uUnused"), -1);
    EXPECT_EQ(p.uniform("offset"), -1);
    EXPECT_EQ(p.uniform("uNope"), -1);
    std::vector<float> data(64, 1.0f);
    Buffer b(data.size() * sizeof(float), data.data());
    const float offset[4] = {0.25f, 0, 0, 0};
    Buffer block(sizeof offset, offset);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, b.id());
    glBindBufferBase(GL_UNIFORM_BUFFER, 0, block.id());
    p.set("uScale", 3.0f);
    p.set("uSize", glm::ivec2(2, 5));
    glUseProgram(p.id());
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    b.download(data.data(), data.size() * sizeof(float));
    context.check("uniforms");
    EXPECT_EQ(data[7], 3.0f + 0.25f + 2.0f);
}
