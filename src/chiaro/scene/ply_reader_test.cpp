// The strict PLY reader: the three encodings, every scalar type, polygons, the vertex
// properties under their common names, and bad files (the cases that crashed, aborted or
// hung assimp) refused in one line naming the file, with nothing allocated for counts the
// file cannot hold.
#include "chiaro/core/error.h"
#include "chiaro/io/mesh_export.h"
#include "chiaro/scene/mesh_import.h"
#include "chiaro/scene/ply_reader.h"
#include "chiaro/scene/procedural.h"
#include "chiaro/testing/test_util.h"

#include <cstring>
#include <fstream>
#include <glm/geometric.hpp>
#include <gtest/gtest.h>

using namespace chiaro;

namespace {

constexpr std::size_t kLimit = std::size_t(1) << 27;

void writeBytes(const std::filesystem::path& p, const std::string& bytes) {
    std::ofstream(p, std::ios::binary) << bytes;
}

std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

template <class T>
void put(std::string& out, T v, bool bigEndian) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (bigEndian) std::reverse(b, b + sizeof(T));
    out.append(b, sizeof(T));
}

// The message of readPly's error, or "" when it reads the file.
std::string error(const std::filesystem::path& p) {
    try {
        readPly(p, kLimit);
    } catch (const IoError& e) {
        return e.what();
    }
    return "";
}

} // namespace

// A unit square as one quad (fan-triangulated) with normals and UVs (s, t), and a triangle
// under it, in ASCII: positions, normals and UVs as written, two faces -> three triangles.
TEST(PlyReader, AsciiQuadsAreFanTriangulatedWithNormalsAndUvs) {
    const auto dir = chiaro::testing::tempDir("ply_ascii");
    writeBytes(dir / "q.ply", "ply\r\nformat ascii 1.0\r\ncomment a quad\r\n"
                              "element vertex 5\r\nproperty float x\r\nproperty float y\r\n"
                              "property float z\r\nproperty float nx\r\nproperty float ny\r\n"
                              "property float nz\r\nproperty float s\r\nproperty float t\r\n"
                              "element face 2\r\nproperty list uchar int vertex_indices\r\n"
                              "end_header\r\n"
                              "0 0 0 0 0 2 0 0\r\n1 0 0 0 0 2 1 0\r\n1 1 0 0 0 2 1 1\r\n"
                              "0 1 0 0 0 2 0 1\r\n0.5 0.5 -1 0 0 -1 0.5 0.5\r\n"
                              "4 0 1 2 3\r\n3 0 4 1\r\n");
    PlyReport report;
    const Mesh m = readPly(dir / "q.ply", kLimit, &report);
    ASSERT_EQ(m.vertexCount(), 5u);
    ASSERT_EQ(m.triangleCount(), 3u);
    EXPECT_EQ(m.triangles[0], glm::uvec3(0, 1, 2));
    EXPECT_EQ(m.triangles[1], glm::uvec3(0, 2, 3));
    EXPECT_EQ(m.triangles[2], glm::uvec3(0, 4, 1));
    ASSERT_TRUE(m.hasNormals());
    EXPECT_EQ(m.normals[0], glm::vec3(0, 0, 1)); // normalised on the way in
    ASSERT_TRUE(m.hasUvs());
    EXPECT_EQ(m.uvs[2], glm::vec2(1, 1));
    EXPECT_EQ(m.positions[4], glm::vec3(0.5f, 0.5f, -1));
    EXPECT_EQ(report.faces, 2u);
    EXPECT_EQ(report.polygons, 1u);
    EXPECT_FALSE(report.binary);
}

// Big-endian binary with every scalar type: int16 and double positions, an int8 and a
// uint32 property that are skipped, a ushort list count with int32 indices, an extra list,
// and an element the reader does not know.
TEST(PlyReader, BinaryBigEndianWithEveryScalarType) {
    const auto dir = chiaro::testing::tempDir("ply_binary_be");
    std::string f = "ply\nformat binary_big_endian 1.0\nelement vertex 3\n"
                    "property short x\nproperty double y\nproperty int8 flag\n"
                    "property float32 z\nproperty uint id\nproperty uchar red\n"
                    "element face 1\nproperty ushort skipme\n"
                    "property list ushort int vertex_index\n"
                    "property list uint8 float texcoord\n"
                    "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
    const double ys[3] = {0.25, -1.5, 1e3};
    for (int v = 0; v < 3; ++v) {
        put(f, std::int16_t(-v * 1000), true);
        put(f, ys[v], true);
        put(f, std::int8_t(-1), true);
        put(f, float(v) * 0.5f, true);
        put(f, std::uint32_t(4000000000u), true);
        put(f, std::uint8_t(255), true);
    }
    put(f, std::uint16_t(7), true);
    put(f, std::uint16_t(3), true);
    for (int i : {2, 1, 0}) put(f, std::int32_t(i), true);
    put(f, std::uint8_t(2), true);
    put(f, 0.5f, true);
    put(f, 0.5f, true);
    put(f, std::int32_t(0), true);
    put(f, std::int32_t(1), true);
    writeBytes(dir / "be.ply", f);
    PlyReport report;
    const Mesh m = readPly(dir / "be.ply", kLimit, &report);
    ASSERT_EQ(m.vertexCount(), 3u);
    EXPECT_EQ(m.positions[1], glm::vec3(-1000, -1.5f, 0.5f));
    EXPECT_EQ(m.positions[2], glm::vec3(-2000, 1000, 1));
    ASSERT_EQ(m.triangleCount(), 1u);
    EXPECT_EQ(m.triangles[0], glm::uvec3(2, 1, 0));
    EXPECT_FALSE(m.hasNormals());
    EXPECT_TRUE(report.binary);
}

// Our own writer's files (little-endian and ASCII) read back exactly, through importMesh
// (which keeps the file's normals).
TEST(PlyReader, ReadsBackOurWriterThroughImportMesh) {
    const auto dir = chiaro::testing::tempDir("ply_roundtrip");
    const Mesh sphere = makeSphere({1, 2, 3}, 0.5f, 12);
    const MeshExport e{
        sphere.positions, sphere.normals, {}, sphere.triangles, {}, {}, nullptr, {}, {}};
    writePly(dir / "b.ply", e, PlyFormat::Binary);
    writePly(dir / "a.ply", e, PlyFormat::Ascii);
    for (const char* name : {"b.ply", "a.ply"}) {
        MeshReport report;
        const Mesh m = importMesh(dir / name, {}, &report);
        ASSERT_EQ(m.triangleCount(), sphere.triangleCount()) << name;
        ASSERT_EQ(m.vertexCount(), sphere.vertexCount()) << name;
        EXPECT_FALSE(report.normalsComputed) << name;
        for (std::size_t v = 0; v < m.vertexCount(); ++v) {
            ASSERT_NEAR(glm::length(m.positions[v] - sphere.positions[v]), 0.0f, 1e-6f) << name;
            ASSERT_NEAR(glm::length(m.normals[v] - sphere.normals[v]), 0.0f, 1e-6f) << name;
        }
    }
}

// The files that crashed, aborted or hung assimp: each is one line naming the file.
TEST(PlyReader, BadFilesAreOneLineErrors) {
    const auto dir = chiaro::testing::tempDir("ply_bad");
    const std::string header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                               "property float y\nproperty float z\n"
                               "element face 1\nproperty list uchar int vertex_indices\n"
                               "end_header\n";
    const std::string vertices = "0 0 0\n1 0 0\n0 1 0\n";
    const struct {
        const char* name;
        std::string bytes;
        const char* words;
    } cases[] = {
        {"format_only.ply", "ply\nformat ascii 1.0", "no end_header"},
        {"no_end_header.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n",
         "no end_header"},
        {"not_ply.ply", "solid cube\n", "not a PLY"},
        {"huge_count.ply",
         "ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\n"
         "property float x\nproperty float y\nproperty float z\nend_header\n",
         "has room for at most"},
        {"index_out_of_range.ply", header + vertices + "3 0 1 7\n", "refers to vertex 7"},
        {"negative_index.ply", header + vertices + "3 0 -1 2\n", "whole number"},
        {"bad_token.ply", header + "0 0 0\n1 zero 0\n0 1 0\n3 0 1 2\n", "'zero' is not a number"},
        // Long enough for the counts (spaces), but a value short: cut in the middle of a vertex.
        {"truncated.ply", header + "0 0 0\n1 0 0\n0            1\n", "ends before"},
        {"count_too_big.ply", header + "0 0 0\n1 0", "has room for at most"},
        {"huge_list.ply", header + vertices + "255 0 1 2\n", "longer than the rest"},
        {"unknown_format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n",
         "unknown format"},
        {"no_xyz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float a\nend_header\n1\n",
         "no x, y and z"},
        {"float_count.ply",
         "ply\nformat ascii 1.0\nelement face 1\nproperty list float int vertex_indices\n"
         "end_header\n",
         "property list"},
    };
    for (const auto& c : cases) {
        writeBytes(dir / c.name, c.bytes);
        const std::string message = error(dir / c.name);
        EXPECT_NE(message.find(c.name), std::string::npos) << c.name << ": " << message;
        EXPECT_NE(message.find(c.words), std::string::npos) << c.name << ": " << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << c.name << ": " << message;
    }
    // A face of no vertices is dropped and counted, not an abort; with nothing left,
    // importMesh says so.
    writeBytes(dir / "empty_face.ply", header + vertices + "0\n");
    PlyReport report;
    EXPECT_EQ(readPly(dir / "empty_face.ply", kLimit, &report).triangleCount(), 0u);
    EXPECT_EQ(report.smallFaces, 1u);
    EXPECT_THROW(importMesh(dir / "empty_face.ply", {}), IoError);
    // The triangle limit is checked as faces are read.
    writeBytes(dir / "limit.ply", header + vertices + "3 0 1 2\n");
    EXPECT_THROW(readPly(dir / "limit.ply", 0), IoError);
}

// Truncations at every 1/64 of a valid file and 200 byte-flip mutants, binary and ASCII:
// each reads or is refused with an IoError; nothing else escapes (no bad_alloc, no crash,
// no hang: the ASan/UBSan preset runs this too).
TEST(PlyReader, TruncationsAndByteFlipsAreReadOrRefused) {
    const auto dir = chiaro::testing::tempDir("ply_fuzz");
    const Mesh sphere = makeSphere({0, 0, 0}, 1.0f, 8);
    const MeshExport e{
        sphere.positions, sphere.normals, {}, sphere.triangles, {}, {}, nullptr, {}, {}};
    writePly(dir / "b.ply", e, PlyFormat::Binary);
    writePly(dir / "a.ply", e, PlyFormat::Ascii);
    std::size_t refused = 0, read = 0;
    for (const char* name : {"b.ply", "a.ply"}) {
        const std::string good = slurp(dir / name);
        const std::vector<std::string> mutants =
            chiaro::testing::truncationsAndFlips(good, 64, 100, name[0] == 'b' ? 7 : 8);
        for (std::size_t k = 0; k < mutants.size(); ++k) {
            writeBytes(dir / "m.ply", mutants[k]);
            try {
                readPly(dir / "m.ply", kLimit);
                ++read;
            } catch (const IoError&) {
                ++refused;
            } catch (const std::exception& ex) {
                ADD_FAILURE() << name << " mutant " << k << ": " << ex.what();
            }
        }
    }
    EXPECT_GT(refused, 64u); // every truncation short of the whole file, at least
    EXPECT_GT(read, 0u);
}

// A PRT bake's file: further vertex properties t0..t8 and header comments written by
// writePly, read back by name in both encodings; a prefix the file lacks reads as none.
TEST(PlyReader, ExtraVertexPropertiesAndCommentsRoundTrip) {
    const auto dir = chiaro::testing::tempDir("ply_extra");
    const Mesh m = makeBox({0, 0, 0}, {1, 2, 3});
    std::vector<float> t(m.vertexCount() * 9);
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = 0.25f * float(i) - 3.0f;
    const VertexProperty prop{"t", 9, t};
    const std::string comments[] = {"chiaro prt: order 3", "basis: common/sh.glsl"};
    MeshExport view{m.positions, m.normals, {}, m.triangles, {}, {}, nullptr, {}, {}};
    view.extra = std::span<const VertexProperty>(&prop, 1);
    view.comments = comments;
    for (PlyFormat f : {PlyFormat::Binary, PlyFormat::Ascii}) {
        writePly(dir / "t.ply", view, f);
        EXPECT_EQ(slurp(dir / "t.ply").find("comment chiaro: ambient"), std::string::npos);
        PlyReport report;
        PlyVertexProperties extra;
        extra.prefix = "t";
        const Mesh back = readPly(dir / "t.ply", kLimit, &report, &extra);
        ASSERT_EQ(back.vertexCount(), m.vertexCount());
        EXPECT_EQ(extra.count, 9);
        EXPECT_EQ(extra.values, t);
        ASSERT_EQ(report.comments.size(), 2u);
        EXPECT_EQ(report.comments[0], comments[0]);
        EXPECT_EQ(report.comments[1], comments[1]);
        PlyVertexProperties none;
        none.prefix = "q";
        readPly(dir / "t.ply", kLimit, nullptr, &none);
        EXPECT_EQ(none.count, 0);
        EXPECT_TRUE(none.values.empty());
    }
    const VertexProperty wrong{"t", 9, std::span<const float>(t).first(10)};
    view.extra = std::span<const VertexProperty>(&wrong, 1);
    EXPECT_THROW(writePly(dir / "w.ply", view), Error);
}
