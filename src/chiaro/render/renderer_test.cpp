// The whole frame on llvmpipe: the built-in scene against a golden image, eye adaptation
// walking from the dim room into the sunlit yard, and the refusals.
#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/io/image_io.h"
#include "chiaro/render/passes/glare/glare_presets.h"
#include "chiaro/render/renderer.h"
#include "chiaro/render/test_scenes.h"
#include "chiaro/scene/builtin_scene.h"
#include "chiaro/scene/camera_path.h"
#include "chiaro/scene/procedural.h"
#include "chiaro/testing/test_util.h"
#include "chiaro/tonemap/global_tone_map.h"

#include <cstdlib>
#include <filesystem>
#include <glm/geometric.hpp>
#include <limits>
#include <map>
#include <memory>

using namespace chiaro;
using namespace chiaro::render;

namespace {
Image toImage(const EncodedImage& e) {
    Image img(e.width, e.height, 3);
    for (std::size_t i = 0; i < img.pixelCount() * 3; ++i)
        img.data()[i] = float(e.bytes8[i]) / 255.0f;
    return img;
}
} // namespace

// Golden image of the built-in scene at 320×180 (Mesa llvmpipe, Debian 12). Tolerance in
// two parts: a pixel fails when a channel differs by more than 5/255, and at most 0.1% of
// the pixels may fail. On failure actual/expected/diff PNGs are written beside the test
// output. Regenerate only on purpose (CHIARO_UPDATE_GOLDEN=1), saying why in the commit.
TEST(Renderer, BuiltinSceneMatchesTheGoldenImage) {
    gpu::EglContext context;
    RenderOptions o;
    o.width = 320;
    o.height = 180;
    o.adaptation = false;
    const RenderScene scene = builtinScene();
    Renderer r(scene, o);
    r.render(cameraOnPath(scene, 0.0f, o.width, o.height), 0.0f, true);
    context.check("frame");
    const EncodedImage actual = r.readDisplay();
    const std::filesystem::path golden =
        std::filesystem::path(CHIARO_SOURCE_DIR) / "src/chiaro/render/golden/builtin_320x180.png";
    if (std::getenv("CHIARO_UPDATE_GOLDEN")) {
        writeEncoded(golden, actual);
        GTEST_SKIP() << "golden image regenerated: " << golden;
    }
    ASSERT_TRUE(std::filesystem::exists(golden)) << golden;
    ReadOptions ro;
    const Image expected = readImage(golden, ro);
    ASSERT_EQ(expected.width(), o.width);
    const Image got = toImage(actual);
    Image diff(o.width, o.height, 3);
    std::size_t failing = 0;
    float worst = 0;
    for (std::size_t i = 0; i < got.pixelCount(); ++i) {
        float d = 0;
        for (int c = 0; c < 3; ++c)
            d = std::max(d, std::abs(got.data()[3 * i + std::size_t(c)] -
                                     expected.data()[3 * i + std::size_t(c)]));
        worst = std::max(worst, d);
        failing += d > 5.0f / 255.0f;
        for (int c = 0; c < 3; ++c) diff.data()[3 * i + std::size_t(c)] = std::min(1.0f, 10.0f * d);
    }
    std::cout << "golden: " << failing << " pixels over 5/255, worst " << worst * 255 << "/255\n";
    if (failing > got.pixelCount() / 1000) {
        const auto dir = chiaro::testing::tempDir("golden_builtin");
        writeEncoded(dir / "actual.png", actual);
        writeImage(dir / "expected.png", expected);
        writeImage(dir / "diff.png", diff);
        ADD_FAILURE() << failing << " pixels differ by more than 5/255; see " << dir;
    }
}

TEST(Renderer, EyeAdaptsWalkingFromTheRoomIntoTheSun) {
    gpu::EglContext context;
    RenderOptions o;
    o.width = 96;
    o.height = 54;
    const RenderScene scene = builtinScene();
    Renderer r(scene, o);
    std::vector<float> ev;
    const int frames = 30;
    for (int f = 0; f < frames; ++f) {
        r.render(cameraOnPath(scene, float(f) / float(frames - 1), o.width, o.height), 0.1f,
                 f == 0);
        ev.push_back(r.adaptation().ev100);
    }
    context.check("sequence");
    EXPECT_GT(ev.back() - ev.front(), 3.0f) << "outdoors is several stops brighter";
    // Inertia: adapting to light takes time constants, not one frame.
    const render::AdaptationState last = r.adaptation();
    EXPECT_GT(last.adaptedLuminance, 0.0f);
    EXPECT_NEAR(last.exposure, 0.18f / last.adaptedLuminance, 1e-6f);
}

TEST(Renderer, ManualEv100PinsTheExposure) {
    gpu::EglContext context;
    RenderOptions o;
    o.width = 64;
    o.height = 36;
    o.ev100 = 10.0f;
    const RenderScene scene = builtinScene();
    Renderer r(scene, o);
    r.render(cameraOnPath(scene, 0.0f, o.width, o.height), 0.0f, true);
    EXPECT_NEAR(r.adaptation().ev100, 10.0f, 1e-4f);
}

TEST(Renderer, LuminanceHistogramCountsEveryLitPixelInItsBin) {
    gpu::EglContext context;
    RenderOptions o;
    o.width = 64;
    o.height = 36;
    const RenderScene scene = builtinScene();
    Renderer r(scene, o);
    r.render(cameraOnPath(scene, 0.0f, o.width, o.height), 0.0f, true);
    const std::vector<std::uint32_t> bins = r.luminanceHistogram();
    ASSERT_EQ(bins.size(), std::size_t(kLuminanceHistogramBins));
    double total = 0;
    int lo = -1, hi = -1;
    for (int i = 0; i < kLuminanceHistogramBins; ++i) {
        total += bins[std::size_t(i)];
        if (bins[std::size_t(i)] && lo < 0) lo = i;
        if (bins[std::size_t(i)]) hi = i;
    }
    const LuminanceResult lum = r.luminance();
    EXPECT_EQ(total, lum.positivePixels);
    // The darkest and brightest pixels fall in the first and last occupied bins.
    auto bin = [](float L) {
        return int((std::log2(L) - kLuminanceHistogramLog2Min) / kLuminanceBinStops);
    };
    EXPECT_NEAR(lo, bin(lum.minLuminance), 1);
    EXPECT_NEAR(hi, bin(lum.maxLuminance), 1);
}

TEST(Renderer, RefusesBadOptionsAndScenes) {
    gpu::EglContext context;
    RenderOptions o;
    o.width = 0;
    EXPECT_THROW(o.validate(), UsageError);
    o.width = 20000;
    EXPECT_THROW(o.validate(), UsageError);
    o = RenderOptions();
    o.op = Operator::WardHistogram;
    EXPECT_THROW(o.validate(), UsageError);
    RenderOptions small;
    small.width = 64;
    small.height = 36;
    RenderScene empty;
    empty.name = "empty";
    EXPECT_THROW(Renderer(empty, small), Error);
    RenderScene bad = builtinScene();
    bad.lights[1].intensity = -5;
    EXPECT_THROW(Renderer(bad, small), UsageError);
}

// The HDR target in every storage against RGBA32F, pixel by pixel, over the luminance the
// display shows (1/64 to 32 × the adapted luminance: 6 stops below middle grey, 5 above).
// Bounds from each format's quantisation: RGBA16F 11-bit mantissas (2^-11), R11G11B10F 6/5-bit
// (Mesa truncates: 2^-5 for blue), RGBE8 and RGB9E5 8/9-bit mantissas of the largest channel
// (a dim channel beside it loses relative precision), RGBM/RGBD 8 bits of the channel times
// an 8-bit multiplier (20% at the darks the pre-exposure keeps: HdrTarget::preExposureFloor),
// LogLuv32 15-bit log Y (0.14%) + 8-bit chroma, LogLuv24 10-bit log Y (1.1%) + 14-bit chroma
// cells. Fixed-range storages are compared where they hold the frame (below their top). `chiaro
// formats` measures the same on images; here the renderer's encode → decode in every reader is what
// is tested.
TEST(Renderer, HdrTargetStoragesAgreeToTheirPrecision) {
    gpu::EglContext context;
    const RenderScene scene = builtinScene();
    auto renderWith = [&](HdrStorage storage, std::optional<float> ev100) {
        RenderOptions o;
        o.width = 96;
        o.height = 54;
        o.hdrStorage = storage;
        o.bloom = false;
        o.ev100 = ev100;
        auto r = std::make_unique<Renderer>(scene, o);
        r->render(cameraOnPath(scene, 0.0f, o.width, o.height), 0.0f, true);
        return r;
    };
    const auto reference = renderWith(HdrStorage::Rgba32f, std::nullopt);
    const Image f32 = reference->readHdr();
    const AdaptationState adaptation = reference->adaptation();
    const float adapted = adaptation.adaptedLuminance;
    const EncodedImage display = reference->readDisplay();
    const std::map<HdrStorage, std::pair<double, double>> bounds = {
        // mean, max of |ΔY|/Y (LogLuv24's max: its 10-bit log luminance and its (u', v')
        // cells, 0.0080 on the room with the desk lamp)
        {HdrStorage::Rgba16f, {5e-4, 1e-3}},    {HdrStorage::R11g11b10f, {0.008, 0.02}},
        {HdrStorage::Rgbe8, {0.002, 0.008}},    {HdrStorage::Rgbm6, {0.01, 0.2}},
        {HdrStorage::Rgbm8, {0.01, 0.2}},       {HdrStorage::Rgbd, {0.01, 0.2}},
        {HdrStorage::LogLuv32, {0.001, 0.002}}, {HdrStorage::LogLuv24, {0.004, 0.009}},
        {HdrStorage::Rgb9e5, {0.001, 0.004}}};
    for (const auto& [storage, bound] : bounds) {
        // The reference's exposure, fixed: the displays compare like for like.
        const auto r = renderWith(storage, adaptation.ev100);
        const Image img = r->readHdr();
        const HdrTarget& target = r->hdrTarget();
        const EncodedImage shown8 = r->readDisplay();
        // What a fixed-range storage holds at this pre-exposure (the window's highlights
        // beyond clip, which the display shows).
        const double held = target.preExposureTop() > 0 ? target.preExposureTop() / r->preExposure()
                                                        : std::numeric_limits<double>::infinity();
        double sum = 0, worst = 0, codes = 0;
        int n = 0, shown = 0;
        for (int y = 0; y < f32.height(); ++y)
            for (int x = 0; x < f32.width(); ++x) {
                const glm::vec3 c = f32.rgb(x, y);
                const double ref = luminance(c);
                if (std::max({c.x, c.y, c.z}) >= held) continue;
                for (int k = 0; k < 3; ++k) {
                    const std::size_t i =
                        (std::size_t(y) * std::size_t(f32.width()) + std::size_t(x)) * 3 +
                        std::size_t(k);
                    codes += std::abs(int(display.bytes8[i]) - int(shown8.bytes8[i]));
                }
                ++shown;
                if (ref < adapted / 64 || ref > 32 * adapted) continue;
                const double e = std::abs(luminance(img.rgb(x, y)) - ref) / ref;
                sum += e;
                worst = std::max(worst, e);
                ++n;
            }
        ASSERT_GT(n, f32.width() * f32.height() / 2);
        std::cout << target.name() << ": pre-exposure " << r->preExposure() << " ("
                  << r->lastRenderCount() << " renders), |dY|/Y mean " << sum / n << " max "
                  << worst << ", display " << codes / (3.0 * shown) << " codes off\n";
        EXPECT_LT(sum / n, bound.first) << target.name();
        EXPECT_LT(worst, bound.second) << target.name();
        EXPECT_LT(codes / (3.0 * shown), 1.0) << target.name();
        // Auto exposure measures the decoded frame: the wide-range storages, which clip
        // nothing here, get the reference's exposure.
        if (target.preExposureTop() == 0) {
            EXPECT_NEAR(renderWith(storage, std::nullopt)->adaptation().exposure,
                        adaptation.exposure, 0.01 * adaptation.exposure)
                << target.name();
        }
    }
}

// Every reader of `hdr` decodes what the CPU decodes: the GPU's luminance measurement of a
// packed frame equals the statistics of the CPU-decoded read-back.
TEST(Renderer, PackedHdrTargetReadersDecodeAsTheCpuDoes) {
    gpu::EglContext context;
    const RenderScene scene = builtinScene();
    for (HdrStorage storage : {HdrStorage::Rgbe8, HdrStorage::LogLuv24, HdrStorage::Rgbm6}) {
        RenderOptions o;
        o.width = 80;
        o.height = 45;
        o.hdrStorage = storage;
        Renderer r(scene, o);
        r.render(cameraOnPath(scene, 0.0f, o.width, o.height), 0.0f, true);
        const Image img = r.readHdr();
        float hi = 0, lo = 1e30f;
        for (int y = 0; y < img.height(); ++y)
            for (int x = 0; x < img.width(); ++x) {
                const float L = luminance(img.rgb(x, y));
                hi = std::max(hi, L);
                if (L > 0) lo = std::min(lo, L);
            }
        const LuminanceResult lum = r.luminance();
        EXPECT_NEAR(lum.maxLuminance, hi, 1e-5 * hi) << r.hdrTarget().name();
        EXPECT_NEAR(lum.minLuminance, lo, 1e-5 * lo) << r.hdrTarget().name();
    }
}

// The bloom's and the glare's readers decode too: with both on, a packed frame gives the
// display of RGBA16F within its precision, at the same manual exposure.
TEST(Renderer, BloomAndGlareReadPackedHdrTargets) {
    gpu::EglContext context;
    const RenderScene scene = builtinScene();
    auto display = [&](HdrStorage storage, bool bloom) {
        RenderOptions o;
        o.width = 96;
        o.height = 54;
        o.ev100 = 6.0f;
        o.hdrStorage = storage;
        o.bloom = bloom;
        o.glare = glarePreset("camera").glare;
        Renderer r(scene, o);
        r.render(cameraOnPath(scene, 0.0f, o.width, o.height), 0.0f, true);
        return r.readDisplay();
    };
    for (bool bloom : {true, false}) { // without bloom the glare reads `hdr` as its input too
        const EncodedImage ref = display(HdrStorage::Rgba16f, bloom);
        for (HdrStorage storage : {HdrStorage::Rgbe8, HdrStorage::Rgb9e5, HdrStorage::LogLuv32}) {
            const EncodedImage img = display(storage, bloom);
            const std::size_t n = std::size_t(ref.width) * std::size_t(ref.height) * 3;
            double codes = 0;
            for (std::size_t i = 0; i < n; ++i)
                codes += std::abs(int(ref.bytes8[i]) - int(img.bytes8[i]));
            EXPECT_LT(codes / double(n), 0.5) << int(storage) << " bloom " << bloom;
        }
    }
}

// Pre-exposure: a cut settles it within half a stop of what the frame asks for; the next frame
// takes it from the previous one's results on the GPU (HdrTarget::nextPreExposure); a manual
// EV100 in a wide-range storage needs one render. Without it RGBM6 clips the room at 6 cd/m².
TEST(Renderer, PreExposureFollowsTheFrame) {
    gpu::EglContext context;
    const RenderScene scene = builtinScene();
    RenderOptions o;
    o.width = 64;
    o.height = 36;
    for (HdrStorage storage : {HdrStorage::Rgbm6, HdrStorage::Rgbe8}) {
        o.hdrStorage = storage;
        Renderer r(scene, o);
        r.render(cameraOnPath(scene, 0.0f, o.width, o.height), 0.0f, true);
        const float pre = r.preExposure();
        const AdaptationState a = r.adaptation();
        const float next = r.hdrTarget().nextPreExposure(a.exposure, a.adaptedLuminance,
                                                         r.luminance().highLuminance, pre);
        EXPECT_LE(std::abs(std::log2(next / pre)), 0.5f) << r.hdrTarget().name();
        EXPECT_GE(r.lastRenderCount(), 2); // 1 is neither the room's exposure nor its window
        EXPECT_LE(r.lastRenderCount(), 5);
        r.render(cameraOnPath(scene, 0.5f, o.width, o.height), 1 / 30.0f, false);
        EXPECT_EQ(r.lastRenderCount(), 1);
        EXPECT_NEAR(r.preExposure(), next, 1e-6f * next) << r.hdrTarget().name();
    }
    // Wide range with a manual exposure: the adapted luminance is stored at the key, at once.
    {
        o.hdrStorage = HdrStorage::Rgbe8;
        o.ev100 = 6.0f;
        Renderer r(scene, o);
        r.render(cameraOnPath(scene, 0.0f, o.width, o.height), 0.0f, true);
        EXPECT_EQ(r.lastRenderCount(), 1);
        EXPECT_NEAR(r.preExposure(), r.adaptation().exposure, 1e-5f * r.preExposure());
        o.ev100.reset();
    }
    {
        o.hdrStorage = HdrStorage::Rgbm6;
        o.preExposure = false;
        Renderer r(scene, o);
        r.render(cameraOnPath(scene, 0.0f, o.width, o.height), 0.0f, true);
        EXPECT_EQ(r.preExposure(), 1.0f);
        EXPECT_LE(r.luminance().maxLuminance, 6.0f * 1.0001f); // RGBM6's top
        o.hdrStorage = HdrStorage::Rgba32f;
        Renderer ref(scene, o);
        ref.render(cameraOnPath(scene, 0.0f, o.width, o.height), 0.0f, true);
        EXPECT_GT(ref.luminance().maxLuminance, 12.0f); // there was more to keep
    }
}

// Every global curve runs in the renderer on the GPU's own measurement: the display equals
// the CPU operator (chiaro::toneMap) applied to the read-back HDR frame, exposed for the
// read-back adaptation state and luminance measurement, within one 8-bit code — for a
// sequence (adapted, key 0.18) and for a frame exposed for itself (--no-adaptation).
TEST(Renderer, EveryGlobalCurveRendersFromTheGpuMeasurement) {
    gpu::EglContext context;
    const RenderScene scene = builtinScene();
    for (bool adapt : {true, false})
        for (Operator op : allOperators()) {
            if (!operatorInfo(op).gpu()) continue; // the local and histogram operators
            RenderOptions o;
            o.width = 64;
            o.height = 36;
            o.op = op;
            o.bloom = false;
            o.adaptation = adapt;
            o.dither = Dither::None;
            Renderer r(scene, o);
            r.render(cameraOnPath(scene, 0.0f, o.width, o.height), 0.0f, true);
            context.check(std::string(operatorName(op)).c_str());
            const EncodedImage d = r.readDisplay();
            const render::AdaptationState a = r.adaptation();
            const render::LuminanceResult lum = r.luminance();
            ToneMapSettings ts = r.toneMapSettings();
            ts.frame = glsl::FrameLuminance{a.adaptedLuminance, lum.lowLuminance, lum.highLuminance,
                                            lum.maxLuminance};
            EncodeOptions encode; // 8-bit sRGB, no dither
            const ToneMapResult cpu = toneMap(r.readHdr(), op, ts, &encode);
            int worst = 0;
            double mean = 0;
            for (std::size_t i = 0; i < std::size_t(o.width) * std::size_t(o.height) * 3; ++i) {
                worst = std::max(worst, std::abs(int(d.bytes8[i]) - int(cpu.encoded.bytes8[i])));
                mean += d.bytes8[i];
            }
            mean /= double(o.width) * double(o.height) * 3;
            EXPECT_LE(worst, 1) << operatorName(op) << (adapt ? " adapted" : " still");
            EXPECT_GT(mean, 10.0) << operatorName(op) << ": not black";
            EXPECT_LT(mean, 250.0) << operatorName(op) << ": not white";
        }
}

namespace {
// Floor and wall meeting along the x axis, lit by a uniform ambient of 1000 cd/m² and,
// optionally, a sun.
RenderScene creaseScene(bool sun) {
    RenderScene s = test_scenes::floorMeetingWall(Material{}, 4);
    s.ambient = glm::vec3(sun ? 0.0f : 1000.0f);
    if (sun) {
        Light l;
        l.type = Light::Type::Directional;
        l.direction = glm::normalize(glm::vec3(0.3f, -1.0f, -0.5f));
        l.intensity = 5000;
        s.lights.push_back(l);
    }
    s.camera = test_scenes::creaseCamera();
    return s;
}
} // namespace

// AO multiplies the ambient term and nothing else: with only ambient light the HDR frame
// is the AO-free frame times the AO buffer; with only a sun it is unchanged. The guard
// band enlarges the G-buffer and crops: the sun-lit frame is the same with and without.
TEST(Renderer, ScreenSpaceAoDarkensOnlyTheAmbientTermAndTheGuardBandCrops) {
    gpu::EglContext context;
    const RenderOptions o = test_scenes::measuredFrame(160, 120);
    auto hdrOf = [&](const RenderScene& scene, bool ao, int guard, Image* aoOut = nullptr) {
        RenderOptions oo = o;
        if (ao) {
            oo.ssao = SsaoParams{};
            oo.ssao->radius = 0.5f;
        }
        oo.aoGuardBand = guard;
        Renderer r(scene, oo);
        r.render(cameraOnPath(scene, 0.0f, o.width, o.height), 0.0f, true);
        context.check("frame");
        if (aoOut) *aoOut = r.readAo();
        return r.readHdr();
    };
    const RenderScene ambient = creaseScene(false);
    Image ao;
    const Image plain = hdrOf(ambient, false, 0), occluded = hdrOf(ambient, true, 16, &ao);
    double darkest = 1;
    for (int y = 0; y < o.height; ++y)
        for (int x = 0; x < o.width; ++x) {
            const float expected = plain.at(x, y, 1) * ao.at(x, y);
            ASSERT_NEAR(occluded.at(x, y, 1), expected, 2e-3f * plain.at(x, y, 1) + 1e-3f)
                << x << "," << y;
            darkest = std::min(darkest, double(ao.at(x, y)));
        }
    EXPECT_LT(darkest, 0.75); // the crease is occluded: the test can fail
    const RenderScene sun = creaseScene(true);
    const Image lit = hdrOf(sun, false, 0), litAo = hdrOf(sun, true, 0),
                litBand = hdrOf(sun, true, 24);
    double worst = 0, mean = 0;
    int differing = 0;
    for (int y = 0; y < o.height; ++y)
        for (int x = 0; x < o.width; ++x) {
            const float l = lit.at(x, y, 1);
            worst = std::max(worst, double(std::abs(litAo.at(x, y, 1) - l)));
            // The wider projection rasterises the crease's edge pixels and the shadow's
            // PCF edge a little differently: count the pixels that differ by over 1%.
            differing += std::abs(litBand.at(x, y, 1) - l) > 0.01f * l + 0.01f;
            mean += l / double(o.width * o.height);
        }
    EXPECT_EQ(worst, 0.0);
    EXPECT_LE(differing, o.width * o.height / 200);
    EXPECT_GT(mean, 100.0);
}

// A sky of 1000 cd/m² over a black ground: a Lambertian surface reflects the sky's view
// factor (1 + n·up)/2 of it, 1 on the floor and exactly 1/2 on the wall. With GTAO the
// lookup takes the bent normal: the foot of the wall, whose lower directions the floor
// blocks, sees mostly sky (above 1/2), and the floor in front of the wall leans away from
// it (below 1).
TEST(Renderer, SkyGroundAmbientUsesTheBentNormal) {
    gpu::EglContext context;
    const RenderOptions o = test_scenes::measuredFrame(160, 120);
    RenderScene uniform = creaseScene(false), split = creaseScene(false);
    split.groundAmbient = glm::vec3(0.0f);
    const Camera cam = *uniform.camera;
    auto render = [&](const RenderScene& scene, bool ao, Image* aoOut = nullptr) {
        RenderOptions oo = o;
        if (ao) {
            oo.ssao = SsaoParams{};
            oo.ssao->radius = 0.5f;
            oo.ssao->iterations = 8;
        }
        Renderer r(scene, oo);
        Camera c = cam;
        c.width = o.width;
        c.height = o.height;
        r.render(c, 0.0f, true);
        if (aoOut) *aoOut = r.readAo();
        return r.readHdr();
    };
    const Image full = render(uniform, false), half = render(split, false);
    Image ao;
    const Image fullAo = render(uniform, true, &ao), bent = render(split, true);
    Camera c = cam;
    c.width = o.width;
    c.height = o.height;
    auto ratio = [&](const Image& a, const Image& b, glm::vec3 p) {
        const glm::ivec2 px(glm::floor(c.project(p)));
        EXPECT_TRUE(px.x >= 0 && px.y >= 0 && px.x < c.width && px.y < c.height);
        return a.at(px.x, px.y, 1) / b.at(px.x, px.y, 1);
    };
    // Without AO: the shared formula with the geometric normal.
    EXPECT_NEAR(ratio(half, full, {0, 0, 0.9f}), 1.0f, 3e-3f); // RGBA16F
    EXPECT_NEAR(ratio(half, full, {0, 1.0f, 0}), 0.5f, 3e-3f);
    // With GTAO: the same occlusion, the bent normal's view factor.
    const float wallFoot = ratio(bent, fullAo, {0, 0.06f, 0});
    const float floorFront = ratio(bent, fullAo, {0, 0, 0.08f});
    const float openFloor = ratio(bent, fullAo, {0, 0, 0.9f});
    EXPECT_GT(wallFoot, 0.6f);
    EXPECT_LT(wallFoot, 1.0f);
    EXPECT_LT(floorFront, 0.97f); // GTAO's lean here is ~28°: (1 + cos 28°)/2 = 0.94
    EXPECT_GT(floorFront, 0.85f);
    EXPECT_NEAR(openFloor, 1.0f, 0.01f);
}

// The frame is a graph of the passes, in the order their declarations imply, and once its
// first frame has run (timers and framebuffers made) no frame creates a GL object: not with
// every optional pass on (shadow, GTAO with half resolution and temporal accumulation, bloom)
// and not with the minimal frame.
TEST(Renderer, FramesAllocateNothingAfterTheFirst) {
    gpu::EglContext context;
    const RenderScene scene = builtinScene();
    for (bool everything : {true, false}) {
        RenderOptions o;
        o.width = 96;
        o.height = 54;
        o.bloom = everything;
        if (everything) {
            SsaoParams ao;
            ao.radius = 0.5f;
            ao.halfResolution = true;
            ao.temporal = true;
            o.ssao = ao;
            o.aoGuardBand = 8;
            o.ambientSpecular = true;
        }
        Renderer r(scene, o);
        const std::vector<std::string> expected =
            everything
                ? std::vector<std::string>{"gbuffer",    "shadow",   "shadowMask",
                                           "ao",         "lighting", "luminance",
                                           "adaptation", "bloom",    "tonemap"}
                : std::vector<std::string>{"gbuffer",   "shadow",     "shadowMask", "lighting",
                                           "luminance", "adaptation", "tonemap"};
        EXPECT_EQ(r.graph().passOrder(), expected);
        r.render(cameraOnPath(scene, 0.0f, o.width, o.height), 0.0f, true);
        const std::uint64_t before = gpu::glObjectsCreated();
        for (int f = 1; f <= 10; ++f)
            r.render(cameraOnPath(scene, 0.05f * float(f), o.width, o.height), 1.0f / 30, false);
        context.check("frames");
        EXPECT_EQ(gpu::glObjectsCreated() - before, 0u) << (everything ? "all passes" : "minimal");
        // The timers nest the AO stages inside the AO pass.
        const auto times = r.passTimes();
        bool nested = false;
        for (const auto& t : times) nested |= t.name == "ao.estimate" && t.depth == 1;
        EXPECT_EQ(nested, everything);
    }
}
