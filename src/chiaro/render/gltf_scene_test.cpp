// glTF scenes: the loader's meshes, camera and KHR_lights_punctual lights, then the
// photometry of the rendered file (a 1000 cd light over a ρ = 0.5 plane).
#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/render/renderer.h"
#include "chiaro/scene/gltf_import.h"
#include "chiaro/testing/test_util.h"

#include <cmath>
#include <fstream>
#include <glm/geometric.hpp>
#include <tiny_gltf.h>

using namespace chiaro;
using namespace chiaro::render;

namespace {

// A 40×40 plane at y = 0 (ρ = 0.5, Lambertian: KHR_materials_specular with factor 0), a
// point light and a camera.
void writeTestScene(const std::filesystem::path& path, double intensity,
                    const std::function<void(tinygltf::Material&)>& edit = {}) {
    tinygltf::Model m;
    m.asset.version = "2.0";
    const float pos[] = {-20, 0, 20, 20, 0, 20, 20, 0, -20, -20, 0, -20};
    const float nrm[] = {0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0};
    const std::uint32_t idx[] = {0, 1, 2, 0, 2, 3};
    tinygltf::Buffer buf;
    auto append = [&](const void* p, std::size_t n) {
        const auto* c = static_cast<const unsigned char*>(p);
        const std::size_t off = buf.data.size();
        buf.data.insert(buf.data.end(), c, c + n);
        tinygltf::BufferView v;
        v.buffer = 0;
        v.byteOffset = off;
        v.byteLength = n;
        m.bufferViews.push_back(v);
        return int(m.bufferViews.size() - 1);
    };
    auto accessor = [&](int view, int count, int type, int ctype) {
        tinygltf::Accessor a;
        a.bufferView = view;
        a.count = std::size_t(count);
        a.type = type;
        a.componentType = ctype;
        if (type == TINYGLTF_TYPE_VEC3 && view == 0) {
            a.minValues = {-20, 0, -20};
            a.maxValues = {20, 0, 20};
        }
        m.accessors.push_back(a);
        return int(m.accessors.size() - 1);
    };
    const int pa =
        accessor(append(pos, sizeof(pos)), 4, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT);
    const int na =
        accessor(append(nrm, sizeof(nrm)), 4, TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT);
    const int ia = accessor(append(idx, sizeof(idx)), 6, TINYGLTF_TYPE_SCALAR,
                            TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
    m.buffers.push_back(buf);
    tinygltf::Material mat;
    mat.pbrMetallicRoughness.baseColorFactor = {0.5, 0.5, 0.5, 1};
    mat.pbrMetallicRoughness.metallicFactor = 0;
    mat.pbrMetallicRoughness.roughnessFactor = 1;
    tinygltf::Value::Object spec;
    spec["specularFactor"] = tinygltf::Value(0.0);
    mat.extensions["KHR_materials_specular"] = tinygltf::Value(spec);
    if (edit) edit(mat);
    m.materials.push_back(mat);
    tinygltf::Primitive prim;
    prim.attributes = {{"POSITION", pa}, {"NORMAL", na}};
    prim.indices = ia;
    prim.material = 0;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh mesh;
    mesh.primitives.push_back(prim);
    m.meshes.push_back(mesh);
    tinygltf::Light light;
    light.type = "point";
    light.color = {1, 1, 1};
    light.intensity = intensity;
    m.lights.push_back(light);
    tinygltf::Camera cam;
    cam.type = "perspective";
    cam.perspective.yfov = 50.0 * 3.14159265358979 / 180.0;
    cam.perspective.aspectRatio = 1.5;
    cam.perspective.znear = 0.1;
    cam.perspective.zfar = 100;
    m.cameras.push_back(cam);
    tinygltf::Node plane, lamp, eye;
    plane.mesh = 0;
    lamp.translation = {0.3, 2.0, -0.5};
    tinygltf::Value::Object ext;
    ext["light"] = tinygltf::Value(0);
    lamp.extensions["KHR_lights_punctual"] = tinygltf::Value(ext);
    eye.camera = 0;
    eye.translation = {0, 6, 6};
    const double s = std::sin(-3.14159265358979 / 8), c = std::cos(-3.14159265358979 / 8);
    eye.rotation = {s, 0, 0, c}; // look down 45°: towards the origin
    m.nodes = {plane, lamp, eye};
    tinygltf::Scene scene;
    scene.nodes = {0, 1, 2};
    m.scenes.push_back(scene);
    m.defaultScene = 0;
    tinygltf::TinyGLTF writer;
    ASSERT_TRUE(writer.WriteGltfSceneToFile(&m, path.string(), true, true, true, false));
}

} // namespace

TEST(GltfScene, LightsCameraAndPhotometryFromTheFile) {
    const auto dir = chiaro::testing::tempDir("gltf_scene");
    writeTestScene(dir / "plane.gltf", 1000.0);
    GltfReport report;
    const RenderScene scene = loadGltfScene(dir / "plane.gltf", {}, &report);
    ASSERT_EQ(scene.lights.size(), 1u);
    EXPECT_EQ(scene.lights[0].intensity, 1000.0f);
    EXPECT_NEAR(glm::length(scene.lights[0].position - glm::vec3(0.3f, 2.0f, -0.5f)), 0.0f, 1e-6f);
    ASSERT_TRUE(scene.camera);
    EXPECT_NEAR(glm::dot(glm::normalize(scene.camera->target - scene.camera->eye),
                         glm::normalize(glm::vec3(0, -6, -6))),
                1.0f, 1e-5f);
    EXPECT_EQ(report.triangles, 2u);

    gpu::EglContext context;
    RenderOptions o;
    o.width = 96;
    o.height = 64;
    o.bloom = false;
    Renderer r(scene, o);
    Camera cam = *scene.camera;
    cam.width = o.width;
    cam.height = o.height;
    r.render(cam, 0.0f, true);
    const Image hdr = r.readHdr();
    for (int y = 10; y < o.height; y += 12)
        for (int x = 8; x < o.width; x += 16) {
            const Ray ray = cam.primaryRay(float(x) + 0.5f, float(y) + 0.5f);
            const glm::vec3 p = ray.origin + (-ray.origin.y / ray.direction.y) * ray.direction;
            const glm::vec3 toLight = scene.lights[0].position - p;
            const float r2 = glm::dot(toLight, toLight);
            const float lambert = 0.5f / 3.14159265f * 1000.0f * (toLight.y / std::sqrt(r2)) / r2;
            EXPECT_NEAR(luminance(hdr.rgb(x, y)) / lambert, 1.0f, 0.01f) << x << "," << y;
        }
}

// KHR_materials_transmission, _ior and _volume come in as the material's transmission, IOR
// and thickness; absent, a material is opaque glass-free (transmission 0, IOR 1.5, thin).
TEST(GltfScene, TransmissionIorAndVolumeAreRead) {
    const auto dir = std::filesystem::path(CHIARO_TEST_TMP) / "gltf_transmission";
    std::filesystem::create_directories(dir);
    writeTestScene(dir / "glass.gltf", 10.0, [](tinygltf::Material& mat) {
        tinygltf::Value::Object t, i, v;
        t["transmissionFactor"] = tinygltf::Value(0.75);
        i["ior"] = tinygltf::Value(1.33);
        v["thicknessFactor"] = tinygltf::Value(0.2);
        mat.extensions["KHR_materials_transmission"] = tinygltf::Value(t);
        mat.extensions["KHR_materials_ior"] = tinygltf::Value(i);
        mat.extensions["KHR_materials_volume"] = tinygltf::Value(v);
    });
    const RenderScene glass = loadGltfScene((dir / "glass.gltf").string());
    ASSERT_EQ(glass.objects.size(), 1u);
    EXPECT_FLOAT_EQ(glass.objects[0].material.transmission, 0.75f);
    EXPECT_FLOAT_EQ(glass.objects[0].material.ior, 1.33f);
    EXPECT_TRUE(glass.objects[0].material.thick);
    writeTestScene(dir / "plain.gltf", 10.0);
    const RenderScene plain = loadGltfScene((dir / "plain.gltf").string());
    EXPECT_EQ(plain.objects[0].material.transmission, 0.0f);
    EXPECT_EQ(plain.objects[0].material.ior, 1.5f);
    EXPECT_FALSE(plain.objects[0].material.thick);
}

TEST(GltfScene, BadFilesAreClearErrors) {
    const auto dir = chiaro::testing::tempDir("gltf_scene_bad");
    EXPECT_THROW(loadGltfScene(dir / "missing.gltf"), IoError);
    std::ofstream(dir / "garbage.gltf") << "{ not json";
    try {
        loadGltfScene(dir / "garbage.gltf");
        FAIL();
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("garbage.gltf"), std::string::npos) << e.what();
    }
    std::ofstream(dir / "empty.gltf")
        << R"({"asset": {"version": "2.0"}, "scenes": [{"nodes": []}]})";
    try {
        loadGltfScene(dir / "empty.gltf");
        FAIL();
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("no meshes"), std::string::npos) << e.what();
    }
    // A light with a negative intensity is the file's error (IoError, exit 2), naming it.
    writeTestScene(dir / "negative.gltf", -5.0);
    try {
        loadGltfScene(dir / "negative.gltf");
        FAIL();
    } catch (const UsageError& e) {
        FAIL() << "a bad file is an input error, not a usage error: " << e.what();
    } catch (const IoError& e) {
        EXPECT_NE(std::string(e.what()).find("negative.gltf"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("light"), std::string::npos) << e.what();
    }
}

// A texture whose file is missing: a warning, and the factor alone (flat), not an error.
TEST(GltfScene, MissingTexturesWarnAndFallBackToTheFactor) {
    const auto dir = chiaro::testing::tempDir("gltf_scene_texture");
    writeTestScene(dir / "plane.gltf", 100.0);
    // Point the plane's material at an image file that does not exist.
    tinygltf::TinyGLTF io;
    tinygltf::Model m;
    std::string err, warn;
    ASSERT_TRUE(io.LoadASCIIFromFile(&m, &err, &warn, (dir / "plane.gltf").string())) << err;
    tinygltf::Image img;
    img.uri = "missing.png";
    m.images.push_back(img);
    tinygltf::Texture tex;
    tex.source = 0;
    m.textures.push_back(tex);
    m.materials[0].pbrMetallicRoughness.baseColorTexture.index = 0;
    ASSERT_TRUE(
        io.WriteGltfSceneToFile(&m, (dir / "textured.gltf").string(), false, true, true, false));
    GltfReport report;
    const RenderScene scene = loadGltfScene(dir / "textured.gltf", {}, &report);
    EXPECT_TRUE(scene.textures.empty());
    ASSERT_FALSE(report.warnings.empty());
    EXPECT_NE(report.warnings.front().find("missing"), std::string::npos)
        << report.warnings.front();
    EXPECT_EQ(scene.objects.at(0).material.baseColorTexture, -1);
    EXPECT_EQ(scene.objects.at(0).material.baseColor, glm::vec3(0.5f));
}

TEST(GltfScene, TexturesOfTheDamagedHelmetLoad) {
    const auto path = chiaro::testing::sharedData("mesh/DamagedHelmet/DamagedHelmet.gltf");
    CHIARO_SKIP_WITHOUT(path);
    GltfReport report;
    const RenderScene scene = loadGltfScene(path, {}, &report);
    EXPECT_EQ(scene.textures.size(), 5u); // albedo, metal-roughness, normal, emissive, AO
    const Material& m = scene.objects.at(0).material;
    EXPECT_GE(m.baseColorTexture, 0);
    EXPECT_GE(m.normalTexture, 0);
    EXPECT_GE(m.occlusionTexture, 0);
    EXPECT_TRUE(report.warnings.empty());
}

// Sponza (decimated) has no NORMAL attribute: as the glTF specification asks, it gets flat
// normals, each corner the normal of its own face, and a warning says so.
TEST(GltfScene, PrimitivesWithoutNormalsGetFlatNormals) {
    const auto path = chiaro::testing::sharedData("mesh/sponza_decimated_187k.glb");
    CHIARO_SKIP_WITHOUT(path);
    GltfReport report;
    const RenderScene scene = loadGltfScene(path, {}, &report);
    ASSERT_FALSE(report.warnings.empty());
    EXPECT_NE(report.warnings.back().find("flat normals"), std::string::npos)
        << report.warnings.back();
    const Mesh& mesh = scene.objects.at(0).mesh;
    ASSERT_TRUE(mesh.hasNormals());
    std::size_t bent = 0, checked = 0;
    for (std::size_t t = 0; t < mesh.triangleCount(); t += 37, ++checked) {
        const glm::vec3 f = faceNormal(mesh, t);
        for (int k = 0; k < 3; ++k)
            bent += glm::dot(mesh.normals[mesh.triangles[t][k]], f) < 0.9999f;
    }
    EXPECT_GT(checked, 1000u);
    EXPECT_EQ(bent, 0u);
}
