#include "chiaro/io/image_io.h"

#include "chiaro/core/error.h"
#include "chiaro/core/file_name.h"
#include "chiaro/core/parallel.h"
#include "chiaro/io/atomic_file.h"
#include "chiaro/io/avif.h"
#include "chiaro/io/png_chunks.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <vector>

namespace chiaro {

namespace fs = std::filesystem;

namespace {

// Checks the things OpenImageIO reports poorly (or not at all) before it opens the file.
void checkReadable(const fs::path& path) {
    std::error_code ec;
    const auto status = fs::status(path, ec);
    if (!fs::exists(status)) throw IoError(path.string(), "no such file");
    if (fs::is_directory(status)) throw IoError(path.string(), "is a folder, not an image");
    if (!fs::is_regular_file(status)) throw IoError(path.string(), "is not a regular file");
    if (fs::file_size(path, ec) == 0) throw IoError(path.string(), "file is empty");
}

std::string oiioError(const std::string& fallback) {
    std::string e = OIIO::geterror();
    if (e.empty()) e = fallback;
    // OpenImageIO messages can span lines; the tools promise one-line errors.
    std::replace(e.begin(), e.end(), '\n', ' ');
    return e;
}

// Product of the EXPOSURE= lines of a Radiance header (Radiance's getheader semantics).
double radianceExposure(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::string line;
    double exposure = 1.0;
    for (int lines = 0; lines < 256 && std::getline(in, line); ++lines) {
        if (line.empty() || line[0] == '-' || line[0] == '+') break; // end of header
        if (line.rfind("EXPOSURE=", 0) == 0) {
            const double v = std::atof(line.c_str() + 9);
            if (v > 0 && std::isfinite(v)) exposure *= v;
        }
    }
    return exposure;
}

ImageInfo infoFromSpec(const OIIO::ImageInput& input, const OIIO::ImageSpec& spec) {
    ImageInfo info;
    info.format = input.format_name();
    info.width = spec.width;
    info.height = spec.height;
    info.fileChannels = spec.nchannels;
    info.pixelType = spec.format.c_str();
    info.compression = spec.get_string_attribute("compression");
    info.tiled = spec.tile_width > 0;
    // OpenEXR's standard attribute: the luminance (cd/m²) of RGB (1, 1, 1).
    if (const OIIO::ParamValue* w = spec.find_attribute("whiteLuminance", OIIO::TypeDesc::FLOAT))
        if (const float v = w->get_float(); std::isfinite(v) && v > 0) info.whiteLuminance = v;
    return info;
}

std::unique_ptr<OIIO::ImageInput> openInput(const fs::path& path) {
    checkReadable(path);
    auto input = OIIO::ImageInput::open(path.string());
    if (!input) {
        const std::string e = oiioError("unknown error");
        if (e.find("format") != std::string::npos || e.find("not a") != std::string::npos)
            throw IoError(path.string(), "unsupported or unrecognised image format (" + e + ")");
        throw IoError(path.string(), "cannot open image: " + e);
    }
    return input;
}

} // namespace

ImageInfo readImageInfo(const fs::path& path) {
    auto input = openInput(path);
    ImageInfo info = infoFromSpec(*input, input->spec());
    if (info.format == "hdr") info.exposureHeader = radianceExposure(path);
    return info;
}

Image readImage(const fs::path& path, const ReadOptions& options, ImageInfo* infoOut) {
    auto input = openInput(path);
    const OIIO::ImageSpec& spec = input->spec();
    ImageInfo info = infoFromSpec(*input, spec);
    if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
        throw IoError(path.string(), fmt::format("invalid image size {}x{} with {} channels",
                                                 spec.width, spec.height, spec.nchannels));
    if (spec.depth > 1) throw IoError(path.string(), "volume images are not supported");
    const std::uint64_t pixels = std::uint64_t(spec.width) * std::uint64_t(spec.height);
    if (pixels > options.maxPixels)
        throw IoError(path.string(),
                      fmt::format("{}x{} = {} pixels exceeds the limit of {} (--max-pixels)",
                                  spec.width, spec.height, pixels, options.maxPixels));

    // Read the colour channels straight into the RGB image: no full-file staging copy.
    const int colourChannels = spec.nchannels >= 3 ? 3 : 1;
    info.droppedAlpha = spec.nchannels > colourChannels;
    Image image = Image::uninitialised(spec.width, spec.height, 3);
    const auto stride = OIIO::stride_t(3 * sizeof(float));
    if (!input->read_image(0, 0, 0, colourChannels, OIIO::TypeDesc::FLOAT, image.data(), stride))
        throw IoError(path.string(), "cannot read pixels: " + oiioError("truncated or corrupt"));
    if (input->has_error())
        throw IoError(path.string(), "cannot read pixels: " + oiioError("truncated or corrupt"));
    input->close();

    if (colourChannels == 1)
        parallelRows(image.height(), [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                float* p = image.row(y);
                for (int x = 0; x < image.width(); ++x) p[3 * x + 1] = p[3 * x + 2] = p[3 * x];
            }
        });
    if (info.format == "hdr" && options.applyExposureHeader) {
        info.exposureHeader = radianceExposure(path);
        if (info.exposureHeader != 1.0) {
            const float inv = float(1.0 / info.exposureHeader);
            parallelRows(image.height(), [&](int y0, int y1) {
                for (int y = y0; y < y1; ++y) {
                    float* p = image.row(y);
                    for (int i = 0; i < 3 * image.width(); ++i) p[i] *= inv;
                }
            });
        }
    }
    if (infoOut) *infoOut = info;
    return image;
}

FileKind fileKindOf(const fs::path& path) {
    const std::string ext = lowerExtension(path);
    if (ext == ".exr" || ext == ".hdr" || ext == ".pfm") return FileKind::Float;
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".tif" || ext == ".tiff" ||
        ext == ".avif")
        return FileKind::Integer;
    return FileKind::Unsupported;
}

namespace {

// OpenImageIO encodes into memory and chiaro writes the bytes itself: its PNG writer does
// not report a failed write (a full disk gave a truncated file and success), and libjpeg's
// default error handler calls exit(). Memory writes cannot fail that way; ours are checked.
void writeWithOiio(const fs::path& target, const OIIO::ImageSpec& spec, OIIO::TypeDesc dataType,
                   const void* data, std::optional<Cicp> cicp = std::nullopt) {
    AtomicFile file(target);
    auto out = OIIO::ImageOutput::create(target.string());
    if (!out) throw IoError(target.string(), "unsupported output format: " + oiioError("?"));
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput memory(bytes);
    if (!out->set_ioproxy(&memory) || !out->open(target.string(), spec))
        throw IoError(target.string(), "cannot encode: " + oiioError("open failed"));
    const bool ok = out->write_image(dataType, data);
    const bool closed = out->close();
    if (!ok || !closed || out->has_error() || bytes.empty())
        throw IoError(target.string(), "cannot encode: " + oiioError("write failed"));
    if (cicp) {
        try {
            setPngCicp(bytes, *cicp, target.string());
        } catch (const std::runtime_error& e) {
            throw IoError(target.string(), e.what());
        }
    }
    writeFileChecked(file.tempPath(), bytes, target.string());
    file.commit();
}

} // namespace

void writePfm(const fs::path& target, const Image& image) {
    AtomicFile file(target);
    const int ch = image.channels() == 1 ? 1 : 3;
    // "PF" = RGB, "Pf" = grey; a negative scale means little-endian; rows bottom to top.
    const std::string header =
        fmt::format("{}\n{} {}\n-1.0\n", ch == 3 ? "PF" : "Pf", image.width(), image.height());
    const std::size_t rowFloats = std::size_t(image.width()) * std::size_t(ch);
    std::vector<unsigned char> bytes(header.size() +
                                     rowFloats * std::size_t(image.height()) * sizeof(float));
    std::memcpy(bytes.data(), header.data(), header.size());
    std::vector<float> row(rowFloats);
    for (int y = image.height() - 1, k = 0; y >= 0; --y, ++k) {
        const float* src = image.row(y);
        for (int x = 0; x < image.width(); ++x)
            for (int c = 0; c < ch; ++c)
                row[std::size_t(x * ch + c)] = src[std::size_t(x) * image.channels() + c];
        std::memcpy(bytes.data() + header.size() + std::size_t(k) * rowFloats * sizeof(float),
                    row.data(), rowFloats * sizeof(float));
    }
    writeFileChecked(file.tempPath(), bytes, target.string());
    file.commit();
}

void checkOutputFormat(const fs::path& path, const WriteOptions& options) {
    options.encode.validate();
    if (fileKindOf(path) == FileKind::Unsupported)
        throw UsageError(fmt::format("{}: unsupported output format '{}' (png jpg tif exr hdr pfm)",
                                     path.string(), path.extension().string()));
    const std::string ext = lowerExtension(path);
    if (options.encode.hdr() && ext != ".png" && ext != ".avif")
        throw UsageError(path.string() +
                         ": PQ and HLG output is written as PNG or AVIF, whose CICP tells a viewer "
                         "how to show it (float formats stay scene-referred)");
    if ((ext == ".jpg" || ext == ".jpeg") && options.encode.bits != 8)
        throw UsageError(path.string() + ": JPEG is 8-bit only (use .png or .tif for 16 bits)");
}

void writeEncoded(const fs::path& target, const EncodedImage& image, const WriteOptions& options) {
    if (fileKindOf(target) != FileKind::Integer)
        throw UsageError(
            fmt::format("{}: not an 8/16-bit format (png, jpg, tif, avif)", target.string()));
    const std::string extension = lowerExtension(target);
    if (extension == ".avif") {
        AvifOptions ao;
        ao.quality = options.jpegQuality;
        const Transfer t = options.encode.transfer;
        if (options.encode.hdr())
            ao.cicp = {9, std::uint8_t(t == Transfer::Pq ? 16 : 18), 9, 1}; // BT.2020 NCL YUV
        else
            ao.cicp = {1,
                       std::uint8_t(t == Transfer::Srgb     ? 13
                                    : t == Transfer::Linear ? 8
                                                            : 2),
                       6, 1};
        std::vector<unsigned char> bytes;
        try {
            bytes = encodeAvif(image, ao);
        } catch (const std::runtime_error& e) {
            throw IoError(target.string(), e.what());
        }
        AtomicFile file(target);
        writeFileChecked(file.tempPath(), bytes, target.string());
        file.commit();
        return;
    }
    OIIO::ImageSpec spec(image.width, image.height, image.channels,
                         image.bits == 8 ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::UINT16);
    const std::string ext = lowerExtension(target);
    if (ext == ".png")
        spec.attribute("png:compressionLevel", std::clamp(options.pngCompression, 0, 9));
    if (ext == ".jpg" || ext == ".jpeg") {
        if (image.bits != 8)
            throw UsageError(target.string() +
                             ": JPEG is 8-bit only (use .png or .tif for 16 bits)");
        spec.attribute("CompressionQuality", std::clamp(options.jpegQuality, 1, 100));
    }
    spec.attribute("oiio:ColorSpace",
                   options.encode.transfer == Transfer::Srgb ? "sRGB" : "linear");
    std::optional<Cicp> cicp;
    if (options.encode.hdr()) {
        checkOutputFormat(target, options); // PQ/HLG: PNG or AVIF only, as for every writer
        cicp = options.encode.transfer == Transfer::Pq ? kCicpBt2020Pq : kCicpBt2020Hlg;
    }
    writeWithOiio(target, spec, spec.format, image.data(), cicp);
}

void writeImage(const fs::path& target, const Image& image, const WriteOptions& options) {
    checkOutputFormat(target, options);
    const FileKind kind = fileKindOf(target);
    if (image.empty()) throw UsageError(target.string() + ": cannot write an empty image");
    if (kind == FileKind::Integer) {
        writeEncoded(target, encodeImage(image, options.encode), options);
        return;
    }
    // Float formats: optionally encoded, and negative values clamped for RGBE, whose
    // writer in OpenImageIO 2.4 turns them into garbage.
    const std::string ext = lowerExtension(target);
    const Image* src = &image;
    Image adjusted;
    if (options.encodeFloat || ext == ".hdr") {
        adjusted = image.clone();
        parallelRows(adjusted.height(), [&](int y0, int y1) {
            for (int y = y0; y < y1; ++y) {
                float* p = adjusted.row(y);
                for (std::size_t i = 0; i < adjusted.stride(); ++i) {
                    float v = std::isfinite(p[i]) ? std::max(p[i], 0.0f) : 0.0f;
                    if (options.encodeFloat)
                        v = encodeTransfer(v, options.encode.transfer, options.encode.gamma,
                                           options.encode.peakNits);
                    p[i] = v;
                }
            }
        });
        src = &adjusted;
    }
    if (ext == ".pfm") {
        writePfm(target, *src);
        return;
    }
    OIIO::ImageSpec spec(src->width(), src->height(), src->channels(),
                         ext == ".exr" && options.exrHalf ? OIIO::TypeDesc::HALF
                                                          : OIIO::TypeDesc::FLOAT);
    if (src->channels() >= 3) spec.channelnames = {"R", "G", "B"};
    if (src->channels() == 4) spec.channelnames.push_back("A");
    if (src->channels() == 1) spec.channelnames = {"Y"};
    if (ext == ".exr") {
        spec.attribute("compression", options.exrCompression);
        if (options.whiteLuminance) spec.attribute("whiteLuminance", *options.whiteLuminance);
    }
    writeWithOiio(target, spec, OIIO::TypeDesc::FLOAT, src->data());
}

} // namespace chiaro
