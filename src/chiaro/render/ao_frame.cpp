#include "chiaro/render/ao_frame.h"

#include "chiaro/core/error.h"
#include "chiaro/gpu/transfer.h"

#include <algorithm>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

namespace chiaro::render {

AoFrame::AoFrame(const RenderScene& scene) : m_scene(scene, /*materials=*/false) {
    m_graph.add(std::make_unique<GBufferPass>(m_scene.items()));
    // Every G-buffer target is read after the frame, by the SSAO passes under test.
    for (const char* name : kGBufferNames) m_graph.keep(name);
}

AoFrame::~AoFrame() = default;

void AoFrame::renderGBuffer(const Camera& camera, int guardBand) {
    camera.validate();
    if (guardBand < 0 || guardBand > 512)
        throw ParameterError("guard band", "must be within 0..512 pixels");
    m_graph.compile({camera.width, camera.height, guardBand}); // nothing when the size is the same
    const FrameContext f = frameContext(camera, guardBand, m_scene, 0.0f, true);
    m_graph.execute(f);
    m_view = f.view;
    m_projection = f.projection;
    m_guard = guardBand;
    m_width = camera.width;
    m_height = camera.height;
    m_rendered = true;
}

GBufferView AoFrame::gbuffer() const {
    if (!m_rendered) throw Error("AoFrame: render the G-buffer first");
    return GBufferPass::view(m_graph);
}

Image AoFrame::runAo(ScreenSpaceAoPass& pass, bool cut, gpu::GpuTimers* timers) {
    pass.run(gbuffer(), m_view, m_projection, cut, timers);
    return readCropped(pass.ao());
}

namespace {
/// `channels` (1: red, 3: RGB) of a rasterised texture from channel `first` on (RGBA), cropped
/// and flipped to row 0 at the top.
Image readCropped(const gpu::Texture2D& texture, int border, int width, int height, int channels,
                  int first = 0) {
    if (texture.width() != width + 2 * border || texture.height() != height + 2 * border)
        throw Error("readCropped: the texture's size does not match the crop");
    const int read = channels == 1 && first == 0 ? 1 : 4;
    const std::vector<float> v = gpu::readFloats(texture, read == 1 ? GL_RED : GL_RGBA, read);
    const std::size_t W = std::size_t(texture.width());
    Image out(width, height, channels);
    for (int y = 0; y < height; ++y) {
        const std::size_t src = std::size_t(texture.height() - 1 - (y + border)); // GL rows
        for (int x = 0; x < width; ++x)
            for (int c = 0; c < channels; ++c)
                out.at(x, y, c) = v[(src * W + std::size_t(x + border)) * std::size_t(read) +
                                    std::size_t(first + c)];
    }
    return out;
}
} // namespace

Image readCroppedRed(const gpu::Texture2D& texture, int border, int width, int height) {
    return readCropped(texture, border, width, height, 1);
}

Image readCroppedRgb(const gpu::Texture2D& texture, int border, int width, int height) {
    return readCropped(texture, border, width, height, 3);
}

Image readCroppedAlpha(const gpu::Texture2D& texture, int border, int width, int height) {
    return readCropped(texture, border, width, height, 1, 3);
}

Image readCroppedChannel(const gpu::Texture2D& texture, int channel, int border, int width,
                         int height) {
    if (channel < 0 || channel > 3) throw Error("readCroppedChannel: channel 0..3");
    return readCropped(texture, border, width, height, 1, channel);
}

Image AoFrame::readCropped(const gpu::Texture2D& texture) const {
    return readCroppedRed(texture, m_guard, m_width, m_height);
}

} // namespace chiaro::render
