#pragma once
// libpng's own PNG writer with its defaults (every filter by its heuristic, Z_FILTERED,
// zlib level 6, one core): the peer that chiaro's writer (png_encode.cpp) is held to in
// its tests (file size) and in bench/ (speed). Not used by chiaro itself.
#include "chiaro/core/image.h"

#include <csetjmp>
#include <png.h>
#include <vector>

namespace chiaro {

/// The PNG file of `img` (8/16-bit, grey or RGB) as libpng writes it, without colour
/// chunks; empty if libpng failed.
inline std::vector<unsigned char> encodePngWithLibpng(const EncodedImage& img) {
    std::vector<unsigned char> out;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        return {};
    }
    png_set_write_fn(
        png, &out,
        [](png_structp p, png_bytep data, png_size_t n) {
            auto* o = static_cast<std::vector<unsigned char>*>(png_get_io_ptr(p));
            o->insert(o->end(), data, data + n);
        },
        nullptr);
    png_set_IHDR(png, info, png_uint_32(img.width), png_uint_32(img.height), img.bits,
                 img.channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 6);
    png_write_info(png, info);
    if (img.bits == 16) png_set_swap(png); // our samples are little-endian
    const std::size_t rowBytes =
        std::size_t(img.width) * std::size_t(img.channels) * std::size_t(img.bits / 8);
    auto* base = static_cast<png_bytep>(const_cast<void*>(img.data()));
    for (int y = 0; y < img.height; ++y) png_write_row(png, base + rowBytes * std::size_t(y));
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    return out;
}

} // namespace chiaro
