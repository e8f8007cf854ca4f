#pragma once
// Moving pixels between chiaro::Image and GL textures (tests, read-back of final frames).
// Uploads keep image row 0 as texture row 0. Textures a rasteriser drew have row 0 at the
// bottom: read those with flipRows so the image's row 0 is the top.
#include "chiaro/core/image.h"
#include "chiaro/gpu/gl.h"

#include <cstdint>
#include <vector>

namespace chiaro::gpu {

/// Uploads an RGB(A) image to an RGBA32F texture; texture row 0 is image row 0.
Texture2D uploadImage(const Image& image);
/// Reads an RGBA8 texture back as packed RGBA bytes, texture row 0 first.
std::vector<std::uint8_t> readRgba8(const Texture2D& texture);
/// The same, 16 bits per channel (an RGBA16 texture).
std::vector<std::uint16_t> readRgba16(const Texture2D& texture);
/// Reads `components` floats per texel in `format` (GL_RGBA, GL_RG, GL_RED,
/// GL_DEPTH_COMPONENT) of MIP `level` (max(1, size >> level) per side), texture row 0 first.
std::vector<float> readFloats(const Texture2D& texture, GLenum format, int components,
                              int level = 0);
/// A float texture as an RGB image; `flipRows` for rasterised targets.
Image readImage(const Texture2D& texture, bool flipRows);
/// The texels of an R32UI texture (level 0), rows bottom first as GL stores them.
std::vector<std::uint32_t> readR32ui(const Texture2D& texture);

} // namespace chiaro::gpu
