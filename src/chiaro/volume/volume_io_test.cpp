// The volume readers against files built byte by byte here: every NRRD type, byte order
// and encoding, the voxel-to-world map, detached data, the raw sidecar, and the malformed
// headers each refused in one line.
#include "chiaro/core/error.h"
#include "chiaro/volume/volume.h"
#include "chiaro/volume/volume_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fmt/format.h>
#include <fstream>
#include <gtest/gtest.h>
#include <string>
#include <vector>
#include <zlib.h>

namespace fs = std::filesystem;
using namespace chiaro;

namespace {

fs::path tmpDir() {
    const fs::path d = fs::path(CHIARO_TEST_TMP) / "volume_io";
    fs::create_directories(d);
    return d;
}

void writeFile(const fs::path& p, const std::string& bytes) {
    std::ofstream f(p, std::ios::binary);
    f.write(bytes.data(), std::streamsize(bytes.size()));
}

/// `v` as `bytes` bytes in the given order: integers two's complement, floats IEEE.
std::string encode(double v, const std::string& type, bool big) {
    std::uint64_t u = 0;
    int n = 0;
    if (type == "float") {
        const float f = float(v);
        std::uint32_t b;
        std::memcpy(&b, &f, 4);
        u = b;
        n = 4;
    } else if (type == "double") {
        std::memcpy(&u, &v, 8);
        n = 8;
    } else {
        n = type.find("8") != std::string::npos    ? 1
            : type.find("16") != std::string::npos ? 2
            : type.find("32") != std::string::npos ? 4
                                                   : 8;
        u = std::uint64_t(std::int64_t(v));
    }
    std::string out(std::size_t(n), '\0');
    for (int i = 0; i < n; ++i) {
        const int shift = 8 * (big ? n - 1 - i : i);
        out[std::size_t(i)] = char((u >> shift) & 0xff);
    }
    return out;
}

std::string gzipOf(const std::string& raw) {
    z_stream z{};
    deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY);
    std::string out(deflateBound(&z, uLong(raw.size())), '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
    z.avail_in = uInt(raw.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = uInt(out.size());
    deflate(&z, Z_FINISH);
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

std::string hexOf(const std::string& raw) {
    std::string out;
    for (std::size_t i = 0; i < raw.size(); ++i)
        out += fmt::format("{:02x}{}", static_cast<unsigned char>(raw[i]), i % 8 == 7 ? "\n" : " ");
    return out;
}

// A 3 × 2 × 2 volume; sample (i, j, k) holds value(i + 3j + 6k).
constexpr int kNx = 3, kNy = 2, kNz = 2, kN = kNx * kNy * kNz;
double sampleValue(int n, bool isSigned, bool isFloat) {
    if (isFloat) return (n - 5) * 0.25;
    return isSigned ? n - 6 : n + 100;
}

std::string samples(const std::string& type, bool big, const std::string& encoding) {
    const bool isFloat = type == "float" || type == "double";
    const bool isSigned = isFloat || type[0] == 'i';
    std::string raw, text;
    for (int n = 0; n < kN; ++n) {
        const double v = sampleValue(n, isSigned, isFloat);
        raw += encode(v, type, big);
        text += fmt::format("{}{}", v, n % 3 == 2 ? "\n" : " ");
    }
    if (encoding == "raw") return raw;
    if (encoding == "gzip") return gzipOf(raw);
    if (encoding == "hex") return hexOf(raw);
    return text;
}

std::string header(const std::string& type, bool big, const std::string& encoding,
                   const std::string& extra = "") {
    return fmt::format("NRRD0004\n# a test volume\ntype: {}\ndimension: 3\nsizes: {} {} {}\n"
                       "encoding: {}\nendian: {}\n{}\n",
                       type, kNx, kNy, kNz, encoding, big ? "big" : "little", extra);
}

/// What readVolume throws for `path`, or "" when it reads.
std::string errorOf(const fs::path& path) {
    try {
        readVolume(path);
    } catch (const IoError& e) {
        return e.what();
    }
    return "";
}

} // namespace

TEST(VolumeIo, NrrdEveryTypeByteOrderAndEncoding) {
    const std::vector<std::string> types = {"int8",   "uint8", "int16",  "uint16", "int32",
                                            "uint32", "int64", "uint64", "float",  "double"};
    int files = 0;
    for (const auto& type : types)
        for (const bool big : {false, true})
            for (const std::string encoding : {"raw", "gzip", "ascii", "hex"}) {
                const fs::path p = tmpDir() / fmt::format("{}_{}_{}.nrrd", type, big, encoding);
                writeFile(p, header(type, big, encoding) + samples(type, big, encoding));
                const Volume v = readVolume(p);
                SCOPED_TRACE(p.filename().string());
                ASSERT_EQ(v.size, glm::ivec3(kNx, kNy, kNz));
                ASSERT_EQ(voxelTypeName(v.storedType), type == "float"    ? "float"
                                                       : type == "double" ? "double"
                                                                          : type);
                const bool isFloat = type == "float" || type == "double";
                const bool isSigned = isFloat || type[0] == 'i';
                for (int k = 0; k < kNz; ++k)
                    for (int j = 0; j < kNy; ++j)
                        for (int i = 0; i < kNx; ++i)
                            ASSERT_EQ(v.at(i, j, k),
                                      float(sampleValue(i + 3 * j + 6 * k, isSigned, isFloat)));
                ++files;
            }
    EXPECT_EQ(files, 80);
}

TEST(VolumeIo, TypeSpellingsOfTheFormat) {
    for (const auto& [spelling, canonical] :
         std::vector<std::pair<std::string, std::string>>{{"unsigned short", "uint16"},
                                                          {"short", "int16"},
                                                          {"uchar", "uint8"},
                                                          {"signed char", "int8"},
                                                          {"unsigned int", "uint32"},
                                                          {"long long int", "int64"},
                                                          {"ulonglong", "uint64"}}) {
        const fs::path p = tmpDir() / "spelling.nrrd";
        writeFile(p, header(spelling, false, "raw") + samples(canonical, false, "raw"));
        EXPECT_EQ(voxelTypeName(readVolume(p).storedType), canonical) << spelling;
    }
}

TEST(VolumeIo, VoxelToWorldFromSpaceDirectionsAndOrigin) {
    const fs::path p = tmpDir() / "oriented.nrrd";
    writeFile(p, header("uint8", false, "raw",
                        "space: left-posterior-superior\n"
                        "space directions: (0.5,0,0.1) (0,-0.75,0) (0,0,2.5)\n"
                        "space origin: (-10, 20.5, 3)\nspace units: \"mm\" \"mm\" \"mm\"\n") +
                     samples("uint8", false, "raw"));
    const Volume v = readVolume(p);
    EXPECT_EQ(v.space, "left-posterior-superior");
    EXPECT_EQ(v.units, "mm");
    // Sample (2, 1, 1): origin + 2 (0.5, 0, 0.1) + 1 (0, −0.75, 0) + 1 (0, 0, 2.5).
    const glm::dvec3 w = v.toWorld.apply({2, 1, 1});
    EXPECT_DOUBLE_EQ(w.x, -9.0);
    EXPECT_DOUBLE_EQ(w.y, 19.75);
    EXPECT_DOUBLE_EQ(w.z, 5.7);
    EXPECT_NEAR(v.toWorld.spacing().x, std::sqrt(0.26), 1e-12);
    EXPECT_DOUBLE_EQ(v.toWorld.spacing().y, 0.75);

    // `spacings` without directions: a diagonal map at the origin.
    writeFile(p, header("uint8", false, "raw", "spacings: 0.5 0.25 4\n") +
                     samples("uint8", false, "raw"));
    const Volume s = readVolume(p);
    EXPECT_EQ(s.toWorld.apply({2, 1, 1}), glm::dvec3(1.0, 0.25, 4.0));
}

TEST(VolumeIo, DetachedDataSkipsAndA4dScalarFile) {
    const fs::path dir = tmpDir() / "detached";
    fs::create_directories(dir);
    // A header with its data in another file, after a line skip and a byte skip.
    writeFile(dir / "data.bin", "first line\nsecond\nXYZ" + samples("int16", true, "raw"));
    writeFile(dir / "vol.nhdr",
              fmt::format("NRRD0005\ntype: short\ndimension: 3\nsizes: 3 2 2\nencoding: raw\n"
                          "endian: big\nline skip: 2\nbyte skip: 3\ndata file: data.bin\n"));
    Volume v = readVolume(dir / "vol.nhdr");
    EXPECT_EQ(v.at(2, 1, 1), float(11 - 6));
    // byte skip -1: the data is the file's last bytes.
    writeFile(dir / "tail.nhdr",
              "NRRD0004\ntype: short\ndimension: 3\nsizes: 3 2 2\nencoding: raw\nendian: big\n"
              "byte skip: -1\ndata file: data.bin\n");
    v = readVolume(dir / "tail.nhdr");
    EXPECT_EQ(v.at(0, 0, 0), -6.0f);
    // gzip with a byte skip: the skipped bytes are inside the inflated stream.
    writeFile(dir / "skip.nrrd", header("int16", true, "gzip", "byte skip: 5\n") +
                                     gzipOf("12345" + samples("int16", true, "raw")));
    v = readVolume(dir / "skip.nrrd");
    EXPECT_EQ(v.at(2, 1, 1), float(11 - 6));
    // A 4-D file whose first axis holds one sample.
    const fs::path p = tmpDir() / "four.nrrd";
    writeFile(p, "NRRD0004\ntype: uint8\ndimension: 4\nsizes: 1 3 2 2\nencoding: raw\n"
                 "space directions: none (1,0,0) (0,1,0) (0,0,1)\n\n" +
                     samples("uint8", false, "raw"));
    v = readVolume(p);
    EXPECT_EQ(v.size, glm::ivec3(3, 2, 2));
    EXPECT_EQ(v.at(1, 1, 0), 104.0f);
}

TEST(VolumeIo, MalformedFilesAreOneLineErrorsNamingTheFile) {
    const std::string good = samples("int16", false, "raw");
    struct Case {
        std::string name, file, expected;
    };
    const std::string gz = samples("int16", false, "gzip");
    const std::vector<Case> cases = {
        {"magic", "NRRX0004\n", "no NRRD000X magic"},
        {"no_sizes",
         "NRRD0004\ntype: short\ndimension: 3\nencoding: raw\nendian: little\n\n" + good,
         "\"sizes\" is missing"},
        {"no_type", "NRRD0004\ndimension: 3\nsizes: 3 2 2\nencoding: raw\n\n" + good,
         "\"type\" is missing"},
        {"short_data", header("int16", false, "raw") + good.substr(0, 20),
         "data is 20 bytes, sizes 3 2 2 of int16 need 24"},
        {"long_data", header("int16", false, "raw") + good + "xx", "data is 26 bytes"},
        {"encoding", header("int16", false, "zstd") + good, "encoding \"zstd\" is unknown"},
        {"bzip2", header("int16", false, "bz2") + good, "bzip2 is not read"},
        {"gzip_cut", header("int16", false, "gzip") + gz.substr(0, gz.size() / 2),
         "gzip stream cut short"},
        {"gzip_corrupt", header("int16", false, "gzip") + gz.substr(0, 10) + std::string(40, 'x'),
         "gzip data is corrupt"},
        {"gzip_long",
         header("int16", false, "gzip") + gzipOf(std::string(good) + std::string(10, 'a')),
         "gzip data holds more than the 24 bytes"},
        {"type", header("int12", false, "raw") + good, "type \"int12\" is unknown"},
        {"dimension", "NRRD0004\ntype: short\ndimension: 3\nsizes: 3 2\nencoding: raw\n\n",
         "sizes gives 2 numbers for dimension 3"},
        {"dimension2", "NRRD0004\ntype: short\ndimension: 2\nsizes: 3 2\nencoding: raw\n\n",
         "chiaro reads 3-D scalar volumes"},
        {"size_zero", "NRRD0004\ntype: short\ndimension: 3\nsizes: 3 0 2\nencoding: raw\n\n",
         "sizes: 0 is not a size"},
        {"size_word", "NRRD0004\ntype: short\ndimension: 3\nsizes: 3 two 2\nencoding: raw\n\n",
         "\"two\" is not an integer"},
        {"huge",
         "NRRD0004\ntype: short\ndimension: 3\nsizes: 100000 100000 100000\n"
         "encoding: raw\nendian: little\n\n",
         "are past the"},
        {"no_endian", "NRRD0004\ntype: short\ndimension: 3\nsizes: 3 2 2\nencoding: raw\n\n" + good,
         "\"endian\" is missing"},
        {"endian",
         header("int16", false, "raw")
                 .replace(header("int16", false, "raw").find("little"), 6, "middle") +
             good,
         "endian \"middle\""},
        {"no_blank",
         "NRRD0004\ntype: short\ndimension: 3\nsizes: 3 2 2\nencoding: raw\n"
         "endian: little",
         "without the blank line"},
        {"twice", "NRRD0004\ntype: short\ntype: short\n\n", "\"type\" is given twice"},
        {"not_field", "NRRD0004\ntype short\n\n", "is not \"field: value\""},
        {"directions", header("int16", false, "raw", "space directions: (1,0,0) (0,1,0)\n") + good,
         "gives 2 vectors for dimension 3"},
        {"direction_2d",
         header("int16", false, "raw", "space directions: (1,0) (0,1,0) (0,0,1)\n") + good,
         "has 2 components"},
        {"degenerate",
         header("int16", false, "raw", "space directions: (1,0,0) (2,0,0) (0,0,1)\n") + good,
         "degenerate"},
        {"origin", header("int16", false, "raw", "space origin: (1,x,0)\n") + good,
         "\"x\" is not a number"},
        {"byte_skip", header("int16", false, "raw", "byte skip: 100\n") + good,
         "byte skip 100 is past"},
        {"data_file", header("int16", false, "raw", "data file: missing.raw\n"), "missing.raw"},
        {"data_list", header("int16", false, "raw", "data file: LIST\n"), "one data file"},
        {"ascii_short", header("int16", false, "ascii") + "1 2 3", "ends after 3 of 12 samples"},
        {"ascii_word", header("int16", false, "ascii") + "1 2 three", "is not a number"},
        {"hex", header("int16", false, "hex") + "0g", "not a hex digit"},
    };
    for (const Case& c : cases) {
        const fs::path p = tmpDir() / ("bad_" + c.name + ".nrrd");
        writeFile(p, c.file);
        const std::string e = errorOf(p);
        EXPECT_NE(e.find(c.expected), std::string::npos) << c.name << ": " << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << c.name << ": " << e;
        if (c.name != "data_file") {
            EXPECT_EQ(e.rfind(p.string(), 0), 0u) << c.name << ": " << e;
        }
    }
    // A folder, or a missing file, is refused like any input.
    // A folder is read as a DICOM series: this one holds none.
    EXPECT_NE(errorOf(tmpDir()).find("holds no DICOM files"), std::string::npos);
    EXPECT_NE(errorOf(tmpDir() / "absent.nrrd").find("no such file"), std::string::npos);
}

TEST(VolumeIo, RawSamplesWithAJsonSidecar) {
    const fs::path dir = tmpDir() / "raw";
    fs::create_directories(dir);
    writeFile(dir / "ct.raw", samples("uint16", true, "raw"));
    writeFile(dir / "ct.json", R"({"sizes": [3, 2, 2], "type": "uint16", "endian": "big",
                                   "spacing": [0.5, 0.5, 2], "origin": [1, 2, 3], "units": "mm"})");
    for (const fs::path& p : {dir / "ct.raw", dir / "ct.json"}) {
        const Volume v = readVolume(p);
        EXPECT_EQ(v.size, glm::ivec3(3, 2, 2));
        EXPECT_EQ(v.at(2, 1, 1), 111.0f);
        EXPECT_EQ(v.toWorld.apply({2, 1, 1}), glm::dvec3(2.0, 2.5, 5.0));
        EXPECT_EQ(v.units, "mm");
    }
    // A gzip data file named by the sidecar.
    writeFile(dir / "ct.gz", gzipOf(samples("float", false, "raw")));
    writeFile(dir / "g.json", R"({"sizes": [3, 2, 2], "type": "float", "endian": "little",
                                  "encoding": "gzip", "data file": "ct.gz"})");
    EXPECT_EQ(readVolume(dir / "g.json").at(1, 0, 0), -1.0f);
    // Refusals.
    writeFile(dir / "lone.raw", "abc");
    EXPECT_NE(errorOf(dir / "lone.raw").find("need a JSON sidecar"), std::string::npos);
    writeFile(dir / "bad.json", R"({"sizes": [3, 2], "type": "uint16"})");
    EXPECT_NE(errorOf(dir / "bad.json").find("\"sizes\" must be an array of 3 numbers"),
              std::string::npos);
    writeFile(dir / "bad.json", R"({"sizes": [3, 2, 2], "type": "uint16"})");
    EXPECT_NE(errorOf(dir / "bad.json").find("\"endian\" is missing"), std::string::npos);
    writeFile(dir / "bad.json", R"({"sizes": [3, 2, 2], "type": "uint16", "endian": "big",
                                    "data file": "ct.raw", "spacing": [1, 0, 1]})");
    EXPECT_NE(errorOf(dir / "bad.json").find("non-zero"), std::string::npos);
    writeFile(dir / "bad.json", "{\"sizes\": [3, 2, 2,");
    EXPECT_NE(errorOf(dir / "bad.json").find("is not JSON"), std::string::npos);
}

TEST(VolumeIo, WrittenNrrdReadsBackBitForBit) {
    Volume v;
    v.size = {5, 4, 3};
    for (int n = 0; n < 60; ++n) v.values.push_back(std::sin(float(n)) * 1000.0f);
    v.toWorld.axes = glm::dmat3(0.7, 0.1, 0, 0, 0.7, 0, 0, 0, 1.25);
    v.toWorld.origin = {-3.5, 2, 1e-3};
    v.units = "mm";
    for (const bool gzip : {false, true}) {
        const fs::path p = tmpDir() / (gzip ? "w_gz.nrrd" : "w_raw.nrrd");
        writeNrrd(p, v, gzip);
        const Volume r = readVolume(p);
        EXPECT_EQ(r.size, v.size);
        EXPECT_EQ(r.values, v.values);
        EXPECT_EQ(r.toWorld.axes, v.toWorld.axes);
        EXPECT_EQ(r.toWorld.origin, v.toWorld.origin);
        EXPECT_EQ(r.units, "mm");
    }
    // A CT's int16 samples are written as int16: rounded, clamped.
    v.storedType = VoxelType::Int16;
    v.values[0] = 40000.0f;
    const fs::path p = tmpDir() / "w_i16.nrrd";
    writeNrrd(p, v, true);
    const Volume r = readVolume(p);
    EXPECT_EQ(r.storedType, VoxelType::Int16);
    EXPECT_EQ(r.values[0], 32767.0f);
    for (std::size_t i = 1; i < v.values.size(); ++i)
        ASSERT_EQ(r.values[i], std::round(v.values[i]));
}

TEST(VolumeIo, StatsRangeMeanAndPercentiles) {
    Volume v;
    v.size = {100, 100, 10};
    for (int n = 0; n < 100000; ++n) v.values.push_back(float(n % 1000)); // a uniform ramp
    v.values[5] = std::nanf("");
    const VolumeStats s = volumeStats(v);
    EXPECT_EQ(s.nonFinite, 1u);
    EXPECT_EQ(s.min, 0.0f);
    EXPECT_EQ(s.max, 999.0f);
    EXPECT_NEAR(s.mean, 499.5, 0.01);
    ASSERT_EQ(s.percentiles.size(), 7u);
    // The exact order statistics, from a sorted copy; values 0.001 apart so that many share
    // a histogram bin.
    for (float& x : v.values) x = x * 1e-3f + 7.0f;
    std::vector<float> sorted;
    for (const float x : v.values)
        if (std::isfinite(x)) sorted.push_back(x);
    std::sort(sorted.begin(), sorted.end());
    const VolumeStats fine = volumeStats(v);
    for (const auto& p : fine.percentiles)
        EXPECT_EQ(p.value,
                  sorted[std::size_t(std::llround(p.p / 100.0 * double(sorted.size() - 1)))])
            << p.p;
}

TEST(VolumeIo, TheStentCt) {
    const fs::path stent = fs::path(CHIARO_SHARED_DATA) / "volume/stent.nrrd";
    if (!fs::exists(stent)) GTEST_SKIP() << stent << " is absent";
    const Volume v = readVolume(stent);
    EXPECT_EQ(v.size, glm::ivec3(128, 128, 256));
    const VolumeStats s = volumeStats(v);
    EXPECT_GE(s.min, 0.0f);
    EXPECT_LE(s.max, 1.0f);
    EXPECT_EQ(s.nonFinite, 0u);
}
