#include "chiaro/io/exr.h"

#include "chiaro/core/error.h"
#include "chiaro/io/image_io.h"

#include <OpenEXR/ImfChannelList.h>
#include <OpenEXR/ImfFrameBuffer.h>
#include <OpenEXR/ImfHeader.h>
#include <OpenEXR/ImfInputFile.h>
#include <OpenEXR/ImfOutputFile.h>
#include <OpenEXR/ImfStandardAttributes.h>
#include <OpenEXR/ImfStringAttribute.h>
#include <OpenEXR/ImfThreading.h>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fcntl.h>
#include <fmt/format.h>
#include <memory>
#include <mutex>
#include <thread>
#include <unistd.h>

namespace fs = std::filesystem;

namespace chiaro {

namespace {

// OpenEXR's settings are process-wide; made once: its pool sized to the cores, and
// headers claiming more than 65536 pixels a side (or tiles over 8192) refused before
// OpenEXR allocates for them (ReadOptions::maxPixels then bounds the product).
void configureOpenExr() {
    static std::once_flag once;
    std::call_once(once, [] {
        Imf::setGlobalThreadCount(int(std::max(1u, std::thread::hardware_concurrency())));
        Imf::Header::setMaxImageSize(65536, 65536);
        Imf::Header::setMaxTileSize(8192, 8192);
    });
}

const char* compressionName(Imf::Compression c) {
    switch (c) { // OpenImageIO's names, so `chiaro info` says the same whoever reads
    case Imf::NO_COMPRESSION:
        return "none";
    case Imf::RLE_COMPRESSION:
        return "rle";
    case Imf::ZIPS_COMPRESSION:
        return "zips";
    case Imf::ZIP_COMPRESSION:
        return "zip";
    case Imf::PIZ_COMPRESSION:
        return "piz";
    case Imf::PXR24_COMPRESSION:
        return "pxr24";
    case Imf::B44_COMPRESSION:
        return "b44";
    case Imf::B44A_COMPRESSION:
        return "b44a";
    case Imf::DWAA_COMPRESSION:
        return "dwaa";
    case Imf::DWAB_COMPRESSION:
        return "dwab";
    default:
        return "unknown";
    }
}

const char* typeName(Imf::PixelType t) {
    return t == Imf::HALF ? "half" : t == Imf::FLOAT ? "float" : "uint";
}

// The header's facts, or nothing when the file is not single RGB.
std::optional<ImageInfo> infoOf(const Imf::Header& h) {
    const Imf::ChannelList& channels = h.channels();
    const Imf::Channel* r = channels.findChannel("R");
    if (!r || !channels.findChannel("G") || !channels.findChannel("B")) return std::nullopt;
    for (const char* name : {"R", "G", "B"}) {
        const Imf::Channel* c = channels.findChannel(name);
        if (c->xSampling != 1 || c->ySampling != 1) return std::nullopt; // subsampled
    }
    const Imath::Box2i dw = h.dataWindow();
    ImageInfo info;
    info.format = "openexr";
    info.width = dw.max.x - dw.min.x + 1;
    info.height = dw.max.y - dw.min.y + 1;
    info.fileChannels = 0;
    for (auto it = channels.begin(); it != channels.end(); ++it) ++info.fileChannels;
    info.pixelType = typeName(r->type);
    info.compression = compressionName(h.compression());
    info.tiled = h.hasTileDescription();
    info.droppedAlpha = info.fileChannels > 3;
    if (Imf::hasWhiteLuminance(h))
        if (const float w = Imf::whiteLuminance(h); std::isfinite(w) && w > 0)
            info.whiteLuminance = double(w);
    return info;
}

// OpenEXR's messages can span lines; chiaro's errors are one.
std::string oneLine(std::string s) {
    std::replace(s.begin(), s.end(), '\n', ' ');
    return s;
}

} // namespace

bool looksLikeExr(const fs::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return false;
    unsigned char b[4] = {};
    const bool ok = ::pread(fd, b, 4, 0) == 4;
    ::close(fd);
    return ok && b[0] == 0x76 && b[1] == 0x2f && b[2] == 0x31 && b[3] == 0x01;
}

std::optional<ImageInfo> readExrInfo(const fs::path& path) {
    configureOpenExr();
    try {
        const Imf::InputFile file(path.c_str(), 1);
        return infoOf(file.header());
    } catch (const std::exception& e) {
        throw IoError(path.string(), oneLine(e.what()));
    }
}

std::optional<Image> readExr(const fs::path& path, const ReadOptions& options, ImageInfo* infoOut) {
    configureOpenExr();
    // The file's errors (OpenEXR's exceptions) become one IoError naming it; the allocation
    // between the header and the pixels is the caller's, and so are its errors.
    auto fileErrors = [&](auto&& step) {
        try {
            return step();
        } catch (const Error&) {
            throw;
        } catch (const std::exception& e) {
            throw IoError(path.string(), oneLine(e.what()));
        }
    };
    std::unique_ptr<Imf::InputFile> file;
    const std::optional<ImageInfo> info = fileErrors([&] {
        file = std::make_unique<Imf::InputFile>(path.c_str());
        std::optional<ImageInfo> i = infoOf(file->header());
        if (i && (i->width <= 0 || i->height <= 0))
            throw IoError(path.string(),
                          fmt::format("invalid image size {}x{}", i->width, i->height));
        return i;
    });
    if (!info) return std::nullopt;
    options.checkPixels(path, info->width, info->height);
    Image image = options.allocateImage(info->width, info->height);
    fileErrors([&] {
        // The slices' base is where pixel (0, 0) of the data window's coordinates would be.
        const Imath::Box2i dw = file->header().dataWindow();
        const std::size_t xStride = 3 * sizeof(float), yStride = image.stride() * sizeof(float);
        char* origin = reinterpret_cast<char*>(image.data()) -
                       std::ptrdiff_t(dw.min.x) * std::ptrdiff_t(xStride) -
                       std::ptrdiff_t(dw.min.y) * std::ptrdiff_t(yStride);
        Imf::FrameBuffer fb;
        const char* names[3] = {"R", "G", "B"};
        for (int c = 0; c < 3; ++c)
            fb.insert(names[c],
                      Imf::Slice(Imf::FLOAT, origin + c * sizeof(float), xStride, yStride));
        file->setFrameBuffer(fb);
        file->readPixels(dw.min.y, dw.max.y);
    });
    if (infoOut) *infoOut = *info;
    return image;
}

void writeExrChannels(const fs::path& path, const ExrChannels& c) {
    if (c.channels.empty() || c.names.size() != c.channels.size())
        throw Error("writeExrChannels: one name per channel, at least one");
    const int W = c.channels[0].width(), H = c.channels[0].height();
    for (const Image& i : c.channels)
        if (i.width() != W || i.height() != H || i.channels() != 1)
            throw Error("writeExrChannels: the channels differ in size");
    configureOpenExr();
    try {
        Imf::Header header(W, H);
        header.compression() = Imf::ZIP_COMPRESSION;
        for (const auto& [key, value] : c.attributes)
            header.insert(key, Imf::StringAttribute(value));
        Imf::FrameBuffer fb;
        for (std::size_t k = 0; k < c.channels.size(); ++k) {
            header.channels().insert(c.names[k], Imf::Channel(Imf::FLOAT));
            fb.insert(c.names[k], Imf::Slice(Imf::FLOAT, (char*)c.channels[k].data(), sizeof(float),
                                             sizeof(float) * std::size_t(W)));
        }
        Imf::OutputFile file(path.c_str(), header);
        file.setFrameBuffer(fb);
        file.writePixels(H);
    } catch (const std::exception& e) {
        throw IoError(path.string(), oneLine(e.what()));
    }
}

ExrChannels readExrChannels(const fs::path& path, std::size_t maxPixels) {
    configureOpenExr();
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i dw = file.header().dataWindow();
        const long w = long(dw.max.x) - dw.min.x + 1, h = long(dw.max.y) - dw.min.y + 1;
        if (w <= 0 || h <= 0 || std::size_t(w) * std::size_t(h) > maxPixels)
            throw IoError(path.string(), fmt::format("{}x{}: not a size chiaro reads", w, h));
        ExrChannels c;
        for (auto it = file.header().begin(); it != file.header().end(); ++it)
            if (const auto* a = dynamic_cast<const Imf::StringAttribute*>(&it.attribute()))
                c.attributes[it.name()] = a->value();
        Imf::FrameBuffer fb;
        for (auto it = file.header().channels().begin(); it != file.header().channels().end();
             ++it) {
            c.names.push_back(it.name());
            c.channels.emplace_back(int(w), int(h), 1);
            float* base = c.channels.back().data() -
                          (std::ptrdiff_t(dw.min.x) + std::ptrdiff_t(dw.min.y) * std::ptrdiff_t(w));
            fb.insert(it.name(), Imf::Slice(Imf::FLOAT, (char*)base, sizeof(float),
                                            sizeof(float) * std::size_t(w)));
        }
        file.setFrameBuffer(fb);
        file.readPixels(dw.min.y, dw.max.y);
        return c;
    } catch (const Error&) {
        throw;
    } catch (const std::exception& e) {
        throw IoError(path.string(), oneLine(e.what()));
    }
}

} // namespace chiaro
