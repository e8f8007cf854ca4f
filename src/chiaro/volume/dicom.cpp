#include "chiaro/volume/dicom.h"

#include "chiaro/core/error.h"
#include "chiaro/core/input_file.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <fstream>
#include <gdcmExplicitDataElement.h>
#include <gdcmImage.h>
#include <gdcmImageReader.h>
#include <gdcmImplicitDataElement.h>
#include <gdcmPixelFormat.h>
#include <gdcmTrace.h>
#include <glm/geometric.hpp>
#include <map>
#include <vector>

namespace fs = std::filesystem;

namespace chiaro {

bool isDicomFile(const fs::path& path) {
    std::ifstream f(path, std::ios::binary);
    char magic[132] = {};
    f.read(magic, sizeof magic);
    return f.gcount() == 132 && std::memcmp(magic + 128, "DICM", 4) == 0;
}

namespace {

struct Slice {
    fs::path file;
    glm::dvec3 origin{0.0}, row{1, 0, 0}, column{0, 1, 0};
    glm::dvec2 spacing{1.0};
    double sliceSpacing = 0; // of a multi-frame image
    unsigned width = 0, height = 0, frames = 1;
    double slope = 1, intercept = 0;
    gdcm::PixelFormat format;
    std::string series;
    std::vector<char> pixels;
};

VoxelType voxelTypeOf(const gdcm::PixelFormat& f, const std::string& name) {
    switch (f.GetScalarType()) {
    case gdcm::PixelFormat::INT8:
        return VoxelType::Int8;
    case gdcm::PixelFormat::UINT8:
        return VoxelType::UInt8;
    case gdcm::PixelFormat::INT16:
        return VoxelType::Int16;
    case gdcm::PixelFormat::UINT16:
        return VoxelType::UInt16;
    case gdcm::PixelFormat::INT32:
        return VoxelType::Int32;
    case gdcm::PixelFormat::UINT32:
        return VoxelType::UInt32;
    case gdcm::PixelFormat::FLOAT32:
        return VoxelType::Float32;
    case gdcm::PixelFormat::FLOAT64:
        return VoxelType::Float64;
    default:
        throw IoError(name, fmt::format("DICOM pixels of {} are not read (8 to 64 bits a sample)",
                                        f.GetScalarTypeAsString()));
    }
}

std::string stringOf(const gdcm::DataSet& ds, gdcm::Tag tag) {
    if (!ds.FindDataElement(tag)) return {};
    const gdcm::ByteValue* bv = ds.GetDataElement(tag).GetByteValue();
    if (!bv) return {};
    std::string s(bv->GetPointer(), bv->GetLength());
    while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
    return s;
}

Slice readSlice(const fs::path& file, bool withPixels) {
    const std::string name = file.string();
    gdcm::ImageReader reader;
    reader.SetFileName(name.c_str());
    if (!reader.Read()) throw IoError(name, "GDCM cannot read it as a DICOM image");
    const gdcm::Image& image = reader.GetImage();
    Slice s;
    s.file = file;
    s.format = image.GetPixelFormat();
    if (s.format.GetSamplesPerPixel() != 1)
        throw IoError(name, fmt::format("a colour DICOM image ({} samples a pixel): chiaro reads "
                                        "scalar volumes",
                                        s.format.GetSamplesPerPixel()));
    voxelTypeOf(s.format, name);
    const unsigned* dims = image.GetDimensions();
    s.width = dims[0];
    s.height = dims[1];
    s.frames = image.GetNumberOfDimensions() > 2 ? dims[2] : 1;
    if (s.width == 0 || s.height == 0 || s.frames == 0) throw IoError(name, "an empty DICOM image");
    const double* o = image.GetOrigin();
    const double* d = image.GetDirectionCosines();
    const double* sp = image.GetSpacing();
    s.origin = {o[0], o[1], o[2]};
    s.row = {d[0], d[1], d[2]};
    s.column = {d[3], d[4], d[5]};
    if (std::abs(glm::length(s.row) - 1) > 1e-3 || std::abs(glm::length(s.column) - 1) > 1e-3 ||
        std::abs(glm::dot(s.row, s.column)) > 1e-3)
        throw IoError(name, "Image Orientation (Patient) is not two orthogonal unit vectors");
    s.spacing = {sp[0], sp[1]};
    s.sliceSpacing = s.frames > 1 ? sp[2] : 0.0;
    if (!(s.spacing.x > 0 && s.spacing.y > 0)) throw IoError(name, "Pixel Spacing is not positive");
    s.slope = image.GetSlope();
    s.intercept = image.GetIntercept();
    s.series = stringOf(reader.GetFile().GetDataSet(), gdcm::Tag(0x0020, 0x000e));
    if (withPixels) {
        // GDCM reads a file cut inside its pixel data "at own risk", the rest zeros: the
        // file must hold every byte its elements declare.
        const gdcm::File& f = reader.GetFile();
        const gdcm::DataSet& ds = f.GetDataSet();
        const std::uint64_t declared =
            std::uint64_t(f.GetHeader().GetFullLength()) +
            (f.GetHeader().GetDataSetTransferSyntax().IsExplicit()
                 ? std::uint64_t(ds.GetLength<gdcm::ExplicitDataElement>())
                 : std::uint64_t(ds.GetLength<gdcm::ImplicitDataElement>()));
        const std::uint64_t size = fs::file_size(file);
        if (size < declared)
            throw IoError(name,
                          fmt::format("is cut short ({} of the {} bytes its elements declare)",
                                      size, declared));
        s.pixels.resize(image.GetBufferLength());
        if (!image.GetBuffer(s.pixels.data()))
            throw IoError(name, "GDCM cannot decode its pixel data (an unsupported compression?)");
    }
    return s;
}

template <class T>
void rescale(const char* in, std::size_t n, double slope, double intercept, float* out) {
    for (std::size_t i = 0; i < n; ++i) {
        T v;
        std::memcpy(&v, in + i * sizeof(T), sizeof(T));
        out[i] = float(double(v) * slope + intercept);
    }
}

void convert(const Slice& s, float* out) {
    const std::size_t n = std::size_t(s.width) * s.height * s.frames;
    const char* p = s.pixels.data();
    if (s.pixels.size() < n * std::size_t(s.format.GetPixelSize()))
        throw IoError(s.file.string(), "its pixel data is shorter than its dimensions");
    switch (s.format.GetScalarType()) {
    case gdcm::PixelFormat::INT8:
        return rescale<std::int8_t>(p, n, s.slope, s.intercept, out);
    case gdcm::PixelFormat::UINT8:
        return rescale<std::uint8_t>(p, n, s.slope, s.intercept, out);
    case gdcm::PixelFormat::INT16:
        return rescale<std::int16_t>(p, n, s.slope, s.intercept, out);
    case gdcm::PixelFormat::UINT16:
        return rescale<std::uint16_t>(p, n, s.slope, s.intercept, out);
    case gdcm::PixelFormat::INT32:
        return rescale<std::int32_t>(p, n, s.slope, s.intercept, out);
    case gdcm::PixelFormat::UINT32:
        return rescale<std::uint32_t>(p, n, s.slope, s.intercept, out);
    case gdcm::PixelFormat::FLOAT32:
        return rescale<float>(p, n, s.slope, s.intercept, out);
    case gdcm::PixelFormat::FLOAT64:
        return rescale<double>(p, n, s.slope, s.intercept, out);
    default:
        break;
    }
}

} // namespace

Volume readDicom(const fs::path& path) {
    const std::string name = path.string();
    // GDCM prints its warnings and errors to stderr; chiaro reports in one line of its own.
    gdcm::Trace::WarningOff();
    gdcm::Trace::ErrorOff();
    gdcm::Trace::DebugOff();
    std::vector<fs::path> files;
    std::error_code ec;
    if (fs::is_directory(path, ec)) {
        for (const auto& e : fs::directory_iterator(path, ec))
            if (e.is_regular_file() && isDicomFile(e.path())) files.push_back(e.path());
        if (ec) throw IoError(name, ec.message());
        if (files.empty()) throw IoError(name, "holds no DICOM files (the DICM preamble)");
        std::sort(files.begin(), files.end());
    } else {
        checkInputFile(path);
        files.push_back(path);
    }
    // Headers first (series, geometry), then the pixels slice by slice.
    std::vector<Slice> slices;
    std::map<std::string, int> series;
    for (const auto& f : files) {
        slices.push_back(readSlice(f, false));
        ++series[slices.back().series];
    }
    if (series.size() > 1)
        throw IoError(name, fmt::format("holds {} DICOM series; give the folder of one (or one "
                                        "file)",
                                        series.size()));
    const Slice& first = slices.front();
    if (slices.size() > 1 && first.frames > 1)
        throw IoError(name, "mixes multi-frame files with other slices");
    for (const Slice& s : slices) {
        if (s.width != first.width || s.height != first.height)
            throw IoError(s.file.string(),
                          fmt::format("is {} × {}, the series' first slice {} × {}", s.width,
                                      s.height, first.width, first.height));
        if (glm::length(s.row - first.row) > 1e-3 || glm::length(s.column - first.column) > 1e-3)
            throw IoError(s.file.string(), "its orientation differs from the series' first slice");
        if (s.format.GetScalarType() != first.format.GetScalarType())
            throw IoError(s.file.string(), "its pixel type differs from the series' first slice");
    }
    const glm::dvec3 normal = glm::cross(first.row, first.column);
    std::sort(slices.begin(), slices.end(), [&](const Slice& a, const Slice& b) {
        return glm::dot(a.origin, normal) < glm::dot(b.origin, normal);
    });
    double dz = first.frames > 1 ? first.sliceSpacing : 1.0;
    if (slices.size() > 1) {
        const double span = glm::dot(slices.back().origin - slices.front().origin, normal);
        dz = span / double(slices.size() - 1);
        if (!(dz > 0)) throw IoError(name, "two slices lie at the same position");
        for (std::size_t i = 1; i < slices.size(); ++i) {
            const double step = glm::dot(slices[i].origin - slices[i - 1].origin, normal);
            if (std::abs(step - dz) > 0.01 * dz + 1e-4)
                throw IoError(name, fmt::format("the slices are not evenly spaced: {} to {} is "
                                                "{:.4g} mm, the mean {:.4g} mm (a missing "
                                                "slice?)",
                                                slices[i - 1].file.filename().string(),
                                                slices[i].file.filename().string(), step, dz));
        }
    }
    if (!(dz > 0)) dz = 1.0;
    Volume v;
    v.size = glm::ivec3(int(first.width), int(first.height),
                        int(slices.size() > 1 ? slices.size() : first.frames));
    v.storedType = voxelTypeOf(first.format, name);
    v.space = "left-posterior-superior";
    v.units = "mm";
    v.toWorld.axes = glm::dmat3(first.row * slices.front().spacing.x,
                                first.column * slices.front().spacing.y, normal * dz);
    v.toWorld.origin = slices.front().origin;
    v.values.resize(v.voxelCount());
    const std::size_t perSlice = std::size_t(first.width) * first.height * first.frames;
    for (std::size_t i = 0; i < slices.size(); ++i) {
        Slice s = readSlice(slices[i].file, true);
        convert(s, v.values.data() + i * perSlice);
    }
    return v;
}

} // namespace chiaro
