#include "chiaro/render/graph.h"

#include "chiaro/core/error.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <sstream>

namespace chiaro::render {

namespace {

struct Resource {
    std::string name;
    bool isBuffer = false;
    bool declared = false; // produced by some pass (else only read so far)
    TextureDesc texture;
    BufferDesc buffer;
    Lifetime lifetime = Lifetime::Transient;
    const gpu::Texture2D* published = nullptr;
    const gpu::Buffer* publishedBuffer = nullptr;
    bool kept = false;
    int producer = -1;
    std::vector<int> readers;
    int physical = -1; // index into Impl::textures or Impl::buffers
};

const char* formatName(GLenum f) {
    switch (f) {
    case GL_RGBA8:
        return "RGBA8";
    case GL_RGBA16F:
        return "RGBA16F";
    case GL_RGBA32F:
        return "RGBA32F";
    case GL_R11F_G11F_B10F:
        return "R11F_G11F_B10F";
    case GL_R32UI:
        return "R32UI";
    case GL_R16F:
        return "R16F";
    case GL_R32F:
        return "R32F";
    case GL_RG16F:
        return "RG16F";
    case GL_RG16_SNORM:
        return "RG16_SNORM";
    case GL_R8:
        return "R8";
    case GL_DEPTH_COMPONENT32F:
        return "DEPTH32F";
    default:
        return "texture";
    }
}

} // namespace

struct FrameGraph::Impl {
    std::vector<std::unique_ptr<RenderPass>> passes;
    std::vector<std::string> passNames;
    std::vector<Resource> resources;
    std::map<std::string, int, std::less<>> byName;
    std::vector<int> order; // pass indices in execution order
    std::vector<gpu::Texture2D> textures;
    std::vector<gpu::Buffer> buffers;
    std::vector<std::string> keepNames;
    bool keepAll = false;
    FrameSize size;
    bool compiled = false;
    int frameIndex = 0;
    gpu::GpuTimers timers;

    int resource(std::string_view name) {
        if (auto it = byName.find(name); it != byName.end()) return it->second;
        Resource r;
        r.name = std::string(name);
        resources.push_back(std::move(r));
        const int index = int(resources.size()) - 1;
        byName.emplace(std::string(name), index);
        return index;
    }

    int produce(int pass, std::string name) {
        const int index = resource(name);
        Resource& r = resources[std::size_t(index)];
        if (r.declared)
            throw Error(fmt::format("frame graph: '{}' is produced by both '{}' and '{}'", name,
                                    passNames[std::size_t(r.producer)],
                                    passNames[std::size_t(pass)]));
        r.declared = true;
        r.producer = pass;
        return index;
    }

    const Resource& find(std::string_view name) const {
        auto it = byName.find(name);
        if (it == byName.end() || !resources[std::size_t(it->second)].declared)
            throw Error(fmt::format("frame graph: no resource named '{}'", name));
        return resources[std::size_t(it->second)];
    }

    glm::ivec2 textureSize(const TextureDesc& d) const {
        glm::ivec2 s{0, 0};
        switch (d.extent) {
        case Extent::Output:
            s = {size.width, size.height};
            break;
        case Extent::Padded:
            s = {size.paddedWidth(), size.paddedHeight()};
            break;
        case Extent::Fixed:
            s = {d.width, d.height};
            break;
        }
        const int div = std::max(d.divisor, 1);
        return {std::max(1, (s.x + div - 1) / div), std::max(1, (s.y + div - 1) / div)};
    }

    void sort() {
        // Kahn's algorithm; among ready passes the earliest added runs first.
        const std::size_t n = passes.size();
        std::vector<std::vector<int>> next(n);
        std::vector<int> incoming(n, 0);
        for (const Resource& r : resources)
            for (int reader : r.readers)
                if (reader != r.producer) {
                    next[std::size_t(r.producer)].push_back(reader);
                    ++incoming[std::size_t(reader)];
                }
        order.clear();
        std::vector<bool> done(n, false);
        while (order.size() < n) {
            int pick = -1;
            for (std::size_t i = 0; i < n && pick < 0; ++i)
                if (!done[i] && incoming[i] == 0) pick = int(i);
            if (pick < 0) {
                std::string names;
                for (std::size_t i = 0; i < n; ++i)
                    if (!done[i]) names += (names.empty() ? "" : ", ") + passNames[i];
                throw Error(fmt::format("frame graph: the passes {} depend on each other (a cycle)",
                                        names));
            }
            done[std::size_t(pick)] = true;
            order.push_back(pick);
            for (int m : next[std::size_t(pick)]) --incoming[std::size_t(m)];
        }
    }

    void allocate() {
        textures.clear();
        buffers.clear();
        std::vector<int> position(passes.size());
        for (std::size_t i = 0; i < order.size(); ++i) position[std::size_t(order[i])] = int(i);
        // Transient textures in order of first use; each takes a free texture of its
        // description (free: its last reader ran before this one's producer) or a new one.
        std::vector<int> textureOrder;
        for (std::size_t i = 0; i < resources.size(); ++i)
            if (!resources[i].isBuffer && !resources[i].published) textureOrder.push_back(int(i));
        std::stable_sort(textureOrder.begin(), textureOrder.end(), [&](int a, int b) {
            return position[std::size_t(resources[std::size_t(a)].producer)] <
                   position[std::size_t(resources[std::size_t(b)].producer)];
        });
        struct Physical {
            TextureDesc desc;
            glm::ivec2 size;
            int levels;
            int freeAfter; // position of its last use; INT_MAX: never shared
        };
        std::vector<Physical> physical;
        for (int index : textureOrder) {
            Resource& r = resources[std::size_t(index)];
            const glm::ivec2 s = textureSize(r.texture);
            const int levels = std::clamp(r.texture.levels, 1, gpu::fullMipLevels(s.x, s.y));
            const int first = position[std::size_t(r.producer)];
            int last = first;
            for (int reader : r.readers) last = std::max(last, position[std::size_t(reader)]);
            const bool shareable = r.lifetime == Lifetime::Transient && !r.kept;
            int slot = -1;
            if (shareable)
                for (std::size_t p = 0; p < physical.size() && slot < 0; ++p)
                    if (physical[p].desc.format == r.texture.format && physical[p].size == s &&
                        physical[p].levels == levels && physical[p].freeAfter < first)
                        slot = int(p);
            if (slot < 0) {
                physical.push_back({r.texture, s, levels, 0});
                slot = int(physical.size()) - 1;
            }
            physical[std::size_t(slot)].freeAfter = shareable ? last : INT32_MAX;
            r.physical = slot;
        }
        // Refused before anything is allocated: a side past the GL limit (the framebuffer
        // would be incomplete) or more bytes than the GPU (or, for llvmpipe, the machine) has.
        glm::ivec2 largest(0);
        double bytes = 0;
        for (const Physical& p : physical) {
            largest = glm::max(largest, p.size);
            bytes += double(gpu::texelBytes(p.desc.format)) * p.size.x * p.size.y *
                     (p.levels > 1 ? 4.0 / 3.0 : 1.0);
        }
        checkFrameFits(size, largest.x, largest.y, bytes);
        for (const Physical& p : physical)
            textures.emplace_back(p.desc.format, p.size.x, p.size.y, p.levels);
        for (Resource& r : resources)
            if (r.isBuffer && !r.publishedBuffer) {
                buffers.emplace_back(r.buffer.bytes);
                // Zeroed, so that state buffers start from a known value.
                glClearNamedBufferData(buffers.back().id(), GL_R8, GL_RED, GL_UNSIGNED_BYTE,
                                       nullptr);
                r.physical = int(buffers.size()) - 1;
            }
    }
};

// --- PassBuilder -------------------------------------------------------------------------

ResourceId PassBuilder::createTexture(std::string name, const TextureDesc& desc,
                                      Lifetime lifetime) {
    if (desc.extent == Extent::Fixed && (desc.width < 1 || desc.height < 1))
        throw Error(fmt::format("frame graph: '{}' is fixed-size but has no size", name));
    const int index = m_graph.m->produce(m_pass, std::move(name));
    Resource& r = m_graph.m->resources[std::size_t(index)];
    r.texture = desc;
    r.lifetime = lifetime;
    return {index};
}

ResourceId PassBuilder::createBuffer(std::string name, const BufferDesc& desc, Lifetime lifetime) {
    const int index = m_graph.m->produce(m_pass, std::move(name));
    Resource& r = m_graph.m->resources[std::size_t(index)];
    r.isBuffer = true;
    r.buffer = desc;
    r.lifetime = lifetime;
    return {index};
}

ResourceId PassBuilder::publishTexture(std::string name, const gpu::Texture2D& texture) {
    const int index = m_graph.m->produce(m_pass, std::move(name));
    Resource& r = m_graph.m->resources[std::size_t(index)];
    r.published = &texture;
    r.texture.format = texture.format();
    r.texture.extent = Extent::Fixed;
    r.texture.width = texture.width();
    r.texture.height = texture.height();
    r.lifetime = Lifetime::Persistent;
    return {index};
}

ResourceId PassBuilder::publishBuffer(std::string name, const gpu::Buffer& buffer) {
    const int index = m_graph.m->produce(m_pass, std::move(name));
    Resource& r = m_graph.m->resources[std::size_t(index)];
    r.isBuffer = true;
    r.publishedBuffer = &buffer;
    r.buffer.bytes = buffer.size();
    r.lifetime = Lifetime::Persistent;
    return {index};
}

ResourceId PassBuilder::read(std::string name) {
    const int index = m_graph.m->resource(name);
    m_graph.m->resources[std::size_t(index)].readers.push_back(m_pass);
    return {index};
}

const FrameSize& PassBuilder::frameSize() const {
    return m_graph.m->size;
}

// --- PassContext -------------------------------------------------------------------------

const FrameSize& PassContext::frameSize() const {
    return m_graph.m->size;
}

const gpu::Texture2D& PassContext::texture(ResourceId id) const {
    const auto& impl = *m_graph.m;
    const Resource& r = impl.resources.at(std::size_t(id.index));
    if (r.isBuffer) throw Error(fmt::format("frame graph: '{}' is a buffer", r.name));
    return r.published ? *r.published : impl.textures[std::size_t(r.physical)];
}

const gpu::Buffer& PassContext::buffer(ResourceId id) const {
    const auto& impl = *m_graph.m;
    const Resource& r = impl.resources.at(std::size_t(id.index));
    if (!r.isBuffer) throw Error(fmt::format("frame graph: '{}' is a texture", r.name));
    return r.publishedBuffer ? *r.publishedBuffer : impl.buffers[std::size_t(r.physical)];
}

gpu::GpuTimers& PassContext::timers() const {
    return m_graph.m->timers;
}

// --- FrameGraph --------------------------------------------------------------------------

FrameGraph::FrameGraph() : m(std::make_unique<Impl>()) {}
FrameGraph::~FrameGraph() = default;

void FrameGraph::addPass(std::unique_ptr<RenderPass> pass) {
    if (!pass) throw Error("frame graph: null pass");
    m->passNames.push_back(pass->name());
    m->passes.push_back(std::move(pass));
    m->compiled = false;
}

void FrameGraph::keep(std::string_view name) {
    m->keepNames.emplace_back(name);
    m->compiled = false;
}

void FrameGraph::keepAll() {
    m->keepAll = true;
    m->compiled = false;
}

void FrameGraph::compile(const FrameSize& size) {
    if (m->compiled && size == m->size) return;
    if (size.width < 1 || size.height < 1 || size.guardBand < 0)
        throw Error(fmt::format("frame graph: bad frame size {}x{}", size.width, size.height));
    m->compiled = false; // until every step below has succeeded
    m->size = size;
    m->resources.clear();
    m->byName.clear();
    for (std::size_t i = 0; i < m->passes.size(); ++i) {
        PassBuilder builder(*this, int(i));
        m->passes[i]->declare(builder);
    }
    for (const Resource& r : m->resources)
        if (!r.declared)
            throw Error(fmt::format("frame graph: '{}' reads '{}', which no pass produces",
                                    m->passNames[std::size_t(r.readers.front())], r.name));
    for (const std::string& k : m->keepNames) {
        m->find(k); // throws when nothing produces it
        m->resources[std::size_t(m->byName.find(k)->second)].kept = true;
    }
    if (m->keepAll)
        for (Resource& r : m->resources) r.kept = true;
    m->sort();
    m->allocate();
    m->compiled = true;
}

void FrameGraph::execute(const FrameContext& frame) {
    if (!m->compiled) throw Error("frame graph: execute() before compile()");
    FrameContext f = frame;
    f.index = m->frameIndex;
    const PassContext context(*this, f);
    for (int i : m->order) {
        gpu::ScopedGpuTimer timer(m->timers, m->passNames[std::size_t(i)]);
        m->passes[std::size_t(i)]->execute(context);
    }
    m->timers.endFrame();
    ++m->frameIndex;
}

void checkFrameFits(const FrameSize& size, int width, int height, double bytes) {
    GLint maxSide = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &maxSide);
    if (width > maxSide || height > maxSide)
        throw UsageError(fmt::format("a {}x{} render target is more than this GPU's limit of {} "
                                     "pixels per side (GL_MAX_TEXTURE_SIZE); render smaller",
                                     width, height, maxSide));
    const double budget = double(gpu::textureMemoryBudget());
    if (bytes > budget)
        throw UsageError(fmt::format("the {}x{} frame's render targets need {:.1f} GiB, more than "
                                     "the {:.1f} GiB this GPU can give them; render smaller",
                                     size.width, size.height, bytes / double(1 << 30),
                                     budget / double(1 << 30)));
}

const gpu::Texture2D& FrameGraph::texture(std::string_view name) const {
    const Resource& r = m->find(name);
    if (r.isBuffer) throw Error(fmt::format("frame graph: '{}' is a buffer", name));
    if (!m->compiled) throw Error("frame graph: not compiled");
    if (r.lifetime == Lifetime::Transient && !r.kept && !r.published)
        throw Error(fmt::format("frame graph: '{}' is transient (its memory is reused within the "
                                "frame); keep() it to read it after the frame",
                                name));
    return r.published ? *r.published : m->textures[std::size_t(r.physical)];
}

const gpu::Buffer& FrameGraph::buffer(std::string_view name) const {
    const Resource& r = m->find(name);
    if (!r.isBuffer) throw Error(fmt::format("frame graph: '{}' is a texture", name));
    if (!m->compiled) throw Error("frame graph: not compiled");
    return r.publishedBuffer ? *r.publishedBuffer : m->buffers[std::size_t(r.physical)];
}

bool FrameGraph::has(std::string_view name) const {
    auto it = m->byName.find(name);
    return it != m->byName.end() && m->resources[std::size_t(it->second)].declared;
}

std::vector<std::string> FrameGraph::passOrder() const {
    std::vector<std::string> out;
    for (int i : m->order) out.push_back(m->passNames[std::size_t(i)]);
    return out;
}

std::vector<std::string> FrameGraph::resourceNames() const {
    std::vector<std::string> out;
    for (const Resource& r : m->resources) out.push_back(r.name);
    return out;
}

bool FrameGraph::shareMemory(std::string_view a, std::string_view b) const {
    const Resource &ra = m->find(a), &rb = m->find(b);
    if (ra.isBuffer || rb.isBuffer || ra.published || rb.published) return false;
    return ra.physical == rb.physical;
}

int FrameGraph::allocatedTextures() const {
    return int(m->textures.size());
}

std::string FrameGraph::dot() const {
    std::ostringstream s;
    s << "digraph frame {\n  rankdir=LR;\n  node [fontname=\"Helvetica\", fontsize=10];\n";
    for (std::size_t k = 0; k < m->order.size(); ++k) {
        const int i = m->order[k];
        s << fmt::format("  p{} [shape=box, style=\"rounded,filled\", fillcolor=\"#dde8f5\", "
                         "label=\"{}. {}\"];\n",
                         i, k + 1, m->passNames[std::size_t(i)]);
    }
    for (std::size_t i = 0; i < m->resources.size(); ++i) {
        const Resource& r = m->resources[i];
        std::string what;
        if (r.isBuffer) {
            what = fmt::format("buffer {} B", r.buffer.bytes);
        } else {
            const glm::ivec2 sz = m->textureSize(r.texture);
            what = fmt::format("{} {}x{}", formatName(r.texture.format), sz.x, sz.y);
            if (r.texture.levels > 1) what += fmt::format(" +mips");
        }
        std::string shares;
        if (!r.isBuffer && !r.published)
            for (std::size_t k = 0; k < i; ++k) {
                const Resource& o = m->resources[k];
                if (!o.isBuffer && !o.published && o.physical == r.physical)
                    shares = fmt::format(", shares {}", o.name);
            }
        const char* life = r.published || r.publishedBuffer     ? "owned by the pass"
                           : r.lifetime == Lifetime::Persistent ? "persistent"
                           : r.kept                             ? "kept"
                                                                : "transient";
        s << fmt::format("  r{} [shape=ellipse, style={}, label=\"{}\\n{}\\n{}\"];\n", i,
                         r.lifetime == Lifetime::Transient && !r.kept ? "solid" : "bold", r.name,
                         what, std::string(life) + shares);
        s << fmt::format("  p{} -> r{};\n", r.producer, i);
        for (int reader : r.readers) s << fmt::format("  r{} -> p{};\n", i, reader);
    }
    s << "}\n";
    return s.str();
}

std::vector<gpu::GpuTimers::Entry> FrameGraph::passTimes() {
    m->timers.finish();
    return m->timers.entries();
}

gpu::GpuTimers& FrameGraph::timers() {
    return m->timers;
}

const FrameSize& FrameGraph::frameSize() const {
    return m->size;
}

} // namespace chiaro::render
