#include "chiaro/core/error.h"
#include "chiaro/io/mesh_export.h"
#include "chiaro/testing/test_util.h"

#include <cstring>
#include <fstream>
#include <sstream>
#include <tiny_gltf.h>

using namespace chiaro;

namespace {
struct Tri {
    std::vector<glm::vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 0, -1}};
    std::vector<glm::vec3> n = {{0, 1, 0}, {0, 1, 0}, {0, 1, 0}};
    std::vector<glm::vec2> uv = {{0, 0}, {1, 0}, {0, 1}};
    std::vector<glm::uvec3> t = {{0, 1, 2}};
    std::vector<float> ao = {0.25f, 0.5f, 1.0f};
    std::vector<glm::vec3> bent = {{0, 1, 0}, {0.6f, 0.8f, 0}, {0, 0.8f, 0.6f}};
    MeshExport view() const { return {p, n, uv, t, ao, bent, nullptr, {}, {}}; }
};
std::string slurp(const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}
} // namespace

TEST(MeshExport, PlyBinaryAndAsciiCarryTheAoProperties) {
    const auto dir = chiaro::testing::tempDir("mesh_export_ply");
    const Tri tri;
    writePly(dir / "b.ply", tri.view(), PlyFormat::Binary);
    writePly(dir / "a.ply", tri.view(), PlyFormat::Ascii);
    const std::string b = slurp(dir / "b.ply"), a = slurp(dir / "a.ply");
    const std::string props = "property float x\nproperty float y\nproperty float z\nproperty "
                              "float nx\nproperty float ny\nproperty float nz\nproperty float "
                              "ao\nproperty float bnx\nproperty float bny\nproperty float bnz\n";
    EXPECT_NE(b.find(props), std::string::npos);
    EXPECT_NE(a.find(props), std::string::npos);
    // Binary body: 3 vertices × 10 floats, then 1 face of 1 + 3×4 bytes.
    const std::size_t body = b.find("end_header\n") + 11;
    ASSERT_EQ(b.size() - body, 3u * 40u + 13u);
    float v1[10];
    std::memcpy(v1, b.data() + body + 40, 40);
    EXPECT_EQ(v1[0], 1.0f);
    EXPECT_EQ(v1[6], 0.5f);
    EXPECT_EQ(v1[7], 0.6f);
    std::istringstream ascii(a.substr(a.find("end_header\n") + 11));
    float x[10];
    for (int row = 0; row < 2; ++row)
        for (float& f : x) ascii >> f;
    EXPECT_EQ(x[6], 0.5f);
}

TEST(MeshExport, GltfRoundTripsWithColourBentNormalAndOcclusionTexture) {
    const auto dir = chiaro::testing::tempDir("mesh_export_gltf");
    const Tri tri;
    Image map(8, 8, 1);
    for (std::size_t i = 0; i < map.pixelCount(); ++i) map.data()[i] = 0.5f;
    MeshExport view = tri.view();
    view.occlusionMap = &map;
    for (const char* name : {"m.glb", "m.gltf"}) {
        writeGltf(dir / name, view);
        tinygltf::TinyGLTF loader;
        tinygltf::Model model;
        std::string err, warn;
        const bool ok = std::string(name).ends_with(".glb")
                            ? loader.LoadBinaryFromFile(&model, &err, &warn, (dir / name).string())
                            : loader.LoadASCIIFromFile(&model, &err, &warn, (dir / name).string());
        ASSERT_TRUE(ok) << err;
        const auto& prim = model.meshes.at(0).primitives.at(0);
        for (const char* attr : {"POSITION", "NORMAL", "TEXCOORD_0", "COLOR_0", "_BENT_NORMAL"})
            EXPECT_TRUE(prim.attributes.count(attr)) << attr;
        const auto& colour = model.accessors[std::size_t(prim.attributes.at("COLOR_0"))];
        const auto& view0 = model.bufferViews[std::size_t(colour.bufferView)];
        float rgb[3];
        std::memcpy(rgb, model.buffers[0].data.data() + view0.byteOffset + 12, 12);
        EXPECT_EQ(rgb[0], 0.5f);
        // UV origin flipped to glTF's top-left.
        const auto& uvs = model.accessors[std::size_t(prim.attributes.at("TEXCOORD_0"))];
        float uv[2];
        std::memcpy(uv,
                    model.buffers[0].data.data() +
                        model.bufferViews[std::size_t(uvs.bufferView)].byteOffset,
                    8);
        EXPECT_EQ(uv[1], 1.0f);
        EXPECT_EQ(model.materials.at(0).occlusionTexture.index, 0);
        ASSERT_EQ(model.images.size(), 1u);
        EXPECT_EQ(model.images[0].width, 8); // tinygltf decoded our PNG
        EXPECT_EQ(model.images[0].image[0], 128);
    }
    EXPECT_THROW(writeGltf(dir / "m.obj", view), UsageError);
}

// Extra vertex properties travel in glTF as VEC4 attributes, four values at a time, the last
// padded with zeros.
TEST(MeshExport, GltfPacksExtraPropertiesIntoVec4Attributes) {
    const auto dir = chiaro::testing::tempDir("mesh_export_extra");
    const Tri tri;
    std::vector<float> t(3 * 9);
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = float(i);
    const VertexProperty prop{"prt", 9, t};
    MeshExport view = tri.view();
    view.extra = std::span<const VertexProperty>(&prop, 1);
    writeGltf(dir / "p.glb", view);
    tinygltf::TinyGLTF loader;
    tinygltf::Model model;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, (dir / "p.glb").string())) << err;
    const auto& prim = model.meshes.at(0).primitives.at(0);
    for (const char* attr : {"_PRT_0", "_PRT_1", "_PRT_2"})
        ASSERT_TRUE(prim.attributes.count(attr)) << attr;
    EXPECT_FALSE(prim.attributes.count("_PRT_3"));
    const auto& last = model.accessors[std::size_t(prim.attributes.at("_PRT_2"))];
    EXPECT_EQ(last.type, TINYGLTF_TYPE_VEC4);
    const auto& bv = model.bufferViews[std::size_t(last.bufferView)];
    float v[4];
    std::memcpy(v, model.buffers[0].data.data() + bv.byteOffset + 16, 16); // vertex 1
    EXPECT_EQ(v[0], 17.0f);                                                // t8 of vertex 1
    EXPECT_EQ(v[1], 0.0f);
    EXPECT_EQ(v[3], 0.0f);
}
