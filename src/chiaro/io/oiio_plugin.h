#pragma once
// The interface of libchiaro_oiio.so, the module that holds chiaro's use of OpenImageIO.
//
// Why a module: Debian's OpenImageIO pulls in ~260 shared libraries (ffmpeg, GDAL, DCMTK,
// OpenVDB, poppler …) whose symbol lookups cost 0.6–0.8 s at the start of every process
// that links it (a program linked with it alone and doing nothing takes that long on the
// 2-core VM). chiaro reads and writes PFM itself and loads the module with dlopen
// (oiio_loader.h) the first time it needs any other format or draws text, so a command on
// PFM (or one that needs no image at all: --help, --version) never pays for it.
//
// Only plain types cross the boundary: no exceptions, no chiaro types (the module does not
// link chiaro's libraries); errors come back as text, which the caller turns into IoError.
#include <cstdint>
#include <string>
#include <vector>

namespace chiaro::oiio_plugin {

inline constexpr int kVersion = 1;

/// What the file's header says (OpenImageIO's ImageSpec, the parts chiaro reports).
struct Header {
    std::string format; ///< OpenImageIO's format name: "hdr", "openexr", "png" …
    int width = 0, height = 0, depth = 1, channels = 0;
    std::string pixelType;   ///< "half", "float", "uint8" …
    std::string compression; ///< EXR/TIFF compression, if any
    bool tiled = false;
    float whiteLuminance = 0; ///< OpenEXR's attribute, cd/m² of RGB 1; 0 where absent
};

/// Pixel types of an encoded image.
enum class PixelType : int { Uint8 = 0, Uint16 = 1, Half = 2, Float = 3 };

/// How to encode: the format comes from the target name's extension.
struct WriteSpec {
    int width = 0, height = 0, channels = 0;
    PixelType stored = PixelType::Uint8; ///< in the file
    PixelType given = PixelType::Uint8;  ///< of `data`
    int pngCompression = 6;              ///< zlib level
    int jpegQuality = 95;
    bool srgb = true;                   ///< oiio:ColorSpace sRGB, else linear
    std::string exrCompression = "zip"; ///< EXR only
    float whiteLuminance = 0;           ///< EXR only; 0: no attribute
};

/// The module's functions. Each returns false (or null) with the reason in `error`.
struct Api {
    int version;
    /// Opens an image for reading and fills its header; null on failure.
    void* (*open)(const char* path, Header* header, std::string* error);
    /// Reads the first `channels` channels of every pixel as float into `dst`, pixel after
    /// pixel `pixelStride` floats apart, rows top to bottom.
    bool (*read)(void* handle, int channels, float* dst, int pixelStride, std::string* error);
    void (*close)(void* handle);
    /// Encodes `data` (spec.given, spec.channels per pixel, rows top to bottom) into `bytes`
    /// in the format of `target`'s extension (the file is not touched).
    bool (*encode)(const char* target, const WriteSpec* spec, const void* data,
                   std::vector<unsigned char>* bytes, std::string* error);
    /// Draws `text` into a float RGB raster, its baseline at (x, y), `size` pixels high.
    bool (*renderText)(float* rgb, int width, int height, int x, int y, const char* text, int size,
                       const char* font, const float* colour, std::string* error);
};

} // namespace chiaro::oiio_plugin

/// The module's one exported symbol.
extern "C" const chiaro::oiio_plugin::Api* chiaro_oiio_plugin_api();
