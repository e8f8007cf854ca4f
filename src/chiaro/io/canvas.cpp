#include "chiaro/io/canvas.h"

#include "chiaro/core/parallel.h"
#include "chiaro/io/oiio_loader.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <glm/common.hpp>

namespace chiaro {

namespace {
constexpr const char* kFont = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
}

Canvas::Canvas(int width, int height, glm::vec3 background) : m_image(width, height, 3) {
    fillRect(0, 0, width, height, background);
}

bool Canvas::hasFont() const {
    return std::filesystem::exists(kFont);
}

void Canvas::fillRect(int x, int y, int w, int h, glm::vec3 c) {
    const int x0 = std::max(0, x), y0 = std::max(0, y);
    const int x1 = std::min(width(), x + w), y1 = std::min(height(), y + h);
    for (int yy = y0; yy < y1; ++yy)
        for (int xx = x0; xx < x1; ++xx) m_image.setRgb(xx, yy, c);
}

void Canvas::line(float x0, float y0, float x1, float y1, glm::vec3 c, float width) {
    const float r = width * 0.5f + 1.0f;
    const int bx0 = std::max(0, int(std::floor(std::min(x0, x1) - r)));
    const int bx1 = std::min(this->width() - 1, int(std::ceil(std::max(x0, x1) + r)));
    const int by0 = std::max(0, int(std::floor(std::min(y0, y1) - r)));
    const int by1 = std::min(height() - 1, int(std::ceil(std::max(y0, y1) + r)));
    const float dx = x1 - x0, dy = y1 - y0, len2 = std::max(dx * dx + dy * dy, 1e-12f);
    for (int y = by0; y <= by1; ++y)
        for (int x = bx0; x <= bx1; ++x) {
            const float px = float(x) + 0.5f, py = float(y) + 0.5f;
            const float t = std::clamp(((px - x0) * dx + (py - y0) * dy) / len2, 0.0f, 1.0f);
            const float ex = px - (x0 + t * dx), ey = py - (y0 + t * dy);
            const float d = std::sqrt(ex * ex + ey * ey);
            const float coverage = std::clamp(width * 0.5f + 0.5f - d, 0.0f, 1.0f);
            if (coverage > 0) m_image.setRgb(x, y, glm::mix(m_image.rgb(x, y), c, coverage));
        }
}

void Canvas::text(int x, int y, const std::string& s, glm::vec3 c, int size) {
    if (!hasFont() || s.empty()) return;
    // OpenImageIO asserts (aborts) on text that starts outside the image: clip it here.
    if (x < 0 || x >= width() || y < 0 || y - size >= height()) return;
    const float colour[3] = {c.x, c.y, c.z};
    // A glyph that cannot be drawn leaves the figure without it, as a missing font does.
    std::string ignored;
    oiioPlugin().renderText(m_image.data(), width(), height(), x, y, s.c_str(), size, kFont, colour,
                            &ignored);
}

void Canvas::paste(const Image& img, int x, int y, int w, int h) {
    if (img.empty() || w <= 0 || h <= 0) return;
    const double scale = std::min(double(w) / img.width(), double(h) / img.height());
    const int tw = std::max(1, int(img.width() * scale)),
              th = std::max(1, int(img.height() * scale));
    const int ox = x + (w - tw) / 2, oy = y + (h - th) / 2;
    // Box filter over the source footprint of each target pixel (a downscale, mostly).
    parallelRows(th, [&](int r0, int r1) {
        for (int ty = r0; ty < r1; ++ty) {
            const int sy0 = int(ty / scale), sy1 = std::max(sy0 + 1, int((ty + 1) / scale));
            for (int tx = 0; tx < tw; ++tx) {
                const int sx0 = int(tx / scale), sx1 = std::max(sx0 + 1, int((tx + 1) / scale));
                glm::vec3 sum(0);
                int n = 0;
                for (int sy = sy0; sy < std::min(sy1, img.height()); ++sy)
                    for (int sx = sx0; sx < std::min(sx1, img.width()); ++sx)
                        sum += img.rgb(sx, sy), ++n;
                const int px = ox + tx, py = oy + ty;
                if (n && px >= 0 && py >= 0 && px < width() && py < height())
                    m_image.setRgb(px, py, sum / float(n));
            }
        }
    });
}

} // namespace chiaro
