#pragma once
// A small raster canvas for the figures chiaro writes (contact sheets, plots): filled
// rectangles, anti-aliased lines, text and images pasted in. Colours are linear display
// RGB in [0,1]; write the canvas with writeImage() to get sRGB PNG.
//
// Text is drawn by OpenImageIO's module (FreeType; oiio_plugin.h) with DejaVu Sans, which
// install-deps.sh installs (fonts-dejavu-core); without the font, text is skipped and `hasFont()`
// says so.
#include "chiaro/core/image.h"

#include <glm/vec3.hpp>
#include <string>

namespace chiaro {

class Canvas {
  public:
    Canvas(int width, int height, glm::vec3 background);
    Image& image() { return m_image; }
    const Image& image() const { return m_image; }
    int width() const { return m_image.width(); }
    int height() const { return m_image.height(); }

    void fillRect(int x, int y, int w, int h, glm::vec3 colour);
    /// Line of the given width in pixels, anti-aliased by distance to the segment.
    void line(float x0, float y0, float x1, float y1, glm::vec3 colour, float width = 1.5f);
    /// Text with its baseline at (x, y), height `size` pixels; text that starts outside the
    /// canvas is not drawn (OpenImageIO would abort).
    void text(int x, int y, const std::string& s, glm::vec3 colour, int size = 16);
    /// Pastes `img` (display-linear RGB) scaled to fit w x h (box/bilinear), keeping its aspect.
    void paste(const Image& img, int x, int y, int w, int h);
    bool hasFont() const;

  private:
    Image m_image;
};

} // namespace chiaro
