// The frame graph on its own: ordering from declarations, refusals of malformed graphs,
// allocation once with aliasing of transient textures, inspection, timing and the diagram.
#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/gpu/gl.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/render/graph.h"

#include <gtest/gtest.h>

using namespace chiaro;
using namespace chiaro::render;

namespace {

/// A pass that reads some names and creates others; execute() clears each product to one
/// more than the sum of the values it read, so the order (and any wrong sharing of memory)
/// is visible in the data.
class TestPass final : public RenderPass {
  public:
    TestPass(std::string name, std::vector<std::string> reads, std::vector<std::string> writes,
             Lifetime lifetime = Lifetime::Transient, GLenum format = GL_R32F)
        : m_name(std::move(name)), m_readNames(std::move(reads)), m_writeNames(std::move(writes)),
          m_lifetime(lifetime), m_format(format) {}
    std::string name() const override { return m_name; }
    void declare(PassBuilder& b) override {
        m_reads.clear();
        m_writes.clear();
        for (const auto& r : m_readNames) m_reads.push_back(b.read(r));
        for (const auto& w : m_writeNames)
            m_writes.push_back(b.createTexture(w, {m_format, Extent::Output, 1}, m_lifetime));
    }
    void execute(const PassContext& ctx) override {
        float value = 1;
        for (ResourceId r : m_reads) {
            float v = 0;
            glGetTextureSubImage(ctx.texture(r).id(), 0, 0, 0, 0, 1, 1, 1, GL_RED, GL_FLOAT,
                                 sizeof(v), &v);
            value += v;
        }
        for (ResourceId w : m_writes)
            glClearTexImage(ctx.texture(w).id(), 0, GL_RED, GL_FLOAT, &value);
        ++executed;
    }
    int executed = 0;

  private:
    std::string m_name;
    std::vector<std::string> m_readNames, m_writeNames;
    std::vector<ResourceId> m_reads, m_writes;
    Lifetime m_lifetime;
    GLenum m_format;
};

std::unique_ptr<TestPass> pass(std::string name, std::vector<std::string> reads,
                               std::vector<std::string> writes,
                               Lifetime lifetime = Lifetime::Transient) {
    return std::make_unique<TestPass>(std::move(name), std::move(reads), std::move(writes),
                                      lifetime);
}

float firstTexel(const gpu::Texture2D& t) {
    return gpu::readFloats(t, GL_RED, 1).front();
}

} // namespace

TEST(FrameGraph, OrdersPassesFromTheirDeclarations) {
    gpu::EglContext context;
    FrameGraph g;
    // Added in reverse: the graph must sort them (c reads b reads a).
    g.add(pass("c", {"b.out"}, {"c.out"}));
    g.add(pass("b", {"a.out"}, {"b.out"}));
    g.add(pass("a", {}, {"a.out"}));
    g.add(pass("independent", {}, {"x"}));
    g.keep("c.out");
    g.compile({16, 8});
    const std::vector<std::string> order = g.passOrder();
    ASSERT_EQ(order.size(), 4u);
    // Kahn's order with ties broken by the order of addition.
    EXPECT_EQ(order, (std::vector<std::string>{"a", "b", "c", "independent"}));
    g.execute({});
    context.check("graph");
    EXPECT_EQ(firstTexel(g.texture("c.out")), 3.0f); // a = 1, b = 2, c = 3
    EXPECT_EQ(g.texture("c.out").width(), 16);
    EXPECT_EQ(g.texture("c.out").height(), 8);
}

TEST(FrameGraph, RefusesMalformedGraphs) {
    gpu::EglContext context;
    {
        FrameGraph g;
        g.add(pass("reader", {"nobody"}, {"r"}));
        try {
            g.compile({8, 8});
            FAIL() << "a read of an unproduced resource compiled";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("'nobody'"), std::string::npos) << e.what();
        }
    }
    {
        FrameGraph g;
        g.add(pass("one", {}, {"same"}));
        g.add(pass("two", {}, {"same"}));
        EXPECT_THROW(g.compile({8, 8}), Error);
    }
    {
        FrameGraph g;
        g.add(pass("p", {"q.out"}, {"p.out"}));
        g.add(pass("q", {"p.out"}, {"q.out"}));
        try {
            g.compile({8, 8});
            FAIL() << "a cycle compiled";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("cycle"), std::string::npos) << e.what();
        }
    }
    {
        FrameGraph g;
        g.add(pass("a", {}, {"a.out"}));
        EXPECT_THROW(g.execute({}), Error); // not compiled
        g.keep("missing");
        EXPECT_THROW(g.compile({8, 8}), Error); // keep() of a name nobody produces
        EXPECT_THROW(g.execute({}), Error) << "a failed compile leaves the graph uncompiled";
        EXPECT_THROW(g.compile({8, 8}), Error) << "and compiling again tries again";
    }
}

TEST(FrameGraph, TransientTexturesShareMemoryWhenTheirLifetimesDoNotOverlap) {
    gpu::EglContext context;
    FrameGraph g;
    // a.out lives a..b, b.out b..c, c.out c..d: a.out and c.out can share (b.out overlaps
    // both). d.out is kept, so it is never shared.
    g.add(pass("a", {}, {"a.out"}));
    g.add(pass("b", {"a.out"}, {"b.out"}));
    g.add(pass("c", {"b.out"}, {"c.out"}));
    g.add(pass("d", {"c.out"}, {"d.out"}));
    g.keep("d.out");
    g.compile({8, 8});
    EXPECT_EQ(g.allocatedTextures(), 3);
    EXPECT_TRUE(g.shareMemory("a.out", "c.out"));
    EXPECT_FALSE(g.shareMemory("b.out", "a.out"));
    EXPECT_FALSE(g.shareMemory("d.out", "b.out"));
    EXPECT_THROW(g.texture("a.out"), Error)
        << "a transient texture is not readable after the frame";
    g.execute({});
    EXPECT_EQ(firstTexel(g.texture("d.out")), 4.0f);

    // A diamond: d reads b.out and c.out, so b.out lives until d. Were c.out given b.out's
    // memory, c would overwrite b.out (2) with its own 3 and d would read 3 + 3 + 1 = 7
    // instead of 2 + 3 + 1 = 6.
    FrameGraph diamond;
    diamond.add(pass("a", {}, {"a.out"}));
    diamond.add(pass("b", {"a.out"}, {"b.out"}));
    diamond.add(pass("c", {"b.out"}, {"c.out"}));
    diamond.add(pass("d", {"c.out", "b.out"}, {"d.out"}));
    diamond.keep("d.out");
    diamond.compile({8, 8});
    EXPECT_TRUE(diamond.shareMemory("a.out", "c.out"));
    EXPECT_FALSE(diamond.shareMemory("b.out", "c.out"));
    diamond.execute({});
    EXPECT_EQ(firstTexel(diamond.texture("d.out")), 6.0f);

    // Persistent resources are never shared.
    FrameGraph p;
    p.add(pass("a", {}, {"a.out"}, Lifetime::Persistent));
    p.add(pass("b", {"a.out"}, {"b.out"}));
    p.add(pass("c", {"b.out"}, {"c.out"}));
    p.compile({8, 8});
    EXPECT_EQ(p.allocatedTextures(), 3);
}

TEST(FrameGraph, AllocatesOncePerSizeAndNothingPerFrame) {
    gpu::EglContext context;
    FrameGraph g;
    g.add(pass("a", {}, {"a.out"}));
    g.add(pass("b", {"a.out"}, {"b.out"}));
    g.keep("b.out");
    g.compile({32, 16});
    g.execute({}); // the timers create their queries on the first frame
    const std::uint64_t before = gpu::glObjectsCreated();
    for (int i = 0; i < 10; ++i) g.execute({});
    EXPECT_EQ(gpu::glObjectsCreated(), before);
    g.compile({32, 16}); // same size: nothing
    EXPECT_EQ(gpu::glObjectsCreated(), before);
    g.compile({64, 32}); // another size: re-allocated
    EXPECT_EQ(g.texture("b.out").width(), 64);
    g.execute({});
    EXPECT_EQ(firstTexel(g.texture("b.out")), 2.0f);
    context.check("graph");
}

TEST(FrameGraph, TimesEveryPassAndDrawsItself) {
    gpu::EglContext context;
    FrameGraph g;
    g.add(pass("first", {}, {"first.out"}));
    g.add(pass("second", {"first.out"}, {"second.out"}));
    g.compile({8, 8});
    g.execute({});
    const auto times = g.passTimes();
    ASSERT_EQ(times.size(), 2u);
    EXPECT_EQ(times[0].name, "first");
    EXPECT_EQ(times[1].name, "second");
    EXPECT_EQ(times[0].depth, 0);
    const std::string dot = g.dot();
    EXPECT_NE(dot.find("digraph"), std::string::npos);
    EXPECT_NE(dot.find("first.out"), std::string::npos);
    EXPECT_NE(dot.find("R32F 8x8"), std::string::npos);
    EXPECT_NE(dot.find("1. first"), std::string::npos);
}

// A frame too large for the GPU is refused in one line before anything is allocated: a side
// past GL_MAX_TEXTURE_SIZE, or more bytes than the memory budget.
TEST(FrameGraph, RefusesFramesPastTheGpusLimits) {
    gpu::EglContext context;
    GLint maxSide = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSide);
    const FrameSize size{maxSide + 1, 16, 0};
    try {
        checkFrameFits(size, maxSide + 1, 16, 1.0);
        ADD_FAILURE() << "accepted a side past the limit";
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find("GL_MAX_TEXTURE_SIZE"), std::string::npos);
    }
    const double budget = double(gpu::textureMemoryBudget());
    EXPECT_GT(budget, double(1 << 26)); // 64 MiB: any machine that runs the tests
    try {
        checkFrameFits({1024, 1024, 0}, 1024, 1024, 2 * budget);
        ADD_FAILURE() << "accepted more bytes than the budget";
    } catch (const UsageError& e) {
        EXPECT_NE(std::string(e.what()).find("render smaller"), std::string::npos);
    }
    EXPECT_NO_THROW(checkFrameFits({1024, 1024, 0}, 1024, 1024, budget / 2));
    EXPECT_EQ(gpu::texelBytes(GL_RGBA16F), 8);
    EXPECT_EQ(gpu::texelBytes(GL_R11F_G11F_B10F), 4);
}
