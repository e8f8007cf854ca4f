#include "ssao_options.h"

#include "chiaro/core/error.h"
#include "chiaro/render/gltf_scene.h"
#include "chiaro/scene/mesh_import.h"
#include "chiaro/scene/procedural.h"
#include "cli_util.h"

#include <cmath>

namespace chiaro::cli {

void addSsaoOptions(CLI::App* cmd, SsaoOptions& o) {
    cmd->add_option("--ao-quality", o.quality,
                    "Sample-count preset: low, medium, high, ultra (crytek/hemisphere points "
                    "8/16/32/64; hbao directions x steps 4x3/6x4/8x6/16x8; gtao slices x steps "
                    "1x4/2x4/2x6/4x10)")
        ->capture_default_str();
    cmd->add_option(
        "--ao-radius", o.radius,
        "AO radius in scene units (default: 0.5, or 10% of the scene's bounding radius when "
        "that is less)");
    cmd->add_option("--ao-samples", o.samples,
                    "Override the preset: points (crytek, hemisphere), directions (hbao), "
                    "slices (gtao); 1..256");
    cmd->add_option("--ao-steps", o.steps, "Override the preset: steps (hbao, gtao); 1..64");
    cmd->add_option("--ao-noise", o.noise, "Per-pixel noise: tile4x4, ign, blue-noise")
        ->capture_default_str();
    cmd->add_flag("--ao-no-blur", o.noBlur, "Turn the depth-aware bilateral blur off");
    cmd->add_flag("--ao-half-res", o.halfRes, "Estimate at half resolution, upsample depth-aware");
    cmd->add_flag("--ao-temporal", o.temporal, "Accumulate AO across the frames of a sequence");
    cmd->add_flag("--ao-halo-fix", o.haloFix,
                  "Crytek/hemisphere: clip occluder depths with a blurred depth (halo fix)");
    cmd->add_option("--ao-iterations", o.iterations,
                    "Converged still mode: average this many noise patterns (1..256)")
        ->capture_default_str();
    cmd->add_flag("--ao-multibounce", o.multiBounce, "GTAO's multi-bounce fit on the ambient term");
    cmd->add_option("--ao-thickness", o.thickness,
                    "GTAO thin-occluder heuristic, horizon relaxation 0 (off)..1")
        ->capture_default_str();
    cmd->add_option("--ao-falloff", o.falloff,
                    "GTAO distance falloff width, a fraction of the radius (0, 1]")
        ->capture_default_str();
}

render::SsaoParams ssaoParams(const SsaoOptions& o, render::SsaoMethod method, float defaultRadius,
                              const Logger& log) {
    render::SsaoParams p;
    p.method = method;
    p.applyQuality(render::parseSsaoQuality(o.quality));
    p.radius = o.radius ? float(*o.radius) : defaultRadius;
    if (o.radius && !(std::isfinite(*o.radius) && *o.radius > 0))
        throw UsageError(fmt::format("--ao-radius must be a positive number (got {})", *o.radius));
    if (o.samples != 0)
        p.crytek.samples = p.hemisphere.samples = p.hbao.directions = p.gtao.slices = o.samples;
    if (o.steps != 0) p.hbao.steps = p.gtao.steps = o.steps;
    p.noise = render::parseSsaoNoise(o.noise);
    p.blur = !o.noBlur;
    p.halfResolution = o.halfRes;
    p.temporal = o.temporal;
    p.haloFix = o.haloFix;
    p.iterations = o.iterations;
    p.gtao.multiBounce = o.multiBounce;
    p.gtao.thickness = float(o.thickness);
    p.gtao.falloff = float(o.falloff);
    for (const std::string& w : p.clampCounts()) log.warn("{}", w);
    p.validate();
    return p;
}

render::RenderScene loadSceneArgument(const std::string& arg, int width, int height, bool ground,
                                      const Logger& log, Bounds* subject) {
    render::RenderScene scene;
    const std::string ext = extensionOf(arg);
    if (arg == "builtin") {
        scene = render::builtinScene();
    } else if (ext == ".gltf" || ext == ".glb") {
        render::GltfReport report;
        scene = render::loadGltfScene(arg, &report);
        for (const auto& w : report.warnings) log.warn("{}: {}", arg, w);
        log.info("{}: {} primitive(s), {} triangles, {} light(s){}", arg, report.primitives,
                 report.triangles, report.lights, report.camera ? ", camera" : "");
    } else { // any other mesh through assimp: no lights, no camera
        MeshReport mr;
        Mesh mesh = importMesh(arg, ImportOptions{}, &mr);
        for (const auto& w : mr.warnings()) log.warn("{}: {}", arg, w);
        log.info("{}: {} triangles", arg, mesh.triangleCount());
        scene.name = arg;
        scene.objects.push_back({std::move(mesh), render::Material{}, glm::mat4(1.0f)});
    }
    const Bounds b = scene.bounds();
    if (subject) *subject = b;
    if (!scene.camera) scene.camera = frameBounds(b, width, height, 45.0f);
    if (ground) { // a plane under the bounds, 3x their horizontal extent
        const glm::vec3 c = b.centre(), e = b.hi - b.lo;
        const float s = 1.5f * std::max(e.x, e.z);
        scene.objects.push_back(
            {makeQuad({c.x - s, b.lo.y, c.z + s}, {2 * s, 0, 0}, {0, 0, -2 * s}, 8),
             render::Material{}, glm::mat4(1.0f)});
    }
    return scene;
}

} // namespace chiaro::cli
