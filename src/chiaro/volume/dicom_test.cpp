// DICOM series written here with GDCM's writer (CT slices of int16 with a rescale, tilted
// orientation, files named out of order) and read back through readVolume: the geometry,
// the Hounsfield units, and the refusals.
#include "chiaro/core/error.h"
#include "chiaro/volume/dicom.h"
#include "chiaro/volume/volume_io.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gdcmAttribute.h>
#include <gdcmImageWriter.h>
#include <gdcmMediaStorage.h>
#include <gdcmTrace.h>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

namespace fs = std::filesystem;
using namespace chiaro;

namespace {

constexpr int kW = 6, kH = 5;

/// Stored value of pixel (i, j) of slice k: distinct everywhere.
std::int16_t stored(int i, int j, int k) {
    return std::int16_t(100 * k + 10 * j + i - 40);
}

/// One CT slice at `origin`, rows along `row`, columns along `column`, 0.7 × 0.9 mm pixels,
/// HU = 2 · stored − 1024, of series `series`.
void writeSlice(const fs::path& file, int k, glm::dvec3 origin, glm::dvec3 row, glm::dvec3 column,
                const std::string& series = "1.2.826.0.1.3680043.2.1125.1", int width = kW) {
    gdcm::Trace::WarningOff();
    gdcm::ImageWriter w;
    gdcm::Image& im = w.GetImage();
    im.SetNumberOfDimensions(2);
    im.SetDimension(0, unsigned(width));
    im.SetDimension(1, kH);
    im.SetPixelFormat(gdcm::PixelFormat::INT16);
    im.SetPhotometricInterpretation(gdcm::PhotometricInterpretation::MONOCHROME2);
    const double o[3] = {origin.x, origin.y, origin.z};
    const double d[6] = {row.x, row.y, row.z, column.x, column.y, column.z};
    for (unsigned c = 0; c < 3; ++c) im.SetOrigin(c, o[c]);
    im.SetDirectionCosines(d);
    im.SetSpacing(0, 0.7);
    im.SetSpacing(1, 0.9);
    im.SetSlope(2.0);
    im.SetIntercept(-1024.0);
    std::vector<std::int16_t> px(std::size_t(width) * kH);
    for (int j = 0; j < kH; ++j)
        for (int i = 0; i < width; ++i) px[std::size_t(j * width + i)] = stored(i, j, k);
    gdcm::DataElement pixels(gdcm::Tag(0x7fe0, 0x0010));
    pixels.SetByteValue(reinterpret_cast<const char*>(px.data()),
                        std::uint32_t(px.size() * sizeof(std::int16_t)));
    im.SetDataElement(pixels);
    gdcm::DataSet& ds = w.GetFile().GetDataSet();
    gdcm::Attribute<0x0008, 0x0016> sop;
    sop.SetValue(gdcm::MediaStorage::GetMSString(gdcm::MediaStorage::CTImageStorage));
    ds.Insert(sop.GetAsDataElement());
    gdcm::Attribute<0x0020, 0x000e> uid;
    uid.SetValue(series);
    ds.Insert(uid.GetAsDataElement());
    w.SetFileName(file.string().c_str());
    ASSERT_TRUE(w.Write()) << file;
}

std::string errorOf(const fs::path& p) {
    try {
        readVolume(p);
    } catch (const IoError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(Dicom, SeriesSortedByPositionWithRescaleAndOrientation) {
    const fs::path dir = fs::path(CHIARO_TEST_TMP) / "dicom_series";
    fs::remove_all(dir);
    fs::create_directories(dir);
    // Rows along x turned 30° about z; columns along the turned y: a tilted stack whose
    // slices step 1.5 mm along the normal (z), written with names in reverse order.
    const double a = glm::radians(30.0);
    const glm::dvec3 row(std::cos(a), std::sin(a), 0), column(-std::sin(a), std::cos(a), 0);
    const glm::dvec3 origin(-20, 10, 5);
    for (int k = 0; k < 4; ++k)
        writeSlice(dir / fmt::format("IM{}.dcm", 9 - k), k, origin + glm::dvec3(0, 0, 1.5 * k), row,
                   column);
    ASSERT_TRUE(isDicomFile(dir / "IM9.dcm"));
    const Volume v = readVolume(dir);
    EXPECT_EQ(v.size, glm::ivec3(kW, kH, 4));
    EXPECT_EQ(v.units, "mm");
    for (int k = 0; k < 4; ++k)
        for (int j = 0; j < kH; ++j)
            for (int i = 0; i < kW; ++i)
                ASSERT_EQ(v.at(i, j, k), 2.0f * stored(i, j, k) - 1024.0f) << i << j << k;
    // Sample (2, 3, 1): origin + 2 · 0.7 row + 3 · 0.9 column + 1 · 1.5 z.
    const glm::dvec3 w = v.toWorld.apply({2, 3, 1});
    const glm::dvec3 expected = origin + 1.4 * row + 2.7 * column + glm::dvec3(0, 0, 1.5);
    EXPECT_LT(glm::length(w - expected), 1e-6);
    // One file is a volume of one slice.
    const Volume one = readVolume(dir / "IM8.dcm");
    EXPECT_EQ(one.size, glm::ivec3(kW, kH, 1));
    EXPECT_EQ(one.at(1, 1, 0), 2.0f * stored(1, 1, 1) - 1024.0f);
}

TEST(Dicom, BadSeriesAreRefusedInOneLine) {
    const fs::path root = fs::path(CHIARO_TEST_TMP) / "dicom_bad";
    fs::remove_all(root);
    const glm::dvec3 row(1, 0, 0), column(0, 1, 0);
    // A missing slice: positions 0, 1, 2, 4.
    fs::create_directories(root / "gap");
    for (const int k : {0, 1, 2, 4})
        writeSlice(root / "gap" / fmt::format("s{}.dcm", k), k, {0, 0, double(k)}, row, column);
    EXPECT_NE(errorOf(root / "gap").find("not evenly spaced"), std::string::npos)
        << errorOf(root / "gap");
    // Two series in one folder.
    fs::create_directories(root / "two");
    writeSlice(root / "two" / "a.dcm", 0, {0, 0, 0}, row, column, "1.2.3.1");
    writeSlice(root / "two" / "b.dcm", 1, {0, 0, 1}, row, column, "1.2.3.2");
    EXPECT_NE(errorOf(root / "two").find("2 DICOM series"), std::string::npos);
    // Slices of different sizes.
    fs::create_directories(root / "sizes");
    writeSlice(root / "sizes" / "a.dcm", 0, {0, 0, 0}, row, column);
    writeSlice(root / "sizes" / "b.dcm", 1, {0, 0, 1}, row, column, "1.2.826.0.1.3680043.2.1125.1",
               7);
    EXPECT_NE(errorOf(root / "sizes").find("is 7 × 5"), std::string::npos);
    // A folder without DICOM files; a file cut short.
    fs::create_directories(root / "empty");
    EXPECT_NE(errorOf(root / "empty").find("holds no DICOM files"), std::string::npos);
    {
        const std::string bytes = [&] {
            std::ifstream f(root / "gap" / "s0.dcm", std::ios::binary);
            return std::string{std::istreambuf_iterator<char>(f), {}};
        }();
        std::ofstream f(root / "cut.dcm", std::ios::binary);
        f.write(bytes.data(), std::streamsize(bytes.size() - 40));
    }
    const std::string cut = errorOf(root / "cut.dcm");
    EXPECT_NE(cut.find("cut.dcm"), std::string::npos) << cut;
    for (const fs::path& p :
         {root / "gap", root / "two", root / "sizes", root / "empty", root / "cut.dcm"})
        EXPECT_EQ(errorOf(p).find('\n'), std::string::npos) << p;
}
