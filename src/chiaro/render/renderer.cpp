#include "chiaro/render/renderer.h"

#include "chiaro/core/error.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/render/ao_frame.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <map>

namespace chiaro::render {

void RenderOptions::validate() const {
    if (width < 1 || height < 1 || width > 16384 || height > 16384)
        throw UsageError(
            fmt::format("--size must be within 1..16384 per side (got {}x{})", width, height));
    if (op == Operator::ReinhardLocal || op == Operator::WardHistogram)
        throw UsageError(fmt::format("--op {}: a local/histogram operator, CPU only (chiaro "
                                     "tonemap); the renderer has the global curves",
                                     operatorName(op)));
    if (ev100 && !(std::isfinite(*ev100) && std::abs(*ev100) < 40))
        throw UsageError("--ev100 must be a finite value within ±40");
    if (shadowMapSize < 16 || shadowMapSize > 8192)
        throw UsageError("shadow map size out of range");
    if (aoGuardBand < 0 || aoGuardBand > 512)
        throw UsageError("--ao-guard-band must be within 0..512 pixels");
    if (aoGuardBand > 0 && !ssao)
        throw UsageError("--ao-guard-band needs screen-space AO (--ao METHOD)");
    if (ssao) ssao->validate();
}

struct Renderer::Impl {
    RenderOptions options;
    std::vector<std::unique_ptr<GpuMesh>> meshes;
    std::map<std::pair<int, bool>, gpu::Texture2D> textures; // (scene texture, sRGB)
    std::vector<DrawItem> items;
    std::vector<Light> lights;
    glm::vec3 ambient, background;
    std::optional<glm::vec3> groundAmbient;
    glm::vec3 centre;
    float radius;
    int sunLight = -1;
    bool shadowReady = false; // the scene and its sun are fixed: one shadow map serves every frame
    GlobalToneCurve curve;    // resolved once; exposure and Reinhard's white come from the GPU
    GBuffer gbuffer;
    gpu::Texture2D hdr, bloomed, display, ao;
    GBufferPass gbufferPass;
    std::optional<ScreenSpaceAoPass> ssao;
    DeferredLightingPass lighting;
    std::optional<ShadowPass> shadow;
    std::optional<BloomPass> bloom;
    render::LuminancePass luminance;
    render::AdaptationPass adaptation;
    render::ToneMapPass tonemap;
    gpu::GpuTimers timers;

    Impl(const RenderScene& scene, const RenderOptions& o)
        : options(o), gbuffer(o.width + 2 * o.aoGuardBand, o.height + 2 * o.aoGuardBand),
          hdr(o.hdrFormat, o.width, o.height), bloomed(GL_RGBA16F, o.width, o.height),
          display(GL_RGBA8, o.width, o.height), ao(whiteAoTexture()), lighting(o.hdrFormat) {
        if (o.bloom) bloom.emplace(o.width, o.height);
        if (o.ssao) {
            // The bent normals are denoised only where the ambient looks them up: a sky
            // over a different ground, or the ambient specular.
            SsaoParams p = *o.ssao;
            p.blurBentNormals =
                o.ambientSpecular || (scene.groundAmbient && *scene.groundAmbient != scene.ambient);
            ssao.emplace(gbuffer.width(), gbuffer.height(), p);
        }
        tonemap.dither = o.dither;
        for (std::size_t i = 0; i < scene.lights.size(); ++i)
            scene.lights[i].validate(fmt::format("{}: light {}", scene.name, i));
        // Each texture is uploaded once per colour space it is used in (sRGB for base colour
        // and emissive, linear for data), with mip-maps.
        auto upload = [&](int index, bool srgb) -> const gpu::Texture2D* {
            if (index < 0 || std::size_t(index) >= scene.textures.size()) return nullptr;
            auto key = std::make_pair(index, srgb);
            if (auto it = textures.find(key); it != textures.end()) return &it->second;
            const TextureImage& img = scene.textures[std::size_t(index)];
            const int levels =
                1 + int(std::floor(std::log2(double(std::max(img.width, img.height)))));
            gpu::Texture2D t(srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, img.width, img.height, levels);
            glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
            glTextureSubImage2D(t.id(), 0, 0, 0, img.width, img.height, GL_RGBA, GL_UNSIGNED_BYTE,
                                img.rgba.data());
            glGenerateTextureMipmap(t.id());
            glTextureParameteri(t.id(), GL_TEXTURE_WRAP_S, GL_REPEAT);
            glTextureParameteri(t.id(), GL_TEXTURE_WRAP_T, GL_REPEAT);
            return &textures.emplace(key, std::move(t)).first->second;
        };
        for (const auto& obj : scene.objects) {
            if (obj.mesh.triangleCount() == 0) continue;
            meshes.push_back(std::make_unique<GpuMesh>(obj.mesh));
            DrawItem item{meshes.back().get(), obj.material, obj.model};
            const Material& m = obj.material;
            item.textures[kBaseColorSlot] = upload(m.baseColorTexture, true);
            item.textures[kMetallicRoughnessSlot] = upload(m.metallicRoughnessTexture, false);
            item.textures[kNormalSlot] = upload(m.normalTexture, false);
            item.textures[kEmissiveSlot] = upload(m.emissiveTexture, true);
            item.textures[kOcclusionSlot] = upload(m.occlusionTexture, false);
            items.push_back(item);
        }
        if (items.empty()) throw Error(fmt::format("{}: the scene has no meshes", scene.name));
        lights = scene.lights;
        ambient = scene.ambient;
        groundAmbient = scene.groundAmbient;
        background = scene.background;
        const Bounds b = scene.bounds();
        centre = b.centre();
        radius = std::max(b.radius(), 1e-3f);
        for (std::size_t i = 0; i < lights.size(); ++i)
            if (lights[i].type == Light::Type::Directional) {
                sunLight = int(i);
                break;
            }
        if (sunLight >= 0) shadow.emplace(o.shadowMapSize);
        // The curve's scale comes from the GPU exposure (key / adapted luminance), and
        // Reinhard's white from the GPU's high percentile: resolve the rest with fixed values.
        ToneMapSettings ts;
        ts.key = 0.18;
        ts.reinhard.key = 0.18;
        ts.reinhard.white = ReinhardParams::White::Value;
        ts.reinhard.whiteValue = 1e30;
        LuminanceStats unit;
        unit.logAverage = 0.18;
        unit.min = unit.low = unit.max = unit.high = 1;
        curve = *resolveGlobalCurve(o.op, ts, unit);
        curve.scale = 1.0f; // × exposure = key / adapted luminance, on the GPU
    }
};

Renderer::Renderer(const RenderScene& scene, const RenderOptions& options) {
    options.validate();
    m = std::make_unique<Impl>(scene, options);
}

Renderer::~Renderer() = default;

void Renderer::render(const Camera& camera, float dt, bool cut) {
    Impl& r = *m;
    camera.validate();
    if (camera.width != r.options.width || camera.height != r.options.height)
        throw Error("renderer: the camera's size differs from the renderer's");
    const auto [zNear, zFar] = sceneDepthRange(camera, r.centre, r.radius);
    const Camera wide = guardBandCamera(camera, r.options.aoGuardBand);
    const glm::mat4 view = wide.view(), proj = wide.projection(zNear, zFar);
    if (r.shadow && !r.shadowReady) {
        r.timers.begin("shadow");
        r.shadow->run(r.items, r.lights[std::size_t(r.sunLight)].direction, r.centre, r.radius);
        r.timers.end();
        r.shadowReady = true;
    }
    r.timers.begin("gbuffer");
    r.gbufferPass.run(r.gbuffer, r.items, view, proj);
    r.timers.end();
    if (r.ssao) r.ssao->run(r.gbuffer, view, proj, cut, &r.timers);
    r.timers.begin("lighting");
    DeferredLightingPass::Params lp;
    lp.guardBand = r.options.aoGuardBand;
    lp.multiBounce = r.ssao && r.options.ssao->gtao.multiBounce;
    lp.ambient = r.ambient;
    lp.groundAmbient = r.groundAmbient;
    lp.ambientSpecular = r.options.ambientSpecular;
    if (r.ssao && r.options.ssao->method == SsaoMethod::Gtao) {
        lp.bentNormals = &r.ssao->bentNormals();
        lp.bentScale = r.options.ssao->halfResolution ? 2 : 1;
    }
    lp.background = r.background;
    lp.shadow = r.shadow ? &*r.shadow : nullptr;
    lp.shadowLight = r.sunLight;
    r.lighting.run(r.gbuffer, r.ssao ? r.ssao->ao() : r.ao, r.lights, view, proj, r.hdr, lp);
    r.timers.end();
    r.timers.begin("luminance");
    r.luminance.run(r.hdr, r.options.luminanceParams);
    r.timers.end();
    r.timers.begin("adaptation");
    render::AdaptationPass::Params ap = r.options.adaptationParams;
    if (r.options.ev100) { // manual: pin the adapted luminance
        const float L = render::luminanceFromEv100(*r.options.ev100);
        ap.minLuminance = L;
        ap.maxLuminance = L * (1.0f + 1e-6f);
    }
    r.adaptation.run(r.luminance, dt, ap, cut || !r.options.adaptation);
    r.timers.end();
    const gpu::Texture2D* toneInput = &r.hdr;
    if (r.bloom) {
        r.timers.begin("bloom");
        r.bloom->run(r.hdr, r.bloomed, r.options.bloomParams, &r.adaptation.state());
        r.timers.end();
        toneInput = &r.bloomed;
    }
    r.timers.begin("tonemap");
    r.tonemap.runAuto(*toneInput, r.display, r.curve, r.luminance.result(), r.adaptation.state(),
                      r.options.op == Operator::Reinhard);
    r.timers.end();
    r.timers.endFrame();
}

EncodedImage Renderer::readDisplay() const {
    const std::vector<std::uint8_t> rgba = gpu::readRgba8(m->display);
    const int W = m->display.width(), H = m->display.height();
    EncodedImage out;
    out.width = W;
    out.height = H;
    out.channels = 3;
    out.bits = 8;
    out.bytes8 = std::make_unique<std::uint8_t[]>(std::size_t(W) * std::size_t(H) * 3);
    for (int y = 0; y < H; ++y) {
        const std::size_t src = std::size_t(H - 1 - y) * std::size_t(W) * 4;
        for (int x = 0; x < W; ++x)
            for (int c = 0; c < 3; ++c)
                out.bytes8[(std::size_t(y) * std::size_t(W) + std::size_t(x)) * 3 +
                           std::size_t(c)] = rgba[src + std::size_t(x) * 4 + std::size_t(c)];
    }
    return out;
}

Image Renderer::readHdr() const {
    return gpu::readImage(m->hdr, /*flipRows=*/true);
}

Image Renderer::readAo() const {
    const int W = m->options.width, H = m->options.height, g = m->options.aoGuardBand;
    Image out(W, H, 1);
    if (!m->ssao) {
        std::fill(out.data(), out.data() + out.pixelCount(), 1.0f);
        return out;
    }
    return readCroppedRed(m->ssao->ao(), g, W, H);
}

render::AdaptationState Renderer::adaptation() const {
    return m->adaptation.read();
}

render::LuminanceResult Renderer::luminance() const {
    return m->luminance.read();
}

std::vector<std::pair<std::string, double>> Renderer::passTimes() {
    m->timers.finish();
    return m->timers.milliseconds();
}

} // namespace chiaro::render
