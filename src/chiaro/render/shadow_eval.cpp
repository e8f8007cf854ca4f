#include "chiaro/render/shadow_eval.h"

#include "chiaro/ao/embree.h"
#include "chiaro/ao/light_ray.h"
#include "chiaro/ao/ray_offset.h"
#include "chiaro/ao/screen_ao.h"
#include "chiaro/core/error.h"
#include "chiaro/core/glsl.h"
#include "chiaro/core/parallel.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/io/canvas.h"
#include "chiaro/render/ao_frame.h"
#include "chiaro/render/gpu_scene.h"
#include "chiaro/render/passes/shadow/shadow_mask_pass.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <functional>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>
#include <limits>

namespace chiaro::render {

void ShadowEvalSettings::validate() const {
    if (width < 1 || height < 1 || width > 16384 || height > 16384)
        throw ParameterError("size", "must be within 1..16384 per side");
    if (views < 1 || views > 64) throw ParameterError("views", "must be within 1..64");
    if (penumbraBand < 0 || penumbraBand > 64)
        throw ParameterError("penumbra band", "must be within 0..64 pixels");
    if (!(grazing >= 0 && grazing < 1)) throw ParameterError("grazing", "must be within 0..1");
    if (timeWidth < 0 || timeHeight < 0 || timeWidth > 16384 || timeHeight > 16384)
        throw ParameterError("time size", "must be within 0..16384 per side");
    shadows.validate();
}

namespace {

// Traced visibility of each pixel from `light`: 1 open, 0 blocked, −1 not compared (no hit,
// a silhouette where raster and rays see different surfaces — their view depths `traced`
// and `raster` differ —, outside the light's reach, or grazing).
std::vector<signed char> traceVisibility(const EmbreeScene& rt, const PrimaryHits& hits,
                                         const std::vector<float>& traced,
                                         const std::vector<float>& raster, const Light& l,
                                         float grazing) {
    std::vector<signed char> vis(traced.size(), -1);
    parallelFor(traced.size(), [&](std::size_t i) {
        const float d = traced[i];
        if (!hits.hit[i] || !(std::abs(raster[i] - d) <= 2e-3f * d + 1e-3f)) return;
        const SurfacePoint& s = hits.points[i];
        const LightRay ray = lightRayAt(l, s.position);
        if (ray.illuminance <= 0 || glm::dot(s.geometricNormal, ray.toLight) < grazing) return;
        vis[i] = occluded(rt, offsetRayOrigin(s.position, s.geometricNormal), ray) ? 0 : 1;
    });
    return vis;
}

// Pixels within `band` (Chebyshev distance) of an edge of the traced visibility.
std::vector<char> penumbraBand(const std::vector<signed char>& vis, int w, int h, int band) {
    std::vector<char> edge(vis.size(), 0), out(vis.size(), 0), tmp(vis.size(), 0);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const signed char v = vis[std::size_t(y * w + x)];
            if (v < 0) continue;
            const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
            for (int k = 0; k < 4; ++k) {
                const int nx = x + dx[k], ny = y + dy[k];
                if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
                const signed char u = vis[std::size_t(ny * w + nx)];
                if (u >= 0 && u != v) edge[std::size_t(y * w + x)] = 1;
            }
        }
    // A square window of side 2 band + 1: a max filter along rows, then columns.
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            char m = 0;
            for (int k = std::max(0, x - band); k <= std::min(w - 1, x + band) && !m; ++k)
                m = edge[std::size_t(y * w + k)];
            tmp[std::size_t(y * w + x)] = m;
        }
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            char m = 0;
            for (int k = std::max(0, y - band); k <= std::min(h - 1, y + band) && !m; ++k)
                m = tmp[std::size_t(k * w + x)];
            out[std::size_t(y * w + x)] = m;
        }
    return out;
}

double millisecondsOf(const std::function<void()>& f) {
    glFinish();
    const auto start = std::chrono::steady_clock::now();
    f();
    glFinish();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
}

} // namespace

Image readShadowMask(const Renderer& renderer, int channel) {
    const RenderOptions& o = renderer.options();
    return readCroppedChannel(
        renderer.graph().texture(channel < 4 ? "shadow.mask" : "shadow.mask1"), channel % 4,
        o.aoGuardBand, o.width, o.height);
}

ShadowEvalResult evaluateShadows(const RenderScene& scene, const std::vector<Camera>& views,
                                 const ShadowEvalSettings& s, ProgressBar* progress) {
    s.validate();
    if (views.empty()) throw UsageError("shadow eval: no views");
    ShadowEvalResult result;
    result.views = views;
    const Mesh mesh = scene.worldMesh();
    const EmbreeDevice device;
    const EmbreeScene rt(device, mesh, BvhQuality::High);
    device.check("shadow eval: scene");

    RenderOptions o;
    o.width = s.width;
    o.height = s.height;
    o.shadows = s.shadows;
    o.adaptation = false;
    o.keepAllResources = true; // the mask and the depth are read back
    Renderer renderer(scene, o);
    const ShadowMapsPass* maps = renderer.shadowMaps();
    if (!maps) throw UsageError(fmt::format("{}: no light casts a shadow", scene.name));
    result.warnings = maps->plan().warnings;
    for (const ShadowPlan::Entry& e : maps->plan().lights) {
        ShadowLightEval le;
        le.light = e.light;
        le.type = enumName<Light::Type>(kLightTypeNames, scene.lights[std::size_t(e.light)].type);
        result.lights.push_back(le);
    }
    const std::size_t n = std::size_t(s.width) * std::size_t(s.height);
    for (const Camera& view : views) {
        Camera cam = view;
        cam.width = s.width;
        cam.height = s.height;
        renderer.render(cam, 0.0f, true);
        const EncodedImage display = renderer.readDisplay();
        Image frame(s.width, s.height, 3);
        for (std::size_t i = 0; i < n * 3; ++i)
            frame.data()[i] = std::pow(float(display.bytes8.get()[i]) / 255.0f, 2.2f);
        result.frames.push_back(std::move(frame));
        const Image raster =
            readCroppedRed(renderer.graph().texture("gbuffer.viewDepth"), 0, s.width, s.height);
        const std::vector<float> rasterDepth(raster.data(), raster.data() + n);
        const PrimaryHits hits = tracePrimaryHits(rt, mesh, cam);
        std::vector<float> traced(n, 0.0f);
        const glm::mat4 camView = cam.view();
        for (std::size_t i = 0; i < n; ++i)
            if (hits.hit[i]) traced[i] = -(camView * glm::vec4(hits.points[i].position, 1.0f)).z;
        std::vector<Image> maps_;
        for (std::size_t k = 0; k < result.lights.size(); ++k) {
            ShadowLightEval& le = result.lights[k];
            const Light& l = scene.lights[std::size_t(le.light)];
            const std::vector<signed char> vis =
                traceVisibility(rt, hits, traced, rasterDepth, l, s.grazing);
            const std::vector<char> band = penumbraBand(vis, s.width, s.height, s.penumbraBand);
            const Image mask = readShadowMask(renderer, maps->plan().lights[k].channel);
            Image m(s.width, s.height, 3);
            for (std::size_t i = 0; i < n; ++i) {
                glm::vec3 c(0.05f); // not compared
                if (vis[i] >= 0) {
                    const bool lit = mask.data()[i] > 0.5f;
                    if (band[i]) {
                        c = glm::vec3(0.25f, 0.22f, 0.05f);
                        ++le.bandPixels;
                    } else {
                        ++le.pixels;
                        if (lit && vis[i] == 0) {
                            c = glm::vec3(1, 0.05f, 0.05f);
                            ++le.leaks;
                        } else if (!lit && vis[i] == 1) {
                            c = glm::vec3(0.1f, 0.3f, 1);
                            ++le.falseShadow;
                        } else {
                            c = glm::vec3(vis[i] ? 0.6f : 0.15f);
                        }
                    }
                }
                m.setRgb(int(i % std::size_t(s.width)), int(i / std::size_t(s.width)), c);
            }
            maps_.push_back(std::move(m));
        }
        result.maps.push_back(std::move(maps_));
        if (progress) progress->add();
    }

    if (s.timeWidth > 0 && s.timeHeight > 0) {
        // The passes alone at the timing size, on a G-buffer of view 0, each after a warm run.
        Camera big = views[0];
        big.width = s.timeWidth;
        big.height = s.timeHeight;
        const GpuScene gs(scene, false);
        GBuffer g(big.width, big.height);
        const GBufferPass gp;
        FrameContext f = frameContext(big, 0, gs, 0, true);
        gp.run(g, gs.items(), f.view, f.projection);
        ShadowMapsPass timedMaps(s.shadows, gs.items(), scene.lights, gs.centre(), gs.radius());
        ShadowMaskPass timedMask(timedMaps);
        const gpu::Texture2D mask0(GL_RGBA8, big.width, big.height);
        const gpu::Texture2D mask1(GL_RGBA8, big.width, big.height);
        const bool two = timedMaps.plan().lights.size() > 4;
        const auto runMask = [&] {
            timedMask.run(g.depth, g.normal, f.view, f.projection, mask0, two ? &mask1 : nullptr);
        };
        timedMaps.run(f);
        runMask();
        timedMaps.invalidate();
        result.allMapsMs = millisecondsOf([&] { timedMaps.run(f); });
        Camera moved = big;
        moved.eye += 0.01f * (moved.target - moved.eye);
        FrameContext f2 = frameContext(moved, 0, gs, 0, false);
        result.cascadesMs = millisecondsOf([&] { timedMaps.run(f2); });
        result.maskMs = millisecondsOf(runMask);
        RenderOptions ot = o;
        ot.width = big.width;
        ot.height = big.height;
        ot.keepAllResources = false;
        Renderer timed(scene, ot);
        timed.render(big, 0, true);
        result.frameMs = millisecondsOf([&] { timed.render(moved, 1.0f / 30, false); });
    }
    return result;
}

Image shadowEvalSheet(const ShadowEvalResult& r, int tileWidth) {
    if (r.views.empty()) throw Error("shadow sheet: no views");
    const int cols = 1 + int(r.lights.size());
    const int tileHeight =
        std::max(1, int(std::lround(double(tileWidth) * r.views[0].height / r.views[0].width)));
    const int label = 22, gap = 4;
    const int W = cols * (tileWidth + gap) + gap;
    const int rowH = label + tileHeight + gap;
    const int H = int(r.views.size()) * rowH + 40 + gap;
    Canvas canvas(W, H, glm::vec3(0.02f));
    const glm::vec3 white(0.9f);
    for (std::size_t k = 0; k < r.views.size(); ++k) {
        const int y0 = int(k) * rowH + gap;
        canvas.text(gap + 2, y0 + 16, fmt::format("view {}", k), white, 14);
        canvas.paste(r.frames[k], gap, y0 + label, tileWidth, tileHeight);
        for (std::size_t c = 0; c < r.lights.size(); ++c) {
            const int x0 = gap + int(c + 1) * (tileWidth + gap);
            const ShadowLightEval& le = r.lights[c];
            canvas.text(x0 + 2, y0 + 16,
                        fmt::format("light {} ({}): {:.2f}% mismatch", le.light, le.type,
                                    100 * le.mismatch()),
                        white, 14);
            canvas.paste(r.maps[k][c], x0, y0 + label, tileWidth, tileHeight);
        }
    }
    const int ly = H - 26;
    const std::pair<glm::vec3, const char*> legend[] = {
        {glm::vec3(0.6f), "lit"},
        {glm::vec3(0.15f), "shadowed"},
        {glm::vec3(1, 0.05f, 0.05f), "leak (mask lit, ray blocked)"},
        {glm::vec3(0.1f, 0.3f, 1), "false shadow (mask dark, ray open)"},
        {glm::vec3(0.25f, 0.22f, 0.05f), "penumbra band"}};
    int x = gap;
    for (const auto& [c, text] : legend) {
        canvas.fillRect(x, ly, 14, 14, c);
        canvas.text(x + 18, ly + 12, text, white, 13);
        x += 26 + int(std::string(text).size()) * 7;
    }
    return std::move(canvas.image());
}

} // namespace chiaro::render
