#include "chiaro/io/avif.h"

#include <algorithm>
#include <avif/avif.h>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>

namespace chiaro {

namespace {

struct ImageDeleter {
    void operator()(avifImage* p) const { avifImageDestroy(p); }
};
struct EncoderDeleter {
    void operator()(avifEncoder* p) const { avifEncoderDestroy(p); }
};
struct DecoderDeleter {
    void operator()(avifDecoder* p) const { avifDecoderDestroy(p); }
};
/// avifRWData's memory, freed on every path.
struct RwData {
    avifRWData data = AVIF_DATA_EMPTY;
    ~RwData() { avifRWDataFree(&data); }
};

void check(avifResult r, const char* what) {
    if (r != AVIF_RESULT_OK)
        throw std::runtime_error(std::string(what) + ": " + avifResultToString(r));
}

} // namespace

std::vector<unsigned char> encodeAvif(const EncodedImage& rgb, const AvifOptions& options) {
    if (rgb.channels != 3) throw std::runtime_error("AVIF: an RGB raster is needed");
    const int depth = rgb.bits == 8 ? 8 : 10;
    std::unique_ptr<avifImage, ImageDeleter> image(
        avifImageCreate(rgb.width, rgb.height, depth, AVIF_PIXEL_FORMAT_YUV444));
    if (!image) throw std::runtime_error("AVIF: out of memory");
    image->colorPrimaries = options.cicp.primaries;
    image->transferCharacteristics = options.cicp.transfer;
    image->matrixCoefficients = options.cicp.matrix;
    image->yuvRange = options.cicp.fullRange ? AVIF_RANGE_FULL : AVIF_RANGE_LIMITED;
    avifRGBImage src;
    avifRGBImageSetDefaults(&src, image.get());
    src.format = AVIF_RGB_FORMAT_RGB;
    src.depth = uint32_t(rgb.bits);
    src.pixels = static_cast<uint8_t*>(const_cast<void*>(rgb.data()));
    src.rowBytes = uint32_t(rgb.width * 3 * (rgb.bits / 8));
    check(avifImageRGBToYUV(image.get(), &src), "AVIF: RGB to YUV");
    std::unique_ptr<avifEncoder, EncoderDeleter> encoder(avifEncoderCreate());
    if (!encoder) throw std::runtime_error("AVIF: no AV1 encoder");
    encoder->maxThreads = int(std::max(1u, std::thread::hardware_concurrency()));
    encoder->speed = std::clamp(options.speed, 0, 10);
    const int q = std::clamp((100 - std::clamp(options.quality, 0, 100)) * 63 / 100, 0, 63);
    encoder->minQuantizer = encoder->maxQuantizer = q;
    RwData out;
    check(avifEncoderWrite(encoder.get(), image.get(), &out.data), "AVIF: encoding");
    return {out.data.data, out.data.data + out.data.size};
}

AvifContents decodeAvif(const std::vector<unsigned char>& file) {
    std::unique_ptr<avifDecoder, DecoderDeleter> decoder(avifDecoderCreate());
    std::unique_ptr<avifImage, ImageDeleter> image(avifImageCreateEmpty());
    if (!decoder || !image) throw std::runtime_error("AVIF: out of memory");
    check(avifDecoderReadMemory(decoder.get(), image.get(), file.data(), file.size()),
          "AVIF: decoding");
    AvifContents c;
    c.cicp = {uint8_t(image->colorPrimaries), uint8_t(image->transferCharacteristics),
              uint8_t(image->matrixCoefficients), uint8_t(image->yuvRange == AVIF_RANGE_FULL)};
    c.depth = int(image->depth);
    c.rgb16.width = int(image->width), c.rgb16.height = int(image->height);
    c.rgb16.channels = 3, c.rgb16.bits = 16;
    const std::size_t n = std::size_t(image->width) * image->height * 3;
    c.rgb16.bytes16 = allocateLarge<std::uint16_t>(n);
    avifRGBImage dst;
    avifRGBImageSetDefaults(&dst, image.get());
    dst.format = AVIF_RGB_FORMAT_RGB;
    dst.depth = 16;
    dst.pixels = reinterpret_cast<uint8_t*>(c.rgb16.bytes16.get());
    dst.rowBytes = image->width * 3 * 2;
    check(avifImageYUVToRGB(image.get(), &dst), "AVIF: YUV to RGB");
    return c;
}

} // namespace chiaro
