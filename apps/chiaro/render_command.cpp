#include "render_command.h"

#include "chiaro/ao/raytraced.h"
#include "chiaro/core/error.h"
#include "chiaro/core/progress.h"
#include "chiaro/env/environment.h"
#include "chiaro/env/sky.h"
#include "chiaro/gpu/context.h"
#include "chiaro/io/image_io.h"
#include "chiaro/render/renderer.h"
#include "chiaro/scene/camera_path.h"
#include "chiaro/scene/gltf_import.h"
#include "chiaro/scene/mesh_import.h"
#include "chiaro/scene/scene_loader.h"
#include "cli_util.h"
#include "ssao_options.h"

#include <fmt/format.h>
#include <fstream>
#include <glm/trigonometric.hpp>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace chiaro::cli {

struct RenderCommand::Options {
    CLI::App* cmd = nullptr;
    std::string scene = "builtin", output, size = "1280x720", camera, op = "reinhard",
                exposure = "auto", hdrOut, statsJson, graph;
    double ev100 = 0;
    int frames = 1;
    double fps = 30;
    bool profile = false, progress = false, noAdaptation = false, force = false,
         allowExternalFiles = false, noBloom = false, ambientSpecular = false;
    float bloomStrength = 0.04f;
    double ambient = -1, sun = -1, groundAmbient = -1;
    std::string sky, environment, background;
    double environmentNits = 0;
    float environmentRotation = 0, turbidity = 2.5f, sunElevation = 35, sunAzimuth = 135,
          albedo = 0.2f, sunElevationEnd = 0;
    int environmentSize = 256;
    std::string sunDirection = "-0.4,-0.8,-0.45";
    std::string shading = "scene", cameraPath, dither = "ordered";
    GLenum hdrFormat = GL_RGBA16F;
    std::string ao = "none", aoOut;
    int aoGuardBand = 0;
    SsaoOptions ssao;
};

namespace {

fs::path frameName(const fs::path& out, int frame, int frames) {
    if (frames == 1) return out;
    return out.parent_path() /
           fmt::format("{}_{:04d}{}", out.stem().string(), frame, out.extension().string());
}

} // namespace

RenderCommand::RenderCommand(CLI::App& app) : m(std::make_unique<Options>()) {
    Options& o = *m;
    o.cmd = app.add_subcommand(
        "render", "Render a scene on the GPU (headless OpenGL 4.5): deferred shading in cd/m², "
                  "auto exposure with eye adaptation, tone mapping");
    o.cmd
        ->add_option("SCENE", o.scene,
                     "Scene: 'builtin' (a dim room opening onto a sunlit yard), "
                     "'builtin:spheres' (metal and dielectric spheres, roughness 0..1: an IBL "
                     "test card), 'builtin:cubemap' (a mirror sphere and glass, as the DirectX "
                     "HDRCubeMap sample), 'builtin:demo' (the AO demo mesh), or a glTF 2.0 "
                     "file (.gltf/.glb) with its cameras and KHR_lights_punctual lights")
        ->capture_default_str();
    o.cmd->add_option("--sky", o.sky,
                      "Light the scene with an analytic sky and its sun: 'preetham' (Preetham et "
                      "al. 1999, in cd/m², the sun a shadowed directional light), or 'none'. "
                      "Default for a scene file without lights: preetham");
    o.cmd->add_option("--turbidity", o.turbidity, "--sky: turbidity, 1.7 (clear) .. 10 (hazy)")
        ->capture_default_str();
    o.cmd->add_option("--sun-elevation", o.sunElevation, "--sky: the sun above the horizon, °")
        ->capture_default_str();
    o.cmd
        ->add_option("--sun-azimuth", o.sunAzimuth,
                     "--sky: the sun's azimuth, ° (0 towards -Z, 90 towards +X)")
        ->capture_default_str();
    o.cmd->add_option("--albedo", o.albedo, "--sky: the ground's albedo below the horizon")
        ->capture_default_str();
    o.cmd->add_option("--sun-elevation-end", o.sunElevationEnd,
                      "--sky with --frames: a time of day, the sun rising or setting from "
                      "--sun-elevation to this elevation over the sequence (the sky, its "
                      "prefiltered cube and the shadow map follow every frame)");
    o.cmd->add_option("--environment", o.environment,
                      "Image-based lighting from an HDR environment: a 2:1 equirect (.hdr .exr "
                      ".pfm, top row the zenith) or a cube cross; diffuse from its SH9 "
                      "irradiance, specular from its GGX-prefiltered cube");
    o.cmd->add_option("--environment-nits-per-unit", o.environmentNits,
                      "cd/m² per environment unit (default: the EXR's whiteLuminance, else 179)");
    o.cmd
        ->add_option("--environment-rotation", o.environmentRotation,
                     "Turn the environment (or sky) about +Y, degrees")
        ->capture_default_str();
    o.cmd
        ->add_option("--environment-size", o.environmentSize,
                     "Face size of the environment's cubes (a power of two)")
        ->capture_default_str();
    o.cmd->add_option("--background", o.background,
                      "Behind the scene: 'env' (the environment, sharp; the default with one), "
                      "'blur:R' (the environment prefiltered at roughness R in 0..1), or "
                      "'color:L' / 'color:R,G,B' (cd/m²)");
    o.cmd->add_option("--sun", o.sun, "Add a shadowed directional light of this illuminance, lux");
    o.cmd->add_option("--sun-direction", o.sunDirection, "Direction the added sun shines in, x,y,z")
        ->capture_default_str();
    o.cmd->add_option("--ambient", o.ambient,
                      "Uniform ambient luminance reflected by every surface, cd/m² (glTF: 0)");
    o.cmd->add_option("--ambient-ground", o.groundAmbient,
                      "Ambient luminance from below the horizon, cd/m² (default: --ambient, "
                      "uniform); with --ao gtao the lookup uses the bent normal");
    o.cmd
        ->add_option("-o,--output", o.output,
                     "Display image (.png); sequences get _0000 … suffixes")
        ->required();
    o.cmd->add_option("--size", o.size, "Image size WxH (at most 16384 per side)")
        ->capture_default_str();
    o.cmd->add_option("--camera", o.camera,
                      "ex,ey,ez,tx,ty,tz,ux,uy,uz,fovy: eye, target, up, vertical FOV (degrees); "
                      "default: the scene's camera");
    o.cmd
        ->add_option("--op", o.op,
                     "Tone curve: a global operator (`chiaro operators --gpu`); the local and "
                     "histogram operators are chiaro tonemap's")
        ->check(CLI::IsMember(operatorNames(true)))
        ->capture_default_str();
    auto* ev = o.cmd->add_option("--ev100", o.ev100,
                                 "Manual exposure: EV100 of the luminance mapped to middle grey");
    o.cmd->add_option("--exposure", o.exposure, "'auto' (default): measured, with eye adaptation")
        ->excludes(ev);
    o.cmd->add_option("--hdr-out", o.hdrOut, "Also write the last frame's HDR (cd/m², .exr)");
    o.cmd->add_option("--frames", o.frames, "Frames along the scene's camera path (1..10000)")
        ->capture_default_str();
    o.cmd->add_option("--fps", o.fps, "Frames per second of a sequence (adaptation time)")
        ->capture_default_str();
    o.cmd->add_flag("--no-adaptation", o.noAdaptation, "Jump to the measured exposure every frame");
    addChoice<GLenum>(o.cmd, "--hdr-format", o.hdrFormat, render::kHdrFormatNames,
                      "HDR render target")
        ->capture_default_str();
    std::vector<std::string> shadings = {"scene"}; // as each material defines it
    for (const std::string& name : enumNames<ShadingModel>(kShadingModelNames))
        shadings.push_back(name);
    o.cmd
        ->add_option("--shading", o.shading,
                     "Shading model for every material ('scene': as each material defines it)")
        ->check(CLI::IsMember(shadings))
        ->capture_default_str();
    o.cmd->add_option(
        "--camera-path", o.cameraPath,
        "JSON list of {\"eye\": [x,y,z], \"target\": [x,y,z]} key points for --frames");
    o.cmd
        ->add_option("--dither", o.dither,
                     "Before 8-bit quantisation: ordered (Bayer 8×8), blue-noise (void-and-cluster "
                     "64×64), none")
        ->check(CLI::IsMember(ditherNames()))
        ->capture_default_str();
    o.cmd->add_flag("--no-bloom", o.noBloom, "Turn bloom off");
    o.cmd->add_flag("--ambient-specular", o.ambientSpecular,
                    "Add the ambient's GGX specular (metallic-roughness materials), with "
                    "specular occlusion from GTAO's bent normal (other --ao methods: from the AO)");
    o.cmd
        ->add_option("--bloom-strength", o.bloomStrength,
                     "Fraction of the energy above 4× the adapted luminance that bloom spreads")
        ->capture_default_str();
    std::vector<std::string> aoMethods = {"none"};
    for (const std::string& name : enumNames<render::SsaoMethod>(render::kSsaoMethodNames))
        aoMethods.push_back(name);
    o.cmd->add_option("--ao", o.ao, "Screen-space AO on the ambient term")
        ->check(CLI::IsMember(aoMethods))
        ->capture_default_str();
    o.cmd
        ->add_option("--ao-guard-band", o.aoGuardBand,
                     "Render the G-buffer this many pixels wider on every side for AO (0..512)")
        ->capture_default_str();
    o.cmd->add_option("--ao-out", o.aoOut, "Also write the last frame's AO buffer (grey .png)");
    addSsaoOptions(o.cmd, o.ssao);
    o.cmd->add_flag("--profile", o.profile, "Print the GPU time of every pass");
    o.cmd->add_option("--graph", o.graph,
                      "Write the frame graph (passes, resources, formats, sizes) as a diagram: "
                      ".dot (Graphviz text), .png or .svg (drawn by Graphviz's dot)");
    o.cmd->add_option("--stats-json", o.statsJson,
                      "Write exposure, luminance and pass times as JSON");
    o.cmd->add_flag("--progress", o.progress, "Show progress even when stderr is not a terminal");
    o.cmd->add_flag("--force", o.force, "Overwrite outputs named like inputs");
    addAllowExternalFiles(o.cmd, o.allowExternalFiles);
    o.cmd->footer("\nExamples:\n  chiaro render -o room.png --size 1920x1080 --profile\n"
                  "  chiaro render -o walk.png --frames 120 --fps 30 --hdr-out last.exr   # eye "
                  "adaptation, dim room to sunlit yard\n"
                  "Units: lights in candela / lux, the HDR frame in cd/m².");
}

RenderCommand::~RenderCommand() = default;

std::string RenderCommand::option(const std::string& parameter) const {
    if (parameter == "operator") return "--op";
    if (parameter == "guard band") return "--ao-guard-band";
    if (const auto ao = ssaoOption(parameter)) return *ao;
    return optionFor(parameter);
}

bool RenderCommand::selected() const {
    return bool(*m->cmd);
}

int RenderCommand::run(const Logger& log, bool quiet) const {
    const Options& o = *m;
    render::RenderOptions ro;
    std::tie(ro.width, ro.height) = parseSize("--size", o.size);
    ro.op = parseOperator(o.op);
    if (o.exposure != "auto") throw UsageError("--exposure takes 'auto' (use --ev100 for manual)");
    if (o.cmd->count("--ev100")) ro.ev100 = float(o.ev100);
    ro.adaptation = !o.noAdaptation;
    ro.bloom = !o.noBloom;
    ro.ambientSpecular = o.ambientSpecular;
    ro.dither = parseDither(o.dither);
    ro.hdrFormat = o.hdrFormat;
    ro.bloomParams.strength = o.bloomStrength;
    ro.aoGuardBand = o.aoGuardBand;
    if (o.ao == "none" && !o.aoOut.empty()) throw UsageError("--ao-out needs --ao METHOD");
    if (!o.aoOut.empty() && extensionOf(o.aoOut) != ".png")
        throw UsageError(fmt::format("{}: --ao-out must be .png", o.aoOut));
    { // every option is checked before the scene is read; the AO radius's default needs the
      // scene, so a stand-in radius lets the rest of the AO options be checked now
        render::RenderOptions early = ro;
        if (o.ao != "none")
            early.ssao =
                ssaoParams(o.ssao, render::parseSsaoMethod(o.ao), 1.0f, Logger(LogLevel::Quiet));
        early.validate();
    }
    if (o.frames < 1 || o.frames > 10000) throw UsageError("--frames must be within 1..10000");
    if (!(o.fps > 0 && o.fps <= 1000)) throw UsageError("--fps must be within (0, 1000]");
    if (extensionOf(o.output) != ".png")
        throw UsageError(fmt::format("{}: the display image must be .png", o.output));
    if (!o.hdrOut.empty() && extensionOf(o.hdrOut) != ".exr")
        throw UsageError(fmt::format("{}: --hdr-out must be .exr", o.hdrOut));
    const bool builtin = o.scene == "builtin";        // the room, with its own lights
    const bool generated = isGeneratedScene(o.scene); // no file to read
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
    if (o.cmd->count("--sun") && o.sky == "preetham")
        throw UsageError("--sky preetham brings its own sun: set it with --sun-elevation, "
                         "--sun-azimuth and --turbidity instead of --sun");
    const bool timeOfDay = o.cmd->count("--sun-elevation-end") > 0;
    if (timeOfDay && o.sky != "preetham")
        throw UsageError(
            "--sun-elevation-end moves the sun of --sky preetham: give --sky preetham");
    if (timeOfDay && o.frames < 2)
        throw UsageError("--sun-elevation-end moves the sun over a sequence: give --frames N");
    if (timeOfDay && !(o.sunElevationEnd >= 0 && o.sunElevationEnd <= 90))
        throw UsageError("--sun-elevation-end must be within 0..90 degrees");
    if (!std::isfinite(o.environmentRotation))
        throw UsageError("--environment-rotation must be a finite angle in degrees");
    env::SkyParams skyParams;
    skyParams.turbidity = o.turbidity;
    skyParams.sunElevationDegrees = o.sunElevation;
    skyParams.sunAzimuthDegrees = o.sunAzimuth;
    skyParams.groundAlbedo = o.albedo;
    skyParams.validate();
    // --background: env | blur:R | color:L | color:R,G,B.
    std::optional<float> backgroundRoughness = 0.0f;
    std::optional<glm::vec3> backgroundColour;
    if (!o.background.empty()) {
        if (o.background == "env") {
        } else if (o.background.rfind("blur:", 0) == 0) {
            const double r = parseNumber("--background blur:R", o.background.substr(5));
            if (!(r >= 0 && r <= 1)) throw UsageError("--background blur:R needs R within 0..1");
            backgroundRoughness = float(r);
        } else if (o.background.rfind("color:", 0) == 0) {
            const std::vector<float> c = parseList("--background color:", o.background.substr(6));
            if (c.size() != 1 && c.size() != 3)
                throw UsageError("--background color: takes one luminance or R,G,B (cd/m²)");
            for (float v : c)
                if (!(std::isfinite(v) && v >= 0))
                    throw UsageError("--background color: values must be >= 0 cd/m²");
            backgroundColour = c.size() == 1 ? glm::vec3(c[0]) : glm::vec3(c[0], c[1], c[2]);
            backgroundRoughness.reset();
        } else {
            throw UsageError(fmt::format("--background takes env, blur:R or color:R,G,B (got "
                                         "'{}')",
                                         o.background));
        }
    }
    if (o.environmentSize < 8 || o.environmentSize > 2048 ||
        (o.environmentSize & (o.environmentSize - 1)) != 0)
        throw UsageError("--environment-size must be a power of two within 8..2048");
    ro.environmentParams.size = o.environmentSize;
    ro.environmentParams.levels = std::min(7, int(std::log2(double(o.environmentSize))) + 1);
    if (o.cmd->count("--ambient") && !(std::isfinite(o.ambient) && o.ambient >= 0))
        throw UsageError("--ambient must be >= 0 cd/m²");
    if (o.cmd->count("--ambient-ground") &&
        !(std::isfinite(o.groundAmbient) && o.groundAmbient >= 0))
        throw UsageError("--ambient-ground must be >= 0 cd/m²");
    std::vector<fs::path> inputs;
    if (!generated) inputs.push_back(o.scene);
    if (!o.cameraPath.empty()) inputs.push_back(o.cameraPath);
    if (!o.environment.empty()) inputs.push_back(o.environment);
    // Every output is declared (and checked) now; all are put in place together at the end,
    // or none: a failed frame or a failed --stats-json leaves nothing of this run behind.
    OutputSet outputs(inputs, o.force);
    std::vector<fs::path> frameFiles;
    for (int f = 0; f < o.frames; ++f)
        frameFiles.push_back(outputs.add(frameName(o.output, f, o.frames)));
    const fs::path hdrFile = o.hdrOut.empty() ? fs::path() : outputs.add(o.hdrOut);
    const fs::path aoFile = o.aoOut.empty() ? fs::path() : outputs.add(o.aoOut);
    const fs::path statsFile = o.statsJson.empty() ? fs::path() : outputs.add(o.statsJson);
    fs::path graphFile;
    if (!o.graph.empty()) {
        const std::string ext = extensionOf(o.graph);
        if (ext != ".dot" && ext != ".png" && ext != ".svg")
            throw UsageError(fmt::format("{}: --graph must be .dot, .png or .svg", o.graph));
        if (ext != ".dot" && !haveExecutable("dot"))
            throw IoError(o.graph, "drawing the graph needs Graphviz's dot (apt install graphviz); "
                                   "write .dot instead");
        graphFile = outputs.add(o.graph);
    }

    LoadOptions lo;
    lo.width = ro.width;
    lo.height = ro.height;
    lo.allowExternalFiles = o.allowExternalFiles;
    LoadReport loaded;
    RenderScene scene = loadSceneArgument(o.scene, lo, log, &loaded);
    outputs.addInputs(loaded.files); // a scene's .bin and textures are inputs too
    const Bounds subject = loaded.subject;
    const bool unlit = scene.lights.empty() && !o.cmd->count("--sun") && o.sky.empty() &&
                       o.environment.empty() && !o.cmd->count("--ambient") && !builtin;
    bool useSky = o.sky == "preetham";
    if (unlit) {
        useSky = true;
        log.info("{}: the scene has no lights: lit by the default sky (--sky preetham: "
                 "turbidity {:g}, sun {:g}° up at azimuth {:g}°); --sky none leaves it dark, "
                 "--environment FILE, --sun or --ambient light it otherwise",
                 o.scene, skyParams.turbidity, skyParams.sunElevationDegrees,
                 skyParams.sunAzimuthDegrees);
    }
    if (o.sky == "none" && scene.lights.empty() && !o.cmd->count("--sun") &&
        o.environment.empty() && !o.cmd->count("--ambient") && !builtin)
        log.warn("{}: the scene defines no lights and --sky none was given: it will be black",
                 o.scene);
    for (const char* opt : {"--turbidity", "--sun-elevation", "--sun-azimuth", "--albedo"})
        if (!useSky && o.cmd->count(opt))
            log.warn("{} has no effect without --sky preetham (the scene has its own lights)", opt);
    if (o.environment.empty() && o.cmd->count("--environment-nits-per-unit"))
        log.warn("--environment-nits-per-unit has no effect without --environment");
    if (useSky || !o.environment.empty()) {
        EnvironmentLight light;
        if (useSky) {
            // The sky without its disc lights the scene (SH9 + prefiltered cube); the sun's
            // light is the shadowed directional light, and its disc is drawn behind; the
            // rotation turns both.
            const env::SkyLighting sky = env::skyLighting(skyParams, o.environmentRotation);
            light = sky.environment;
            addSun(scene, sky.sun.intensity, sky.sun.direction);
        } else {
            env::EnvironmentOptions eo;
            if (o.cmd->count("--environment-nits-per-unit")) eo.nitsPerUnit = o.environmentNits;
            env::EnvironmentReport er;
            light.radiance = std::make_shared<Image>(env::loadEnvironment(o.environment, eo, &er));
            if (er.nonFinite + er.negative)
                log.warn("{}: {} NaN/infinite and {} negative texel value(s) set to 0",
                         o.environment, er.nonFinite, er.negative);
            log.info("{}: {}x{}, {} cd/m² per unit ({})", o.environment, er.fileWidth,
                     er.fileHeight, er.nitsPerUnit, er.nitsSource);
        }
        light.rotationDegrees = o.environmentRotation;
        light.backgroundRoughness = backgroundRoughness;
        scene.environment = light;
        if (!o.cmd->count("--ambient")) { // the environment is the ambient now
            scene.ambient = glm::vec3(0.0f);
            scene.groundAmbient.reset();
        }
    } else if (backgroundRoughness && !o.background.empty()) {
        throw UsageError("--background env/blur: needs --environment or --sky preetham");
    }
    if (backgroundColour) scene.background = *backgroundColour;
    if (o.cmd->count("--sun")) {
        const std::array<float, 3> d = parseVec3("--sun-direction", o.sunDirection);
        addSun(scene, float(o.sun), {d[0], d[1], d[2]});
    }
    if (o.shading != "scene") {
        const ShadingModel model =
            parseEnum<ShadingModel>(kShadingModelNames, o.shading, "shading");
        for (auto& obj : scene.objects) obj.material.shadingModel = model;
    }
    if (!o.cameraPath.empty()) scene.path = loadCameraPath(o.cameraPath);
    if (o.cmd->count("--ambient")) scene.ambient = glm::vec3(float(o.ambient));
    if (o.cmd->count("--ambient-ground")) scene.groundAmbient = glm::vec3(float(o.groundAmbient));
    if (o.ao != "none") {
        ro.ssao = ssaoParams(o.ssao, render::parseSsaoMethod(o.ao),
                             defaultAoRadius(subject, scene.unitsAreMetres), log);
        log.info("AO: {} radius {:.3g}, guard band {} px", o.ao, ro.ssao->radius, ro.aoGuardBand);
        ro.validate();
    }
    std::optional<Camera> fixed;
    if (!o.camera.empty()) {
        const std::vector<float> c = parseList("--camera", o.camera);
        if (c.size() != 10) throw UsageError("--camera expects 10 numbers: eye, target, up, fovy");
        Camera cam;
        cam.eye = {c[0], c[1], c[2]};
        cam.target = {c[3], c[4], c[5]};
        cam.up = {c[6], c[7], c[8]};
        cam.fovYDegrees = c[9];
        cam.width = ro.width;
        cam.height = ro.height;
        cam.validate();
        fixed = cam;
    }
    // Every frame's camera is checked before the first is rendered: a path whose eye passes
    // through its target fails now, naming the file and the frame, not after some frames.
    auto frameCamera = [&](int f) {
        const float t = o.frames == 1 ? 0.0f : float(f) / float(o.frames - 1);
        Camera cam = fixed ? *fixed : cameraOnPath(scene, t, ro.width, ro.height);
        cam.width = ro.width;
        cam.height = ro.height;
        return cam;
    };
    for (int f = 0; f < o.frames && !fixed; ++f) {
        try {
            frameCamera(f).validate();
        } catch (const UsageError& e) {
            const std::string source = o.cameraPath.empty() ? o.scene : o.cameraPath;
            throw IoError(source, fmt::format("frame {}: {}", f, e.what()));
        }
    }
    gpu::EglContext context(gpu::ContextOptions{gpu::Platform::Auto, false});
    log.info("GPU: {} ({}), EGL {}", context.info().renderer, context.info().version,
             context.info().platform);
    render::Renderer renderer(scene, ro);
    ProgressBar bar("render", std::uint64_t(o.frames),
                    quiet ? ProgressMode::Never
                          : (o.progress ? ProgressMode::Always : ProgressMode::Auto));
    json frames = json::array();
    const float dt = float(1.0 / o.fps);
    for (int f = 0; f < o.frames; ++f) {
        if (timeOfDay && f > 0) { // the sun moves: the sky, its cube and the shadows follow
            env::SkyParams p = skyParams;
            const float t = float(f) / float(std::max(o.frames - 1, 1));
            p.sunElevationDegrees = o.sunElevation + (o.sunElevationEnd - o.sunElevation) * t;
            env::SkyLighting sky = env::skyLighting(p, o.environmentRotation);
            sky.environment.backgroundRoughness = scene.environment->backgroundRoughness;
            renderer.updateSky(sky.environment, sky.sun.direction, sky.sun.intensity);
        }
        renderer.render(frameCamera(f), dt, f == 0);
        context.check("rendering a frame");
        outputs.write(frameFiles[std::size_t(f)],
                      [&](const fs::path& p) { writeEncoded(p, renderer.readDisplay()); });
        const render::AdaptationState a = renderer.adaptation();
        frames.push_back({{"frame", f},
                          {"adapted_cd_m2", a.adaptedLuminance},
                          {"target_cd_m2", a.targetLuminance},
                          {"ev100", a.ev100}});
        bar.add();
    }
    bar.finish();
    if (!o.hdrOut.empty())
        outputs.write(hdrFile, [&](const fs::path& p) {
            WriteOptions wo;
            wo.whiteLuminance = 1.0f; // the values are cd/m²: tonemap and --environment read it
            writeImage(p, renderer.readHdr(), wo);
        });
    if (!o.aoOut.empty()) {
        WriteOptions wo;
        wo.encode.transfer = Transfer::Linear; // AO is data, not colour
        outputs.write(aoFile, [&](const fs::path& p) { writeImage(p, renderer.readAo(), wo); });
    }
    if (!o.graph.empty())
        outputs.write(graphFile, [&](const fs::path& p) { writeGraph(p, renderer.graph().dot()); });
    const auto times = renderer.passTimes();
    double total = 0; // the passes; their stages are inside them
    for (const auto& t : times)
        if (t.depth == 0) total += t.ms;
    if (o.profile) {
        std::printf("%-14s %10s %8s\n", "pass", "GPU ms", "share");
        for (const auto& t : times)
            std::printf("%*s%-*s %10.3f %7.1f%%\n", 2 * t.depth, "", 14 - 2 * t.depth,
                        t.name.c_str(), t.ms, total > 0 ? 100 * t.ms / total : 0.0);
        std::printf("%-14s %10.3f\n", "frame", total);
    }
    const render::LuminanceResult lum = renderer.luminance();
    const render::AdaptationState a = renderer.adaptation();
    if (!o.statsJson.empty()) {
        json passes = json::object();
        for (const auto& t : times) passes[t.name] = t.ms;
        json j = {{"gpu", context.info().renderer},
                  {"width", ro.width},
                  {"height", ro.height},
                  {"operator", o.op},
                  {"pass_ms", passes},
                  {"frame_ms", total},
                  {"log_average_cd_m2", lum.logAverage},
                  {"min_cd_m2", lum.minLuminance},
                  {"max_cd_m2", lum.maxLuminance},
                  {"frames", frames}};
        outputs.write(statsFile, [&](const fs::path& p) { writeText(p, j.dump(2) + "\n"); });
    }
    outputs.commit();
    log.info("rendered {} frame(s) {}x{}: adapted {:.3g} cd/m² (EV100 {:.1f}), scene "
             "{:.3g}..{:.3g} cd/m², GPU {:.2f} ms/frame",
             o.frames, ro.width, ro.height, a.adaptedLuminance, a.ev100, lum.minLuminance,
             lum.maxLuminance, total);
    return 0;
}

} // namespace chiaro::cli
