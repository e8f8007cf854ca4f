#pragma once
// The frame graph: a frame is a list of passes over named resources.
//
// Each pass says once, in declare(), what it reads and what it produces — a texture (format,
// size relative to the frame, MIP levels) or a buffer (bytes) — and then executes every frame
// with those resources bound. From the declarations the graph
//   - orders the passes: a resource's readers run after its producer; independent passes keep
//     the order they were added in. Two producers of one name, a read of a name nobody
//     produces, or a cycle are refused when the graph is compiled (chiaro::Error naming them);
//   - allocates every texture and buffer once per frame size, when it is compiled. Transient
//     textures (read only within the frame) whose lifetimes do not overlap share one GL
//     texture when their descriptions are equal (aliasing); persistent ones (state carried
//     across frames, or kept for read-back and inspection) are never shared;
//   - times every pass with one scoped GPU timer ("gbuffer", "lighting" …; a pass may time
//     its stages inside that, e.g. "ao.estimate");
//   - exposes any resource by name for inspection (tests, `--dump`, the viewer) and draws
//     itself as a Graphviz diagram (`chiaro render --graph graph.dot`).
// A pass may also publish a texture it owns (a shadow map with its own sampler state, the
// output of an internal chain): the graph orders its readers the same way but does not
// allocate it.
//
// Executing a compiled graph allocates nothing (tests count GL object creations).
#include "chiaro/gpu/gl.h"
#include "chiaro/scene/camera.h"

#include <glm/mat4x4.hpp>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace chiaro::render {

/// The sizes a graph's textures are relative to: the output image, and the output enlarged by
/// a guard band on every side (the G-buffer for screen-space AO).
struct FrameSize {
    int width = 0, height = 0;
    int guardBand = 0; ///< pixels on every side of the padded extent
    int paddedWidth() const { return width + 2 * guardBand; }
    int paddedHeight() const { return height + 2 * guardBand; }
    bool operator==(const FrameSize&) const = default;
};

enum class Extent {
    Output, ///< the output image's size
    Padded, ///< the output plus the guard band on every side
    Fixed,  ///< TextureDesc::width × height (a shadow map, a lookup table)
};

/// A texture a pass produces. Size = the extent divided by `divisor` (rounded up).
struct TextureDesc {
    GLenum format = GL_RGBA16F;
    Extent extent = Extent::Output;
    int divisor = 1;
    int width = 0, height = 0; ///< Extent::Fixed only
    int levels = 1;            ///< MIP levels (clamped to the size's chain)
    bool operator==(const TextureDesc&) const = default;
};

struct BufferDesc {
    std::size_t bytes = 0;
};

enum class Lifetime {
    Transient,  ///< written and read within one frame: may share memory with others
    Persistent, ///< carried across frames, or read back after the frame: never shared
};

/// A handle to a declared resource, valid in the graph that declared it.
struct ResourceId {
    int index = -1;
    bool valid() const { return index >= 0; }
};

/// What every pass sees of the frame being rendered.
struct FrameContext {
    Camera camera;              ///< the output camera
    Camera paddedCamera;        ///< the same, widened by the guard band (the G-buffer's)
    glm::mat4 view{1.0f};       ///< of both cameras
    glm::mat4 projection{1.0f}; ///< of the padded camera
    float zNear = 0.01f, zFar = 100.0f;
    float dt = 0.0f; ///< seconds since the previous frame
    bool cut = true; ///< first frame or camera cut: reset temporal state
    int index = 0;   ///< frames executed by this graph before this one
};

class FrameGraph;

/// Given to RenderPass::declare: the pass's reads and products.
class PassBuilder {
  public:
    ResourceId createTexture(std::string name, const TextureDesc& desc,
                             Lifetime lifetime = Lifetime::Transient);
    ResourceId createBuffer(std::string name, const BufferDesc& desc,
                            Lifetime lifetime = Lifetime::Persistent);
    /// A texture the pass owns and keeps alive as long as the graph (not allocated by the graph).
    ResourceId publishTexture(std::string name, const gpu::Texture2D& texture);
    /// A buffer the pass owns (state it carries across frames, read back by tests).
    ResourceId publishBuffer(std::string name, const gpu::Buffer& buffer);
    ResourceId read(std::string name);
    const FrameSize& frameSize() const;

  private:
    friend class FrameGraph;
    PassBuilder(FrameGraph& graph, int pass) : m_graph(graph), m_pass(pass) {}
    FrameGraph& m_graph;
    int m_pass;
};

/// Given to RenderPass::execute: the frame and the pass's resources.
class PassContext {
  public:
    const FrameContext& frame() const { return m_frame; }
    const FrameSize& frameSize() const;
    const gpu::Texture2D& texture(ResourceId id) const;
    const gpu::Buffer& buffer(ResourceId id) const;
    /// Timers for a pass's stages, nested inside the pass's own ("ao.estimate" inside "ao").
    gpu::GpuTimers& timers() const;

  private:
    friend class FrameGraph;
    PassContext(const FrameGraph& graph, const FrameContext& frame)
        : m_graph(graph), m_frame(frame) {}
    const FrameGraph& m_graph;
    const FrameContext& m_frame;
};

/// A render pass: declare once, execute every frame. Parameters live in the pass (one struct
/// per pass, set at construction); execute() must not allocate GL objects.
class RenderPass {
  public:
    virtual ~RenderPass() = default;
    /// The pass's name: its timer, its node in the diagram, the prefix of its resources.
    virtual std::string name() const = 0;
    virtual void declare(PassBuilder& builder) = 0;
    virtual void execute(const PassContext& context) = 0;
};

class FrameGraph {
  public:
    FrameGraph();
    ~FrameGraph();
    FrameGraph(const FrameGraph&) = delete;
    FrameGraph& operator=(const FrameGraph&) = delete;

    /// Adds a pass (in any order: compile() sorts them) and returns it.
    template <class P>
    P& add(std::unique_ptr<P> pass) {
        P& ref = *pass;
        addPass(std::move(pass));
        return ref;
    }
    void addPass(std::unique_ptr<RenderPass> pass);

    /// Declares, orders and allocates for `size`. Throws chiaro::Error on a malformed graph.
    /// Calling it again with the same size does nothing; with another size it re-allocates.
    void compile(const FrameSize& size);
    /// Runs every pass in order. Needs compile().
    void execute(const FrameContext& frame);

    /// Marks a transient resource as kept after the frame (read back, inspected); call before
    /// compile().
    void keep(std::string_view name);
    /// keep() for every texture: all of them inspectable after the frame, none sharing memory.
    void keepAll();
    /// The resource named `name`: persistent, kept or published (throws chiaro::Error when
    /// there is none, it is a buffer, or it is transient and not kept: its memory may hold
    /// another resource by the end of the frame).
    const gpu::Texture2D& texture(std::string_view name) const;
    const gpu::Buffer& buffer(std::string_view name) const;
    bool has(std::string_view name) const;

    /// The passes in execution order.
    std::vector<std::string> passOrder() const;
    /// Resource names in declaration order.
    std::vector<std::string> resourceNames() const;
    /// Whether two textures were given the same memory.
    bool shareMemory(std::string_view a, std::string_view b) const;
    /// Distinct GL textures the graph allocated (less than the texture resources when some
    /// share memory).
    int allocatedTextures() const;
    /// The graph as Graphviz dot: passes as boxes, resources as ellipses (with format and
    /// size), edges from producer to resource to reader.
    std::string dot() const;

    /// GPU time of every pass (ms, as last measured), nested stages after their pass.
    std::vector<gpu::GpuTimers::Entry> passTimes();
    gpu::GpuTimers& timers();
    const FrameSize& frameSize() const;

  private:
    friend class PassBuilder;
    friend class PassContext;
    struct Impl;
    std::unique_ptr<Impl> m;
};

/// Refuses, before anything is allocated, a frame whose render targets cannot be: a target
/// of width × height past GL_MAX_TEXTURE_SIZE, or `bytes` in all past
/// gpu::textureMemoryBudget(). UsageError in one line that says the limit. compile() calls
/// it with the exact sum; the renderer, with an estimate, before its passes allocate.
void checkFrameFits(const FrameSize& size, int width, int height, double bytes);

} // namespace chiaro::render
