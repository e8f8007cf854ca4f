// End-to-end tests of `chiaro view`, run under a private Xvfb (CTest starts one through
// scripts/with-xvfb.sh; without X they skip). The viewer is driven by --script, through the
// same input handlers a person's mouse and keys reach.
#include "cli_test_util.h"

#include <OpenImageIO/imageio.h>
#include <chrono>
#include <cmath>
#include <csignal>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <glm/vec3.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

using namespace chiaro::clitest;
using json = nlohmann::json;

namespace {

fs::path testDir(const std::string& name) {
    const fs::path d = fs::path(CHIARO_TEST_TMP) / ("view_" + name);
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
}

struct Rgb8 {
    int width = 0, height = 0;
    std::vector<std::uint8_t> px; // RGB
};

Rgb8 readPng(const fs::path& p) {
    Rgb8 img;
    auto in = OIIO::ImageInput::open(p.string());
    if (!in) return img;
    const OIIO::ImageSpec& spec = in->spec();
    img.width = spec.width;
    img.height = spec.height;
    std::vector<std::uint8_t> all(std::size_t(spec.width) * spec.height * spec.nchannels);
    in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, all.data());
    img.px.resize(std::size_t(spec.width) * spec.height * 3);
    for (std::size_t i = 0; i < std::size_t(spec.width) * spec.height; ++i)
        for (int c = 0; c < 3; ++c) img.px[i * 3 + c] = all[i * spec.nchannels + c];
    return img;
}

/// The golden's tolerance: at most 0.1 % of the pixels differ by more than 5/255 anywhere.
void expectSameFrame(const Rgb8& a, const Rgb8& b, const std::string& what) {
    ASSERT_EQ(a.width, b.width) << what;
    ASSERT_EQ(a.height, b.height) << what;
    ASSERT_GT(a.width, 0) << what;
    std::size_t over = 0;
    int worst = 0;
    for (std::size_t i = 0; i < a.px.size() / 3; ++i) {
        int d = 0;
        for (int c = 0; c < 3; ++c)
            d = std::max(d, std::abs(int(a.px[i * 3 + c]) - b.px[i * 3 + c]));
        over += d > 5;
        worst = std::max(worst, d);
    }
    EXPECT_LE(double(over), 0.001 * double(a.width) * a.height)
        << what << ": " << over << " pixels differ by more than 5/255 (worst " << worst << ")";
}

double meanDifference(const Rgb8& a, const Rgb8& b) {
    double s = 0;
    for (std::size_t i = 0; i < a.px.size(); ++i) s += std::abs(int(a.px[i]) - int(b.px[i]));
    return s / double(std::max<std::size_t>(a.px.size(), 1));
}

void writeFile(const fs::path& p, const std::string& text) {
    std::ofstream(p) << text;
}

json readJson(const fs::path& p) {
    return json::parse(slurp(p));
}

bool haveDisplay() {
    return std::getenv("DISPLAY") != nullptr;
}

#define REQUIRE_DISPLAY()                                                                          \
    if (!haveDisplay()) GTEST_SKIP() << "no DISPLAY: run through scripts/with-xvfb.sh"

const char* kSize = "--size 320x180";

} // namespace

TEST(RenderCli, ViewerFrameEqualsTheHeadlessRender) {
    REQUIRE_DISPLAY();
    const fs::path d = testDir("parity");
    const CliRun v = runChiaro(
        fmt::format("view {} --ao gtao --frames 10 --screenshot {}", kSize, q(d / "view.png")), d);
    ASSERT_EQ(v.code, 0) << v.err;
    const CliRun r =
        runChiaro(fmt::format("render {} --ao gtao -o {} -q", kSize, q(d / "render.png")), d);
    ASSERT_EQ(r.code, 0) << r.err;
    expectSameFrame(readPng(d / "view.png"), readPng(d / "render.png"), "view vs render");
}

TEST(RenderCli, ViewerFrameReachesTheXScreen) {
    REQUIRE_DISPLAY();
    if (std::system("command -v xwd >/dev/null") != 0) GTEST_SKIP() << "xwd not installed";
    const fs::path d = testDir("xwd");
    writeFile(d / "script.json", fmt::format(R"([{{"wait": 5}}, {{"screenshot": "{0}/frame.png"}},
        {{"stats": "{0}/stats.json"}}, {{"wait-file": "{0}/captured"}}, {{"quit": true}}])",
                                             d.string()));
    // The viewer runs in the background while the X server's own capture is taken.
    const std::string cmd = fmt::format("'{}' view {} --hide-ui --script {} -q >{} 2>&1 &",
                                        CHIARO_EXE, kSize, q(d / "script.json"), q(d / "log"));
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    for (int i = 0; i < 600 && !fs::exists(d / "stats.json"); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_TRUE(fs::exists(d / "stats.json")) << slurp(d / "log");
    std::this_thread::sleep_for(std::chrono::milliseconds(300)); // the swap after the stats
    ASSERT_EQ(std::system(fmt::format("xwd -root -silent -out {}", q(d / "root.xwd")).c_str()), 0);
    writeFile(d / "captured", "");
    // XWD: a big-endian header (its size first), the window name, the colour map, then
    // 32-bit pixels in the header's byte order.
    const std::string x = slurp(d / "root.xwd");
    ASSERT_GT(x.size(), 100u);
    auto card = [&](std::size_t field) {
        const auto* p = reinterpret_cast<const unsigned char*>(x.data()) + 4 * field;
        return std::uint32_t(p[0]) << 24 | std::uint32_t(p[1]) << 16 | std::uint32_t(p[2]) << 8 |
               p[3];
    };
    const std::uint32_t headerSize = card(0), width = card(4), height = card(5),
                        byteOrder = card(7), bitsPerPixel = card(11), bytesPerLine = card(12),
                        colours = card(19);
    ASSERT_TRUE(bitsPerPixel == 24 || bitsPerPixel == 32) << bitsPerPixel;
    const std::size_t bytesPerPixel = bitsPerPixel / 8;
    const std::size_t data = headerSize + 12 * std::size_t(colours);
    ASSERT_GE(x.size(), data + std::size_t(bytesPerLine) * height);
    const json stats = readJson(d / "stats.json");
    const int wx = stats["window"][0], wy = stats["window"][1];
    const Rgb8 frame = readPng(d / "frame.png");
    Rgb8 screen;
    screen.width = frame.width;
    screen.height = frame.height;
    screen.px.resize(frame.px.size());
    for (int y = 0; y < frame.height; ++y)
        for (int xx = 0; xx < frame.width; ++xx) {
            ASSERT_LT(std::uint32_t(wx + xx), width);
            ASSERT_LT(std::uint32_t(wy + y), height);
            const auto* p = reinterpret_cast<const unsigned char*>(x.data()) + data +
                            std::size_t(wy + y) * bytesPerLine +
                            std::size_t(wx + xx) * bytesPerPixel;
            const std::uint32_t v = byteOrder == 0
                                        ? (p[0] | p[1] << 8 | p[2] << 16)
                                        : (p[bytesPerPixel - 1] | p[bytesPerPixel - 2] << 8 |
                                           p[bytesPerPixel - 3] << 16);
            const std::size_t i = (std::size_t(y) * frame.width + xx) * 3;
            screen.px[i] = std::uint8_t(v >> 16);
            screen.px[i + 1] = std::uint8_t(v >> 8);
            screen.px[i + 2] = std::uint8_t(v);
        }
    expectSameFrame(screen, frame, "the X screen vs the viewer's frame");
    for (int i = 0;
         i < 100 && std::system("pgrep -f 'view --size 320x180 --hide-ui' >/dev/null") == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

TEST(RenderCli, ViewerDragOrbitsByTheExpectedAngle) {
    REQUIRE_DISPLAY();
    const fs::path d = testDir("drag");
    // 120 pixels to the right at 0.25°/pixel: the eye swings 30° about the target, about +Y.
    writeFile(d / "script.json", fmt::format(R"([{{"wait": 2}}, {{"stats": "{0}/before.json"}},
        {{"drag": {{"from": [100, 90], "to": [220, 90], "frames": 6}}}}, {{"wait": 3}},
        {{"stats": "{0}/after.json"}}, {{"screenshot": "{0}/view.png"}}])",
                                             d.string()));
    const CliRun v = runChiaro(fmt::format("view {} --script {}", kSize, q(d / "script.json")), d);
    ASSERT_EQ(v.code, 0) << v.err;
    auto vec = [](const json& j) { return glm::vec3(j[0], j[1], j[2]); };
    const json b = readJson(d / "before.json")["camera"], a = readJson(d / "after.json")["camera"];
    const glm::vec3 target = vec(b["target"]), e0 = vec(b["eye"]) - target,
                    e1 = vec(a["eye"]) - vec(a["target"]);
    EXPECT_NEAR(glm::distance(vec(a["target"]), target), 0.0f, 1e-4f);
    EXPECT_NEAR(glm::length(e1), glm::length(e0), 1e-3f);
    EXPECT_NEAR(e1.y, e0.y, 1e-3f); // a horizontal drag keeps the height
    const float turned =
        glm::degrees(std::atan2(e0.x * e1.z - e0.z * e1.x, e0.x * e1.x + e0.z * e1.z));
    EXPECT_NEAR(std::abs(turned), 30.0f, 0.05f);
    // The same camera in chiaro render gives the same frame.
    const glm::vec3 eye = vec(a["eye"]), t = vec(a["target"]);
    const CliRun r = runChiaro(fmt::format("render {} -q -o {} --camera {},{},{},{},{},{},0,1,0,{}",
                                           kSize, q(d / "render.png"), eye.x, eye.y, eye.z, t.x,
                                           t.y, t.z, a["fovy"].get<float>()),
                               d);
    ASSERT_EQ(r.code, 0) << r.err;
    expectSameFrame(readPng(d / "view.png"), readPng(d / "render.png"), "after the drag");
}

TEST(RenderCli, ViewerAoSwitchChangesTheFrameAsTheOptionDoes) {
    REQUIRE_DISPLAY();
    const fs::path d = testDir("ao_off");
    writeFile(d / "script.json", fmt::format(R"([{{"wait": 2}}, {{"screenshot": "{0}/with.png"}},
        {{"set": {{"name": "ao", "value": "none"}}}}, {{"wait": 3}},
        {{"screenshot": "{0}/without.png"}}, {{"set": {{"name": "bloom strength", "value": 0.2}}}},
        {{"screenshot": "{0}/bloom.png"}}, {{"set": {{"name": "bloom strength", "value": 0.04}}}},
        {{"set": {{"name": "ao", "value": "disks-pixel"}}}}, {{"wait": 2}},
        {{"screenshot": "{0}/disks.png"}}, {{"set": {{"name": "indirect", "value": true}}}},
        {{"wait": 2}}, {{"screenshot": "{0}/indirect.png"}},
        {{"set": {{"name": "indirect", "value": false}}}},
        {{"set": {{"name": "bloom strength", "value": 0.2}}}},
        {{"set": {{"name": "ao", "value": "none"}}}}, {{"wait": 2}}])",
                                             d.string()));
    // --screenshot writes the last frame when the script ends by itself.
    const CliRun v = runChiaro(fmt::format("view {} --ambient 40 --ao gtao --script {} "
                                           "--screenshot {}",
                                           kSize, q(d / "script.json"), q(d / "last.png")),
                               d);
    ASSERT_EQ(v.code, 0) << v.err;
    // The room's own ambient is dim: a brighter one makes the AO plain to see.
    const std::string base = fmt::format("render {} -q --ambient 40", kSize);
    ASSERT_EQ(runChiaro(fmt::format("{} -o {}", base, q(d / "r.png")), d).code, 0);
    ASSERT_EQ(runChiaro(fmt::format("{} --ao gtao -o {}", base, q(d / "rao.png")), d).code, 0);
    ASSERT_EQ(
        runChiaro(fmt::format("{} --bloom-strength 0.2 -o {}", base, q(d / "rb.png")), d).code, 0);
    const Rgb8 with = readPng(d / "with.png"), without = readPng(d / "without.png");
    expectSameFrame(with, readPng(d / "rao.png"), "AO on");
    expectSameFrame(without, readPng(d / "r.png"), "AO switched off");
    EXPECT_GT(meanDifference(with, without), 0.5) << "switching AO off changed nothing";
    // The screenshot right after the change already shows it.
    const Rgb8 bloom = readPng(d / "bloom.png");
    expectSameFrame(bloom, readPng(d / "rb.png"), "bloom strength 0.2");
    EXPECT_GT(meanDifference(bloom, without), 0.2) << "the bloom strength changed nothing";
    expectSameFrame(readPng(d / "last.png"), bloom, "--screenshot at the script's end");
    // The object-space AO is one of the choices too, and gives the renderer's frame (per
    // pixel: in the room, whose walls are a few large triangles, per-vertex disks within the
    // local max distance are faint).
    ASSERT_EQ(
        runChiaro(fmt::format("{} --ao disks-pixel -o {}", base, q(d / "rdisks.png")), d).code, 0);
    const Rgb8 disks = readPng(d / "disks.png");
    expectSameFrame(disks, readPng(d / "rdisks.png"), "AO switched to disks-pixel");
    EXPECT_GT(meanDifference(disks, without), 0.5) << "switching to the disks changed nothing";
    ASSERT_EQ(runChiaro(fmt::format("{} --ao disks-pixel --indirect rays -o {}", base,
                                    q(d / "rindirect.png")),
                        d)
                  .code,
              0);
    const Rgb8 indirect = readPng(d / "indirect.png");
    expectSameFrame(indirect, readPng(d / "rindirect.png"), "indirect light switched on");
    EXPECT_GT(meanDifference(indirect, disks), 0.5) << "the indirect light changed nothing";
}

TEST(RenderCli, ViewerSkyMovesTheSunAsTheOptionDoes) {
    REQUIRE_DISPLAY();
    const fs::path d = testDir("sky");
    // The spheres are lit by the default sky; the panel lowers its sun to 8°. Without eye
    // adaptation each frame is exposed for itself, as the still is.
    writeFile(d / "script.json", fmt::format(R"([{{"wait": 2}},
        {{"set": {{"name": "sun elevation", "value": 8}}}}, {{"wait": 2}},
        {{"screenshot": "{0}/view.png"}}, {{"resize": [256, 144]}}, {{"wait": 2}},
        {{"screenshot": "{0}/resized.png"}}])",
                                             d.string()));
    const std::string opts = "builtin:spheres --no-adaptation";
    ASSERT_EQ(
        runChiaro(fmt::format("view {} {} --script {}", opts, kSize, q(d / "script.json")), d).code,
        0);
    ASSERT_EQ(runChiaro(fmt::format("render {} {} --sun-elevation 8 -q -o {}", opts, kSize,
                                    q(d / "render.png")),
                        d)
                  .code,
              0);
    ASSERT_EQ(runChiaro(fmt::format("render {} --size 256x144 --sun-elevation 8 -q -o {}", opts,
                                    q(d / "render-small.png")),
                        d)
                  .code,
              0);
    expectSameFrame(readPng(d / "view.png"), readPng(d / "render.png"), "the sun at 8°");
    expectSameFrame(readPng(d / "resized.png"), readPng(d / "render-small.png"),
                    "the sun at 8° after a rebuild");
}

TEST(RenderCli, ViewerResizesAndReloadsWithoutLeakingGlObjects) {
    REQUIRE_DISPLAY();
    const fs::path d = testDir("leaks");
    json script = json::array({{{"wait", 3}}, {{"stats", (d / "s0.json").string()}}});
    for (int i = 0; i < 20; ++i) {
        script.push_back({{"resize", {200 + 7 * i, 120 + 5 * i}}});
        script.push_back({{"wait", 1}});
    }
    script.push_back({{"resize", {320, 180}}});
    script.push_back({{"wait", 3}});
    script.push_back({{"stats", (d / "s1.json").string()}});
    for (int i = 0; i < 20; ++i) {
        script.push_back({{"open", i % 2 ? "builtin:spheres" : "builtin"}});
        script.push_back({{"wait", 1}});
        if (i == 1) { // the spheres' own count, once, before 18 more loads
            script.push_back({{"wait", 2}});
            script.push_back({{"stats", (d / "spheres.json").string()}});
        }
    }
    script.push_back({{"wait", 3}});
    script.push_back({{"stats", (d / "s2.json").string()}});
    writeFile(d / "script.json", script.dump());
    const CliRun v =
        runChiaro(fmt::format("view {} --ao gtao --script {}", kSize, q(d / "script.json")), d);
    ASSERT_EQ(v.code, 0) << v.err;
    const json s0 = readJson(d / "s0.json"), s1 = readJson(d / "s1.json"),
               s2 = readJson(d / "s2.json");
    EXPECT_EQ(s1["width"], 320);
    EXPECT_EQ(s2["scene"], "builtin:spheres"); // the opens happened
    EXPECT_EQ(s1["gl_names"], s0["gl_names"]) << "20 resizes leaked GL objects";
    EXPECT_EQ(s2["gl_names"], readJson(d / "spheres.json")["gl_names"])
        << "18 more scene loads leaked GL objects";
    EXPECT_EQ(s2["error"], "");
}

TEST(RenderCli, ViewerHotReloadKeepsTheLastGoodProgramAndNamesFileAndLine) {
    REQUIRE_DISPLAY();
    const fs::path d = testDir("reload");
    fs::copy(fs::path(CHIARO_SOURCE_DIR) / "shaders", d / "shaders", fs::copy_options::recursive);
    writeFile(d / "script.json", fmt::format(R"([{{"wait": 2}}, {{"screenshot": "{0}/before.png"}},
        {{"stats": "{0}/ready.json"}}, {{"wait-file": "{0}/broken"}}, {{"reload-shaders": true}},
        {{"wait": 2}}, {{"stats": "{0}/after.json"}}, {{"screenshot": "{0}/after.png"}},
        {{"drop": "builtin:spheres"}}, {{"wait": 2}}, {{"stats": "{0}/dropped.json"}},
        {{"screenshot": "{0}/dropped.png"}}])",
                                             d.string()));
    const std::string cmd =
        fmt::format("'{}' view {} --shader-dir {} --script {} >{} 2>&1", CHIARO_EXE, kSize,
                    q(d / "shaders"), q(d / "script.json"), q(d / "log"));
    std::thread viewer([&] { EXPECT_EQ(std::system(cmd.c_str()), 0); });
    for (int i = 0; i < 600 && !fs::exists(d / "ready.json"); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
    // Line 3 of the tone-mapping shader gets a syntax error.
    const fs::path shader = d / "shaders/passes/tonemap/global_tonemap.comp";
    std::string text = slurp(shader);
    std::size_t pos = 0;
    for (int l = 0; l < 2; ++l) pos = text.find('\n', pos) + 1;
    text.insert(pos, "this is not GLSL;\n");
    writeFile(shader, text);
    writeFile(d / "broken", "");
    viewer.join();
    const json after = readJson(d / "after.json");
    const std::string error = after["error"];
    EXPECT_NE(error.find("global_tonemap.comp:3"), std::string::npos) << error;
    EXPECT_NE(after["shader_status"].get<std::string>().find("last good"), std::string::npos);
    expectSameFrame(readPng(d / "after.png"), readPng(d / "before.png"), "the last good program");
    // A scene that loads but cannot be rendered with the broken shader keeps the old one.
    const json dropped = readJson(d / "dropped.json");
    EXPECT_EQ(dropped["scene"], "builtin");
    EXPECT_NE(dropped["error"].get<std::string>().find("global_tonemap.comp:3"), std::string::npos)
        << dropped["error"];
    expectSameFrame(readPng(d / "dropped.png"), readPng(d / "before.png"), "the scene kept");
}

TEST(RenderCli, ViewerInspectsEveryKindOfTexture) {
    REQUIRE_DISPLAY();
    const fs::path d = testDir("inspect");
    // The spheres under the default sky: the shadow atlas (a depth texture that compares)
    // and the mask, the DFG table (32x32), the padded G-buffer (a guard band), AO at half
    // resolution.
    const char* names[] = {"shadow.atlas",   "shadow.mask",       "env.dfg", "gbuffer.depth",
                           "gbuffer.normal", "gbuffer.viewDepth", "ao",      "hdr",
                           "display"};
    json script = json::array({{{"wait", 2}}});
    for (const char* n : names) {
        script.push_back({{"set", {{"name", "inspect"}, {"value", n}}}});
        script.push_back({{"set", {{"name", "inspect-mode"}, {"value", "full"}}}});
        script.push_back({{"screenshot", (d / (std::string(n) + ".png")).string()}, {"ui", true}});
        script.push_back({{"stats", (d / (std::string(n) + ".json")).string()}});
    }
    writeFile(d / "script.json", script.dump());
    const CliRun v = runChiaro(fmt::format("view builtin:spheres {} --ao gtao --ao-half-res "
                                           "--ao-guard-band 16 --hide-ui --script {}",
                                           kSize, q(d / "script.json")),
                               d);
    ASSERT_EQ(v.code, 0) << v.err;
    for (const char* n : names) {
        const json s = readJson(d / (std::string(n) + ".json"));
        EXPECT_EQ(s["error"], "") << n;
        EXPECT_NE(s["probe"].get<std::string>().find(n), std::string::npos) << n << s["probe"];
        const Rgb8 shot = readPng(d / (std::string(n) + ".png"));
        std::size_t lit = 0;
        for (std::uint8_t c : shot.px) lit += c > 8;
        EXPECT_GT(lit, shot.px.size() / 20) << n << ": the full-window view is black";
    }
}

// The inspector decodes a packed, pre-exposed `hdr` as every pass reads it: its false-colour
// view and its probe match those of the default RGBA16F target.
TEST(RenderCli, ViewerInspectsAPackedHdrTarget) {
    REQUIRE_DISPLAY();
    const fs::path d = testDir("inspect_packed");
    std::map<std::string, Rgb8> shots;
    for (const char* format : {"rgba16f", "rgbe8"}) {
        const std::string stem = std::string("hdr-") + format;
        const json script = json::array({{{"wait", 2}},
                                         {{"set", {{"name", "inspect"}, {"value", "hdr"}}}},
                                         {{"set", {{"name", "inspect-mode"}, {"value", "full"}}}},
                                         {{"screenshot", (d / (stem + ".png")).string()}},
                                         {{"stats", (d / (stem + ".json")).string()}}});
        writeFile(d / "script.json", script.dump());
        const CliRun v = runChiaro(fmt::format("view builtin {} --ev100 7 --hdr-format {} "
                                               "--hide-ui --script {}",
                                               kSize, format, q(d / "script.json")),
                                   d);
        ASSERT_EQ(v.code, 0) << v.err;
        const json st = readJson(d / (stem + ".json"));
        EXPECT_EQ(st["error"], "") << format;
        EXPECT_NE(st["probe"].get<std::string>().find("cd/m²"), std::string::npos) << st["probe"];
        shots[format] = readPng(d / (stem + ".png"));
    }
    expectSameFrame(shots["rgbe8"], shots["rgba16f"], "rgbe8 decoded like rgba16f");
}

TEST(RenderCli, ViewerShowsABadFileAndKeepsItsScene) {
    REQUIRE_DISPLAY();
    const fs::path d = testDir("bad_files");
    writeFile(d / "corrupt.gltf", "{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [");
    writeFile(d / "notris.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    writeFile(d / "nomeshes.gltf", R"({"asset": {"version": "2.0"}, "meshes": [], "nodes": [],
                                       "scenes": [{"nodes": []}]})");
    // One good triangle whose material's texture is not there.
    writeFile(d / "missing.gltf", R"({"asset": {"version": "2.0"},
        "buffers": [{"byteLength": 36,
                     "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
        "bufferViews": [{"buffer": 0, "byteLength": 36}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                       "min": [0, 0, 0], "max": [1, 1, 0]}],
        "images": [{"uri": "nowhere.png"}], "textures": [{"source": 0}],
        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
        "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}], "scene": 0})");
    json script = json::array({{{"wait", 2}}, {{"screenshot", (d / "before.png").string()}}});
    int k = 0;
    for (const char* f : {"corrupt.gltf", "notris.obj", "nomeshes.gltf", "absent.glb"}) {
        script.push_back({{"drop", (d / f).string()}});
        script.push_back({{"wait", 1}});
        script.push_back({{"stats", (d / fmt::format("s{}.json", k++)).string()}});
    }
    script.push_back({{"screenshot", (d / "after.png").string()}});
    // A missing texture is not a failure: the factor stands in, and the window says so.
    script.push_back({{"drop", (d / "missing.gltf").string()}});
    script.push_back({{"wait", 1}});
    script.push_back({{"stats", (d / "missing.json").string()}});
    writeFile(d / "script.json", script.dump());
    const CliRun v = runChiaro(fmt::format("view {} --script {}", kSize, q(d / "script.json")), d);
    ASSERT_EQ(v.code, 0) << v.err;
    k = 0;
    for (const char* f : {"corrupt.gltf", "notris.obj", "nomeshes.gltf", "absent.glb"}) {
        const json s = readJson(d / fmt::format("s{}.json", k++));
        const std::string error = s["error"];
        EXPECT_NE(error.find(f), std::string::npos) << f << ": " << error;
        EXPECT_EQ(error.find('\n'), std::string::npos) << "not one line: " << error;
        EXPECT_EQ(s["scene"], "builtin") << f;
    }
    expectSameFrame(readPng(d / "after.png"), readPng(d / "before.png"), "the scene kept");
    const json missing = readJson(d / "missing.json");
    EXPECT_EQ(missing["error"], "");
    EXPECT_NE(missing["scene"].get<std::string>().find("missing.gltf"), std::string::npos);
    EXPECT_NE(missing["warning"].get<std::string>().find("nowhere.png"), std::string::npos)
        << missing["warning"];
}

TEST(RenderCli, ViewerGroundTruthScoresTheSsao) {
    REQUIRE_DISPLAY();
    const fs::path d = testDir("ground_truth");
    writeFile(d / "script.json",
              fmt::format(R"([{{"wait": 2}}, {{"ground-truth": {{"samples": 32}}}},
        {{"stats": "{0}/stats.json"}}])",
                          d.string()));
    const CliRun v =
        runChiaro(fmt::format("view --size 160x90 --ao gtao --script {}", q(d / "script.json")), d);
    ASSERT_EQ(v.code, 0) << v.err;
    const json s = readJson(d / "stats.json");
    ASSERT_TRUE(s.contains("ground_truth")) << s.dump();
    EXPECT_EQ(s["ground_truth"]["samples"], 32);
    // GTAO against 32-ray Embree AO of the same pixels: ao eval's figures for this scene are
    // RMSE ≈ 0.05; a broken comparison (wrong rows, wrong radius) gives several times that.
    EXPECT_GT(s["ground_truth"]["rmse"].get<double>(), 0.005);
    EXPECT_LT(s["ground_truth"]["rmse"].get<double>(), 0.15);
}

TEST(ViewCli, RefusesBadOptionsBeforeOpeningAWindow) {
    const fs::path d = testDir("usage");
    expectFailure("view --exit", d, 1, "--exit");
    expectFailure(fmt::format("view --frames 2 --screenshot {}", q(d / "x.jpg")), d, 1, "x.jpg");
    expectFailure(fmt::format("view --script {}", q(d / "none.json")), d, 2, "none.json");
    expectFailure("view --bloom-strength 3", d, 1, "--bloom-strength");
}
