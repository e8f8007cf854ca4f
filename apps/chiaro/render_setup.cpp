#include "render_setup.h"

#include "chiaro/ao/raytraced.h"
#include "chiaro/core/error.h"
#include "chiaro/env/environment.h"
#include "chiaro/render/passes/glare/glare_presets.h"
#include "chiaro/render/render_parameters.h"
#include "chiaro/scene/camera_path.h"
#include "cli_util.h"
#include "command.h"

#include <cmath>
#include <fmt/format.h>
#include <glm/vector_relational.hpp>
#include <limits>
#include <sstream>

namespace fs = std::filesystem;

namespace chiaro::cli {

void addShadowOptions(CLI::App* cmd, render::ShadowSettings& sh, bool* noShadows) {
    if (noShadows)
        cmd->add_flag("--no-shadows", *noShadows, "No shadow maps: every light unshadowed");
    addChoice<render::ShadowFilter>(
        cmd, "--shadow-filter", sh.filter, render::kShadowFilterNames,
        "How the shadow maps are filtered: hard (one bilinear tap), pcf (16 taps over "
        "--pcf-radius texels), pcss (percentage-closer soft shadows: penumbrae that widen away "
        "from the contact, from --light-radius and the sun's disc)");
    cmd->add_option("--shadow-atlas", sh.atlasSize,
                    "The shadow atlas's side in texels, a power of two (256..16384): the sun's "
                    "cascades and each spot light get a quarter of it, a point light's six "
                    "faces an eighth; lights that do not fit get smaller tiles or no shadow "
                    "(with a warning)")
        ->capture_default_str();
    cmd->add_option("--shadow-cascades", sh.cascades,
                    "Cascades of the sun's shadow (1..4), split by the practical scheme")
        ->capture_default_str();
    cmd->add_option("--shadow-distance", sh.maxDistance,
                    "How far from the camera the sun's cascades reach, m (0: the whole scene)")
        ->capture_default_str();
    cmd->add_option("--shadowed-lights", sh.maxLights,
                    "How many lights cast shadows (0..8; directional lights first, then the "
                    "scene's order); the others light unshadowed")
        ->capture_default_str();
    cmd->add_option("--pcf-radius", sh.pcfRadius,
                    "--shadow-filter pcf: the filter's radius in texels (0.5..8; pcss's least)")
        ->capture_default_str();
    cmd->add_option("--light-radius", sh.lightRadius,
                    "--shadow-filter pcss: the radius of point and spot lights, m (the sun's "
                    "disc is 0.265°)")
        ->capture_default_str();
    cmd->add_option("--contact-shadows", sh.contactLength,
                    "Screen-space contact shadows: a ray march this long (m) towards each "
                    "shadowed light in the depth buffer, for the contacts the maps miss (0: off)")
        ->capture_default_str();
}

void addRenderSetupOptions(CLI::App* cmd, RenderSetupOptions& o) {
    o.cmd = cmd;
    cmd->add_option("SCENE", o.scene,
                    "Scene: 'builtin' (a dim room opening onto a sunlit yard), "
                    "'builtin:spheres' (metal and dielectric spheres, roughness 0..1: an IBL "
                    "test card), 'builtin:cornell' (a Cornell box lit by one lamp: for "
                    "--indirect), 'builtin:deforming' (a bar bending over --frames: for --ao "
                    "disks), 'builtin:sphere-on-plane', 'builtin:bumpy-sphere', "
                    "'builtin:cubemap' (a mirror sphere and glass, as the DirectX "
                    "HDRCubeMap sample), 'builtin:demo' (the AO demo mesh), or a glTF 2.0 "
                    "file (.gltf/.glb) with its cameras and KHR_lights_punctual lights; OBJ, "
                    "PLY and FBX through assimp")
        ->capture_default_str();
    cmd->add_option("--sky", o.sky,
                    "Light the scene with an analytic sky and its sun: 'preetham' (Preetham et "
                    "al. 1999, in cd/m², the sun a shadowed directional light), or 'none'. "
                    "Default for a scene file without lights: preetham");
    cmd->add_option("--turbidity", o.turbidity, "--sky: turbidity, 1.7 (clear) .. 10 (hazy)")
        ->capture_default_str();
    cmd->add_option("--sun-elevation", o.sunElevation, "--sky: the sun above the horizon, °")
        ->capture_default_str();
    cmd->add_option("--sun-azimuth", o.sunAzimuth,
                    "--sky: the sun's azimuth, ° (0 towards -Z, 90 towards +X)")
        ->capture_default_str();
    cmd->add_option("--albedo", o.albedo, "--sky: the ground's albedo below the horizon")
        ->capture_default_str();
    cmd->add_option("--environment", o.environment,
                    "Image-based lighting from an HDR environment: a 2:1 equirect (.hdr .exr "
                    ".pfm, top row the zenith) or a cube cross; diffuse from its SH9 "
                    "irradiance, specular from its GGX-prefiltered cube");
    cmd->add_option("--environment-nits-per-unit", o.environmentNits,
                    "cd/m² per environment unit (default: the EXR's whiteLuminance, else 179)");
    cmd->add_option("--environment-rotation", o.environmentRotation,
                    "Turn the environment (or sky) about +Y, degrees")
        ->capture_default_str();
    cmd->add_option("--environment-size", o.environmentSize,
                    "Face size of the environment's cubes (a power of two)")
        ->capture_default_str();
    cmd->add_option("--background", o.background,
                    "Behind the scene: 'env' (the environment, sharp; the default with one), "
                    "'blur:R' (the environment prefiltered at roughness R in 0..1), or "
                    "'color:L' / 'color:R,G,B' (cd/m²)");
    cmd->add_option("--sun", o.sun, "Add a shadowed directional light of this illuminance, lux");
    cmd->add_option("--sun-direction", o.sunDirection, "Direction the added sun shines in, x,y,z")
        ->capture_default_str();
    cmd->add_option("--ambient", o.ambient,
                    "Uniform ambient luminance reflected by every surface, cd/m² (glTF: 0)");
    cmd->add_option("--ambient-ground", o.groundAmbient,
                    "Ambient luminance from below the horizon, cd/m² (default: --ambient, "
                    "uniform); with --ao gtao the lookup uses the bent normal");
    cmd->add_option("--size", o.size, "Image size WxH (at most 16384 per side)")
        ->capture_default_str();
    cmd->add_option("--camera", o.camera,
                    "ex,ey,ez,tx,ty,tz,ux,uy,uz,fovy: eye, target, up, vertical FOV (degrees); "
                    "default: the scene's camera");
    cmd->add_option("--op", o.op,
                    "Tone mapping: a global operator, or reinhard-local or durand02 on the GPU "
                    "(`chiaro operators --gpu`); the other local and the histogram operators "
                    "are chiaro tonemap's")
        ->check(CLI::IsMember(renderedOperatorNames()))
        ->capture_default_str();
    auto* ev = cmd->add_option("--ev100", o.ev100,
                               "Manual exposure: EV100 of the luminance mapped to middle grey");
    cmd->add_option("--exposure", o.exposure, "'auto' (default): measured, with eye adaptation")
        ->excludes(ev);
    cmd->add_flag("--no-adaptation", o.noAdaptation, "Jump to the measured exposure every frame");
    addChoice<render::HdrStorage>(
        cmd, "--hdr-format", o.hdrStorage, render::kHdrStorageNames,
        "How the HDR frame is stored between the lighting and the tone mapping (HDRFormats): "
        "the float formats rgba16f (64 bits a pixel), rgba32f (128), r11g11b10f (32), or an "
        "encoding packed in 32 bits, decoded by every pass that reads it (rgbe8, rgbm6, rgbm8, "
        "rgbd, logluv32, logluv24, rgb9e5; `chiaro formats` gives their errors). All but "
        "rgba16f/rgba32f are pre-exposed from the previous frame: by its exposure, or, for "
        "the fixed-range rgbm/rgbd/logluv24, fitted to its highlights. --profile shows the "
        "memory traffic")
        ->capture_default_str();
    cmd->add_flag("--no-pre-exposure", o.noPreExposure,
                  "Store the HDR frame in cd/m² even in the formats that are pre-exposed (see "
                  "what RGBM's 0..6 range or LogLuv24's 2^-12..2^4 does to a lit room)");
    std::vector<std::string> shadings = {"scene"}; // as each material defines it
    for (const std::string& name : enumNames<ShadingModel>(kShadingModelNames))
        shadings.push_back(name);
    cmd->add_option("--shading", o.shading,
                    "Shading model for every material ('scene': as each material defines it)")
        ->check(CLI::IsMember(shadings))
        ->capture_default_str();
    cmd->add_option("--camera-path", o.cameraPath,
                    "JSON list of {\"eye\": [x,y,z], \"target\": [x,y,z]} key points for --frames");
    cmd->add_option("--dither", o.dither,
                    "Before 8-bit quantisation: ordered (Bayer 8×8), blue-noise (void-and-cluster "
                    "64×64), none")
        ->check(CLI::IsMember(ditherNames()))
        ->capture_default_str();
    cmd->add_option("--display", o.display,
                    "Display: sdr (8-bit sRGB PNG), or an HDR display's BT.2100 PQ or HLG signal "
                    "(BT.2020, 16-bit PNG with its cICP chunk; display white = --peak-nits)")
        ->check(CLI::IsMember({"sdr", "pq", "hlg"}))
        ->capture_default_str();
    cmd->add_option("--peak-nits", o.peakNits, "HDR display peak luminance, cd/m^2")
        ->check(CLI::Range(1.0, 10000.0))
        ->capture_default_str();
    cmd->add_flag("--no-bloom", o.noBloom, "Turn bloom off (as --glare none)");
    cmd->add_option("--bloom-filter", o.bloomFilter,
                    "Bloom's first downsample: box (2×2), 13-tap (Jimenez 2014), karis (13-tap "
                    "with the Karis average: no flashing fireflies, some energy given up at "
                    "bright edges)")
        ->check(CLI::IsMember({"box", "13-tap", "karis"}))
        ->capture_default_str();
    {
        std::string help = "Glare after lighting, in cd/m² and energy-conserving: bloom, star "
                           "streaks and lens ghosts (the DirectX HDRLighting sample's presets):";
        std::vector<std::string> names;
        for (const auto& p : render::glarePresets()) {
            help += fmt::format("\n  {:<21} {}", p.name, p.description);
            names.emplace_back(p.name);
        }
        cmd->add_option("--glare", o.glare, help)
            ->check(CLI::IsMember(names))
            ->capture_default_str();
    }
    cmd->add_flag("--blue-shift", o.blueShift,
                  "Blue shift of night vision: none while the eye is adapted to >= 3 cd/m², "
                  "full at <= 0.01 cd/m² (as tonemap --blue-shift)");
    cmd->add_flag("--ambient-specular", o.ambientSpecular,
                  "Add the ambient's GGX specular (metallic-roughness materials), with "
                  "specular occlusion from GTAO's bent normal (other --ao methods: from the AO)");
    std::vector<std::string> aoMethods = {"none"};
    for (const std::string& name : enumNames<render::SsaoMethod>(render::kSsaoMethodNames))
        aoMethods.push_back(name);
    for (const std::string& name : enumNames<render::VertexAoMethod>(render::kVertexAoMethodNames))
        aoMethods.push_back(name);
    cmd->add_option("--ao", o.ao,
                    "AO on the ambient term (the sky's or environment's light, not a sun's or a "
                    "lamp's: under the default sky's sun it is faint; an --environment shows it "
                    "best): screen-space (crytek, hemisphere, hbao, gtao: the "
                    "--ao-* options), or object-space per vertex, Bunnell's disks recomputed "
                    "whenever a mesh moves (disks: their tree on the CPU; disks-gpu: the tree "
                    "walked on the GPU): no halos and nothing lost off screen, but only as "
                    "fine as the mesh (builtin:deforming animates over --frames); or "
                    "disks-pixel: the same disks at every pixel (on the GPU, or the CPU under "
                    "a software GL driver: --disk-execution), the near triangles exact "
                    "(Hoberock & Jia's high-quality preset), sharp at contacts")
        ->check(CLI::IsMember(aoMethods))
        ->capture_default_str();
    cmd->add_option("--disk-passes", o.diskPasses,
                    "--ao disks*: passes (1..8; 2 and more weigh each disk by its own AO)")
        ->capture_default_str();
    cmd->add_option("--indirect", o.indirect,
                    "Indirect light per vertex from the scene's lights, every light shadowed by "
                    "rays, recomputed when a mesh or the sun moves: none; rays (gathered with "
                    "Embree rays: visibility, a little noise at few --indirect-samples); disks "
                    "(Bunnell's disks through their tree: no visibility, so light leaks "
                    "through walls and from outside; for closed scenes such as "
                    "builtin:cornell). Only as fine as the mesh")
        ->check(CLI::IsMember({"none", "disks", "rays"}))
        ->capture_default_str();
    cmd->add_option("--indirect-bounces", o.indirectBounces, "--indirect: bounces (1..8)")
        ->capture_default_str();
    cmd->add_option("--indirect-samples", o.indirectSamples,
                    "--indirect rays: rays per vertex and bounce (1..65536)")
        ->capture_default_str();
    cmd->add_option(
           "--disk-max-distance", o.diskMaxDistance,
           "--ao disks*: occluders farther away (world units) cast nothing, as "
           "the ray tracer's --max-distance: a number, inf, or auto: inf when the camera is "
           "outside the scene's bounds (a mesh seen from outside), the screen-space "
           "AO's default radius inside them (an interior, such as the builtin room, "
           "is all occluded at an unlimited distance)")
        ->capture_default_str();
    cmd->add_option("--disk-execution", o.diskExecution,
                    "--ao disks-pixel: where the per-pixel step runs: gpu (a compute shader), "
                    "cpu (the same formula in C++: the G-buffer read back, the AO uploaded), or "
                    "auto: the CPU under a software GL driver such as llvmpipe, where it is "
                    "about 20x faster than the shader")
        ->check(CLI::IsMember({"auto", "gpu", "cpu"}))
        ->capture_default_str();
    cmd->add_flag("--triangle-leaves", o.triangleLeaves,
                  "--ao disks: the high-quality preset, the tree's leaves the triangles with "
                  "their exact form factor (contact lines and coarse meshes right; "
                  "disks-pixel always has them)");
    cmd->add_option("--ao-guard-band", o.aoGuardBand,
                    "Render the G-buffer this many pixels wider on every side for AO (0..512)")
        ->capture_default_str();
    addSsaoOptions(cmd, o.ssao, /*tunables=*/false);
    addShadowOptions(cmd, o.shadows, &o.noShadows);
    render::FogSettings& fog = o.fog;
    cmd->add_option("--fog-density", fog.density,
                    "Volumetric fog: its extinction per metre (0: none; 0.01 a light haze, 0.1 "
                    "thick fog), lit by every light through its shadow maps (light shafts) and "
                    "by the sky; in cd/m² before exposure")
        ->capture_default_str();
    cmd->add_option("--fog-albedo", fog.albedo,
                    "The fog's single-scattering albedo, 0 (smoke: absorbs) .. 1 (water droplets)")
        ->capture_default_str();
    cmd->add_option("--fog-anisotropy", fog.anisotropy,
                    "Henyey-Greenstein g, -0.95..0.95: > 0 scatters forwards (a glow towards "
                    "the sun), 0 evenly")
        ->capture_default_str();
    cmd->add_option("--fog-height", fog.heightY0,
                    "Height fog: the height (m) below which the density is --fog-density")
        ->capture_default_str();
    cmd->add_option("--fog-height-falloff", fog.heightFalloff,
                    "Height fog: above --fog-height the density falls as exp(-K (y - height)); "
                    "0: homogeneous fog")
        ->capture_default_str();
    cmd->add_option("--fog-grid", o.fogGrid,
                    "Froxels WxHxD (auto: the frame / 8 across, 64 depth slices: 240x135x64 at "
                    "1080p)")
        ->capture_default_str();
    cmd->add_option("--fog-far", fog.far,
                    "The fog's last depth slice, m from the camera (0: the scene's far side)")
        ->capture_default_str();
    cmd->add_flag("--no-fog-shadows", o.noFogShadows,
                  "The fog's in-scattered light without the shadow maps (no light shafts)");
    cmd->add_flag("--no-fog-temporal", o.noFogTemporal,
                  "Over a sequence, sample each froxel's middle every frame (no jitter blended "
                  "into a reprojected history)");
    render::CloudSettings& cl = o.clouds;
    cmd->add_option("--clouds", cl.coverage,
                    "Volumetric clouds: the sky's cover, 0 (none) .. 1 (overcast); 0.4 broken "
                    "cumulus. Lit by the sun and the sky, in cd/m²; their shadows fall on the "
                    "scene")
        ->capture_default_str();
    cmd->add_option("--cloud-density", cl.density,
                    "The clouds' extinction at full density, per metre (cumulus 0.02..0.1)")
        ->capture_default_str();
    cmd->add_option("--cloud-albedo", cl.albedo,
                    "Their single-scattering albedo, 0..1 (water droplets: 1)")
        ->capture_default_str();
    cmd->add_option("--cloud-layer", o.cloudLayer,
                    "BOTTOM,TOP: the cloud layer, m above the ground (default 1500,4000)");
    cmd->add_option("--cloud-powder", cl.powder,
                    "Schneider's powder term, 0 (physical) .. 1: darker edges away from the sun")
        ->capture_default_str();
    cmd->add_option("--cloud-wind", o.cloudWind,
                    "X,Z: the clouds' drift, m/s along world x and z, over a sequence's frames "
                    "(default 10,0)");
    cmd->add_option("--cloud-offset", o.cloudOffset,
                    "X,Z: the weather's offset, m (another sky; default 0,0)");
    cmd->add_option("--cloud-steps", cl.steps, "Steps along a view ray through the layer (4..512)")
        ->capture_default_str();
    cmd->add_option("--cloud-downsample", cl.downsample,
                    "Frame pixels per cloud texel across: 1, 2 or 4")
        ->capture_default_str();
    cmd->add_flag("--no-cloud-shadows", o.noCloudShadows,
                  "The sun's light on the scene without the clouds' shadows");
    // The passes' tunables, from the one list the viewer's sliders are made of too.
    for (const render::RenderParameter& p : render::renderParameters()) {
        const std::string name(p.name);
        cmd->add_option_function<double>(
               std::string(p.option), [&o, name](double v) { o.tunables[name] = v; },
               renderParameterHelp(p))
            ->check(renderParameterRange(p));
    }
    addAllowExternalFiles(cmd, o.allowExternalFiles);
}

bool RenderSetupOptions::vertexAo() const {
    for (const std::string& name : enumNames<render::VertexAoMethod>(render::kVertexAoMethodNames))
        if (ao == name) return true;
    return false;
}

std::string renderSetupOption(const std::string& parameter) {
    if (parameter == "operator") return "--op";
    if (parameter == "passes") return "--disk-passes";
    if (parameter == "AO") return "--ao";
    if (parameter == "guard band") return "--ao-guard-band";
    if (parameter == "fog range") return "--fog-far";
    if (parameter == "shadow atlas") return "--shadow-atlas";
    if (parameter == "shadow cascades") return "--shadow-cascades";
    if (parameter == "shadow distance") return "--shadow-distance";
    if (parameter == "shadowed lights") return "--shadowed-lights";
    if (parameter == "PCF radius") return "--pcf-radius";
    if (parameter == "light radius") return "--light-radius";
    if (parameter == "contact shadow length") return "--contact-shadows";
    for (const render::RenderParameter& p : render::renderParameters())
        if (p.name == parameter) return std::string(p.option);
    if (const auto ao = ssaoOption(parameter)) return *ao;
    return optionFor(parameter);
}

namespace {

/// --background: env | blur:R | color:L | color:R,G,B.
struct Background {
    std::optional<float> roughness = 0.0f;
    std::optional<glm::vec3> colour;
};

Background parseBackground(const std::string& s) {
    Background b;
    if (s.empty() || s == "env") return b;
    if (s.rfind("blur:", 0) == 0) {
        const double r = parseNumber("--background blur:R", s.substr(5));
        if (!(r >= 0 && r <= 1)) throw UsageError("--background blur:R needs R within 0..1");
        b.roughness = float(r);
        return b;
    }
    if (s.rfind("color:", 0) == 0) {
        const std::vector<float> c = parseList("--background color:", s.substr(6));
        if (c.size() != 1 && c.size() != 3)
            throw UsageError("--background color: takes one luminance or R,G,B (cd/m²)");
        for (float v : c)
            if (!(std::isfinite(v) && v >= 0))
                throw UsageError("--background color: values must be >= 0 cd/m²");
        b.colour = c.size() == 1 ? glm::vec3(c[0]) : glm::vec3(c[0], c[1], c[2]);
        b.roughness.reset();
        return b;
    }
    throw UsageError(fmt::format("--background takes env, blur:R or color:R,G,B (got '{}')", s));
}

env::SkyParams skyParamsOf(const RenderSetupOptions& o) {
    env::SkyParams p;
    p.turbidity = o.turbidity;
    p.sunElevationDegrees = o.sunElevation;
    p.sunAzimuthDegrees = o.sunAzimuth;
    p.groundAlbedo = o.albedo;
    p.validate();
    return p;
}

void applyTunables(const RenderSetupOptions& o, render::RenderOptions& ro) {
    for (const auto& [name, value] : o.tunables) {
        const render::RenderParameter& p = render::renderParameter(name);
        if (float* f = p.field(ro)) *f = float(value);
    }
}

} // namespace

render::RenderOptions checkRenderSetup(const RenderSetupOptions& o) {
    render::RenderOptions ro;
    std::tie(ro.width, ro.height) = parseSize("--size", o.size);
    ro.op = parseOperator(o.op);
    if (o.exposure != "auto") throw UsageError("--exposure takes 'auto' (use --ev100 for manual)");
    if (o.given("--ev100")) ro.ev100 = float(o.ev100);
    ro.adaptation = !o.noAdaptation;
    ro.bloom = !o.noBloom;
    if (o.given("--glare")) {
        if (o.noBloom)
            throw UsageError("--no-bloom and --glare: choose one (--glare none is no bloom)");
        const render::GlarePreset& preset = render::glarePreset(o.glare);
        ro.bloom = preset.bloom;
        ro.bloomParams.strength = preset.bloomStrength; // an explicit --bloom-strength wins below
        ro.glare = preset.glare;
        ro.bloomParams.eye = preset.eye;
    }
    ro.blueShift = o.blueShift;
    ro.bloomParams.filter = o.bloomFilter == "karis"    ? render::BloomPass::Params::Filter::Karis
                            : o.bloomFilter == "13-tap" ? render::BloomPass::Params::Filter::Tap13
                                                        : render::BloomPass::Params::Filter::Box;
    ro.ambientSpecular = o.ambientSpecular;
    ro.dither = parseDither(o.dither);
    ro.display.transfer = o.display == "pq"    ? Transfer::Pq
                          : o.display == "hlg" ? Transfer::Hlg
                                               : Transfer::Srgb;
    ro.display.peakNits = float(o.peakNits);
    ro.hdrStorage = o.hdrStorage;
    ro.preExposure = !o.noPreExposure;
    if (o.noPreExposure && !render::HdrTarget::make(o.hdrStorage, true).preExposed)
        throw UsageError(fmt::format("--no-pre-exposure: {} is never pre-exposed (it holds cd/m²)",
                                     render::HdrTarget::make(o.hdrStorage, true).name()));
    ro.aoGuardBand = o.aoGuardBand;
    ro.shadows = o.shadows;
    ro.shadows.enabled = !o.noShadows;
    ro.fog = o.fog;
    ro.clouds = o.clouds;
    ro.clouds.shadows = !o.noCloudShadows;
    const auto pair = [](const char* option, const std::string& text, glm::vec2 fallback) {
        if (text.empty()) return fallback;
        const std::vector<float> v = parseList(option, text);
        if (v.size() != 2) throw UsageError(fmt::format("{} takes two numbers, A,B", option));
        return glm::vec2(v[0], v[1]);
    };
    const glm::vec2 layer = pair("--cloud-layer", o.cloudLayer, {ro.clouds.bottom, ro.clouds.top});
    ro.clouds.bottom = layer.x;
    ro.clouds.top = layer.y;
    ro.clouds.wind = pair("--cloud-wind", o.cloudWind, ro.clouds.wind);
    ro.clouds.offset = pair("--cloud-offset", o.cloudOffset, ro.clouds.offset);
    ro.fog.shadows = !o.noFogShadows;
    ro.fog.temporal = !o.noFogTemporal;
    if (o.fogGrid != "auto") {
        int x = 0, y = 0, z = 0;
        char c1 = 0, c2 = 0;
        std::istringstream in(o.fogGrid);
        if (!(in >> x >> c1 >> y >> c2 >> z) || c1 != 'x' || c2 != 'x' || !in.eof())
            throw UsageError(fmt::format("--fog-grid: '{}' is not WxHxD", o.fogGrid));
        if (x < 1 || y < 1) throw UsageError("--fog-grid: at least 1 froxel across and down");
        ro.fog.gridX = x;
        ro.fog.gridY = y;
        ro.fog.gridZ = z;
    }
    if (o.vertexAo()) {
        render::VertexAoParams v;
        v.method = parseEnum<render::VertexAoMethod>(render::kVertexAoMethodNames, o.ao, "--ao");
        if (o.diskPasses < 1 || o.diskPasses > 8)
            throw UsageError(
                fmt::format("--disk-passes must be within 1..8 (got {})", o.diskPasses));
        v.disks.passes = o.diskPasses;
        if (o.diskMaxDistance == "inf")
            v.disks.maxDistance = std::numeric_limits<float>::infinity();
        else if (o.diskMaxDistance != "auto") {
            const double d = parseNumber("--disk-max-distance", o.diskMaxDistance);
            if (!(d > 0) || !std::isfinite(d))
                throw UsageError(
                    fmt::format("--disk-max-distance must be positive, inf or auto (got {})",
                                o.diskMaxDistance));
            v.disks.maxDistance = float(d);
        }
        v.triangleLeaves = o.triangleLeaves;
        v.pixelExecution = o.diskExecution == "gpu"   ? render::DiskPixelExecution::Gpu
                           : o.diskExecution == "cpu" ? render::DiskPixelExecution::Cpu
                                                      : render::DiskPixelExecution::Auto;
        if (o.given("--disk-execution") && v.method != render::VertexAoMethod::DiskPixel)
            throw UsageError("--disk-execution is for --ao disks-pixel (the per-vertex disks "
                             "run where --ao says)");
        if (o.triangleLeaves && v.method == render::VertexAoMethod::DiskGpu)
            throw UsageError("--triangle-leaves is computed on the CPU: use --ao disks");
        ro.vertexAo = v;
        if (o.aoGuardBand > 0)
            throw UsageError(fmt::format("--ao-guard-band is for screen-space AO; --ao {} works "
                                         "on the meshes, off screen too",
                                         o.ao));
    }
    if (o.indirect != "none") {
        if (o.indirectBounces < 1 || o.indirectBounces > 8)
            throw UsageError(
                fmt::format("--indirect-bounces must be within 1..8 (got {})", o.indirectBounces));
        if (o.indirectSamples < 1 || o.indirectSamples > 65536)
            throw UsageError(fmt::format("--indirect-samples must be within 1..65536 (got {})",
                                         o.indirectSamples));
        if (o.indirect == "disks" && o.given("--indirect-samples"))
            throw UsageError("--indirect-samples is for --indirect rays (the disks trace none)");
        render::IndirectParams d;
        d.method = parseEnum<render::IndirectMethod>(render::kIndirectMethodNames, o.indirect,
                                                     "--indirect");
        d.light.bounces = o.indirectBounces;
        d.samples = o.indirectSamples;
        ro.indirect = d;
    } else if (o.given("--indirect-bounces") || o.given("--indirect-samples")) {
        throw UsageError(fmt::format("{} is for --indirect rays or disks",
                                     o.given("--indirect-bounces") ? "--indirect-bounces"
                                                                   : "--indirect-samples"));
    }
    if (!o.vertexAo() && (o.given("--disk-passes") || o.triangleLeaves ||
                          o.given("--disk-max-distance") || o.given("--disk-execution"))) {
        throw UsageError(o.triangleLeaves ? "--triangle-leaves is for --ao disks"
                         : o.given("--disk-passes")
                             ? "--disk-passes is for --ao disks, disks-gpu or disks-pixel"
                         : o.given("--disk-max-distance")
                             ? "--disk-max-distance is for --ao disks, disks-gpu or disks-pixel"
                             : "--disk-execution is for --ao disks-pixel");
    }
    applyTunables(o, ro);
    { // every option is checked before the scene is read; the AO radius's default needs the
      // scene, so a stand-in radius lets the rest of the AO options be checked now
        render::RenderOptions early = ro;
        if (o.ao != "none" && !o.vertexAo()) {
            early.ssao =
                ssaoParams(o.ssao, render::parseSsaoMethod(o.ao), 1.0f, Logger(LogLevel::Quiet));
            applyTunables(o, early);
        }
        early.validate();
    }
    if (!o.sky.empty() && o.sky != "preetham" && o.sky != "none") {
        if (o.sky == "hosek")
            throw UsageError("--sky hosek: the Hosek-Wilkie dataset is not built in (its tables "
                             "are not packaged); use --sky preetham");
        throw UsageError(fmt::format("--sky takes a sky model, preetham or none (got '{}'); for a "
                                     "uniform background use --background color:CD_M2",
                                     o.sky));
    }
    if (!o.environment.empty() && o.sky == "preetham")
        throw UsageError("--environment and --sky preetham are two environments: give one");
    if (o.given("--sun") && o.sky == "preetham")
        throw UsageError("--sky preetham brings its own sun: set it with --sun-elevation, "
                         "--sun-azimuth and --turbidity instead of --sun");
    if (!std::isfinite(o.environmentRotation))
        throw UsageError("--environment-rotation must be a finite angle in degrees");
    skyParamsOf(o);
    parseBackground(o.background);
    if (o.environmentSize < 8 || o.environmentSize > 2048 ||
        (o.environmentSize & (o.environmentSize - 1)) != 0)
        throw UsageError("--environment-size must be a power of two within 8..2048");
    ro.environmentParams.size = o.environmentSize;
    ro.environmentParams.levels = std::min(7, int(std::log2(double(o.environmentSize))) + 1);
    if (o.given("--ambient") && !(std::isfinite(o.ambient) && o.ambient >= 0))
        throw UsageError("--ambient must be >= 0 cd/m²");
    if (o.given("--ambient-ground") && !(std::isfinite(o.groundAmbient) && o.groundAmbient >= 0))
        throw UsageError("--ambient-ground must be >= 0 cd/m²");
    if (!o.camera.empty()) {
        const std::vector<float> c = parseList("--camera", o.camera);
        if (c.size() != 10) throw UsageError("--camera expects 10 numbers: eye, target, up, fovy");
    }
    return ro;
}

std::vector<fs::path> renderSetupInputs(const RenderSetupOptions& o, const std::string& scene) {
    std::vector<fs::path> inputs;
    if (!isGeneratedScene(scene)) inputs.push_back(scene);
    if (!o.cameraPath.empty()) inputs.push_back(o.cameraPath);
    if (!o.environment.empty()) inputs.push_back(o.environment);
    return inputs;
}

RenderSetup loadRenderSetup(const RenderSetupOptions& o, const std::string& sceneArg,
                            const Logger& log) {
    RenderSetup setup;
    render::RenderOptions& ro = setup.options = checkRenderSetup(o);
    const bool builtin = sceneArg == "builtin"; // the room, with its own lights
    const env::SkyParams skyParams = skyParamsOf(o);
    const Background background = parseBackground(o.background);
    LoadOptions lo;
    lo.width = ro.width;
    lo.height = ro.height;
    lo.allowExternalFiles = o.allowExternalFiles;
    LoadReport loaded;
    setup.scene = loadSceneArgument(sceneArg, lo, log, &loaded);
    RenderScene& scene = setup.scene;
    setup.files = loaded.files; // a scene's .bin and textures are inputs too
    if (!isGeneratedScene(sceneArg)) setup.files.insert(setup.files.begin(), sceneArg);
    setup.subject = loaded.subject;
    setup.warnings = loaded.warnings;
    const bool unlit = scene.lights.empty() && !o.given("--sun") && o.sky.empty() &&
                       o.environment.empty() && !o.given("--ambient") && !builtin;
    bool useSky = o.sky == "preetham";
    if (unlit) {
        useSky = true;
        log.info("{}: the scene has no lights: lit by the default sky (--sky preetham: "
                 "turbidity {:g}, sun {:g}° up at azimuth {:g}°); --sky none leaves it dark, "
                 "--environment FILE, --sun or --ambient light it otherwise",
                 sceneArg, skyParams.turbidity, skyParams.sunElevationDegrees,
                 skyParams.sunAzimuthDegrees);
    }
    if (o.sky == "none" && scene.lights.empty() && !o.given("--sun") && o.environment.empty() &&
        !o.given("--ambient") && !builtin)
        log.warn("{}: the scene defines no lights and --sky none was given: it will be black",
                 sceneArg);
    for (const auto& [name, value] : o.tunables) {
        const render::RenderParameter& p = render::renderParameter(name);
        if (p.pass == "ao" && (o.ao == "none" || o.vertexAo()))
            log.warn("{} has no effect without a screen-space --ao METHOD", p.option);
        if (p.pass == "adaptation" && name != "key" && (o.noAdaptation || o.given("--ev100")))
            log.warn("{} has no effect with {}", p.option,
                     o.noAdaptation ? "--no-adaptation" : "a manual --ev100");
        if (name == "key" && o.noAdaptation && !o.given("--ev100"))
            log.warn("--key has no effect with --no-adaptation: a still exposed for itself gets "
                     "Reinhard's automatic key, as chiaro tonemap gives it");
    }
    for (const char* opt : {"--turbidity", "--sun-elevation", "--sun-azimuth", "--albedo"})
        if (!useSky && o.given(opt))
            log.warn("{} has no effect without --sky preetham (the scene has its own lights)", opt);
    if (o.environment.empty() && o.given("--environment-nits-per-unit"))
        log.warn("--environment-nits-per-unit has no effect without --environment");
    if (useSky || !o.environment.empty()) {
        EnvironmentLight light;
        if (useSky) {
            // The sky without its disc lights the scene (SH9 + prefiltered cube); the sun's
            // light is the shadowed directional light, and its disc is drawn behind; the
            // rotation turns both.
            const env::SkyLighting sky = env::skyLighting(skyParams, o.environmentRotation);
            light = sky.environment;
            addSun(scene, sky.sun.intensity, sky.sun.direction, sky.sun.colour);
        } else {
            env::EnvironmentOptions eo;
            if (o.given("--environment-nits-per-unit")) eo.nitsPerUnit = o.environmentNits;
            env::EnvironmentReport er;
            light.radiance = std::make_shared<Image>(env::loadEnvironment(o.environment, eo, &er));
            if (er.nonFinite + er.negative)
                log.warn("{}: {} NaN/infinite and {} negative texel value(s) set to 0",
                         o.environment, er.nonFinite, er.negative);
            log.info("{}: {}x{}, {} cd/m² per unit ({})", o.environment, er.fileWidth,
                     er.fileHeight, er.nitsPerUnit, er.nitsSource);
            setup.files.push_back(o.environment);
        }
        light.rotationDegrees = o.environmentRotation;
        light.backgroundRoughness = background.roughness;
        scene.environment = light;
        if (!o.given("--ambient")) { // the environment is the ambient now
            scene.ambient = glm::vec3(0.0f);
            scene.groundAmbient.reset();
        }
    } else if (background.roughness && !o.background.empty()) {
        throw UsageError("--background env/blur: needs --environment or --sky preetham");
    }
    setup.sky = useSky;
    setup.skyParams = skyParams;
    if (background.colour) scene.background = *background.colour;
    if (o.given("--sun")) {
        const std::array<float, 3> d = parseVec3("--sun-direction", o.sunDirection);
        addSun(scene, float(o.sun), {d[0], d[1], d[2]});
    }
    if (o.shading != "scene") {
        const ShadingModel model =
            parseEnum<ShadingModel>(kShadingModelNames, o.shading, "shading");
        for (auto& obj : scene.objects) obj.material.shadingModel = model;
    }
    if (!o.cameraPath.empty()) {
        scene.path = loadCameraPath(o.cameraPath);
        setup.files.push_back(o.cameraPath);
    }
    if (o.given("--ambient")) scene.ambient = glm::vec3(float(o.ambient));
    if (o.given("--ambient-ground")) scene.groundAmbient = glm::vec3(float(o.groundAmbient));
    if (!o.camera.empty()) {
        const std::vector<float> c = parseList("--camera", o.camera);
        Camera cam;
        cam.eye = {c[0], c[1], c[2]};
        cam.target = {c[3], c[4], c[5]};
        cam.up = {c[6], c[7], c[8]};
        cam.fovYDegrees = c[9];
        cam.width = ro.width;
        cam.height = ro.height;
        cam.validate();
        setup.camera = cam;
    }
    if (o.vertexAo()) {
        std::size_t vertices = 0, triangles = 0;
        for (const auto& obj : scene.objects)
            if (obj.mesh.triangleCount() > 0) {
                vertices += obj.mesh.vertexCount();
                triangles += obj.mesh.triangleCount();
            }
        float& maxDistance = ro.vertexAo->disks.maxDistance;
        std::string why;
        if (o.diskMaxDistance == "auto") {
            // The first frame's eye: --camera, else the scene's camera or path as the
            // frames take it; with neither, the render frames the scene from outside.
            const bool placed = setup.camera || scene.camera || scene.path.size() >= 2;
            const glm::vec3 eye = setup.camera ? setup.camera->eye
                                  : placed     ? cameraOnPath(scene, 0.0f, ro.width, ro.height).eye
                                               : scene.bounds().hi + 1.0f;
            maxDistance = render::autoDiskMaxDistance(scene, setup.subject, eye);
            const bool inside = !std::isinf(maxDistance);
            why = inside ? " (auto: the camera is inside the scene)" : " (auto)";
        }
        const std::string reach = std::isinf(maxDistance)
                                      ? "the whole scene occludes"
                                      : fmt::format("occluders within {:.3g}", maxDistance);
        if (ro.vertexAo->method == render::VertexAoMethod::DiskPixel)
            log.info("AO: disks-pixel, per pixel through the tree of {} triangles (on the {}), "
                     "{} pass(es), {}{}{}",
                     triangles,
                     o.diskExecution == "auto" ? "CPU under a software GL driver, else the GPU"
                                               : o.diskExecution,
                     o.diskPasses, reach, why,
                     scene.animations.empty() ? ""
                                              : " (the tree rebuilt every frame: the mesh "
                                                "deforms)");
        else
            log.info("AO: {} per vertex{}, {} pass(es), over {} vertices, {}{}{}", o.ao,
                     o.triangleLeaves ? " with triangle leaves" : "", o.diskPasses, vertices, reach,
                     why,
                     scene.animations.empty() ? "" : " (recomputed every frame: the mesh deforms)");
    }
    if (ro.indirect) {
        if (scene.lights.empty())
            log.warn("--indirect {}: the scene has no lights to bounce (an environment's light "
                     "is not bounced)",
                     o.indirect);
        else
            log.info("indirect light: {} per vertex{}, {} bounce(s), from {} light(s), every "
                     "one shadowed by rays",
                     o.indirect,
                     o.indirect == "rays" ? fmt::format(" ({} rays)", o.indirectSamples) : "",
                     ro.indirect->light.bounces, scene.lights.size());
    }
    if (o.ao != "none" && !o.vertexAo()) {
        ro.ssao = ssaoParams(o.ssao, render::parseSsaoMethod(o.ao),
                             defaultAoRadius(setup.subject, scene.unitsAreMetres), log);
        applyTunables(o, ro);
        log.info("AO: {} radius {:.3g}, guard band {} px", o.ao, ro.ssao->radius, ro.aoGuardBand);
        ro.validate();
    }
    return setup;
}

} // namespace chiaro::cli
