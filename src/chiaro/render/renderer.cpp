#include "chiaro/render/renderer.h"

#include "chiaro/core/error.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/render/ao_frame.h"
#include "chiaro/render/gpu_scene.h"
#include "chiaro/render/passes/lighting/lighting_pass.h"
#include "chiaro/render/passes/shadow/shadow_mask_pass.h"
#include "chiaro/render/render_parameters.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

namespace chiaro::render {

void RenderOptions::validate() const {
    if (width < 1 || height < 1 || width > 16384 || height > 16384)
        throw ParameterError(
            "size", fmt::format("must be within 1..16384 per side (got {}x{})", width, height));
    if (!operatorInfo(op).rendered())
        throw ParameterError("operator",
                             fmt::format("{} is a local/histogram operator, CPU only (chiaro "
                                         "tonemap); the renderer has the global curves, "
                                         "reinhard-local and durand02",
                                         operatorName(op)));
    if (ev100 && !(std::isfinite(*ev100) && std::abs(*ev100) < 40))
        throw ParameterError("ev100", "must be a finite value within ±40");
    shadows.validate();
    fog.validate();
    clouds.validate();
    if (aoGuardBand < 0 || aoGuardBand > 512)
        throw ParameterError("guard band", "must be within 0..512 pixels");
    if (aoGuardBand > 0 && !ssao) throw ParameterError("guard band", "needs screen-space AO");
    if (ssao && vertexAo)
        throw ParameterError("AO", "one at a time: screen-space or object-space (vertex) AO");
    if (enumName<HdrStorage>(kHdrStorageNames, hdrStorage) == "?")
        throw ParameterError("HDR format", "must be one of kHdrStorageNames");
    adaptationParams.validate();
    if (bloom) bloomParams.validate();
    if (glare) glare->validate();
    if (ssao) ssao->validate();
    if (vertexAo) vertexAo->validate();
    if (indirect) indirect->validate();
    environmentParams.validate();
}

struct Renderer::Impl {
    RenderOptions options;
    HdrTarget target;
    int renders = 0;       // of the last render()
    bool rendered = false; // a frame has been rendered (the pre-exposure has a source)
    GpuScene scene;
    std::vector<Light> lights;
    FrameGraph graph;
    const ScreenSpaceAoPass* ssao = nullptr;
    EnvironmentPass* environment = nullptr;
    ShadowMapsPass* shadow = nullptr;
    DeferredLightingPass* lighting = nullptr;
    FogPass* fog = nullptr;
    CloudPass* clouds = nullptr;
    VolumePass* volume = nullptr;
    const LuminancePass* luminance = nullptr;
    AdaptationPass* adaptation = nullptr;
    BloomPass* bloom = nullptr;
    ScreenSpaceAoPass* ssaoPass = nullptr;
    VertexAoPass* vertexAo = nullptr;
    DiskPixelAoPass* pixelAo = nullptr;

    Impl(const RenderScene& s, const RenderOptions& o)
        : options(o), target(HdrTarget::make(o.hdrStorage, o.preExposure)), scene(s),
          lights(s.lights) {
        for (std::size_t i = 0; i < lights.size(); ++i)
            lights[i].validate(fmt::format("{}: light {}", s.name, i));
        const FrameSize size{o.width, o.height, o.aoGuardBand};
        // Before any pass allocates (the AO and bloom passes own scratch textures): about 64
        // bytes per padded pixel, which the graph's exact sum (44 for the default passes
        // with GTAO) plus the passes' own targets stay under.
        // The shadow atlas (32-bit depth) and the fog's four RGBA32F volumes count too.
        double extra = 0;
        if (o.shadows.enabled && !lights.empty())
            extra += 4.0 * double(o.shadows.atlasSize) * double(o.shadows.atlasSize);
        if (o.fog.enabled()) {
            const double gx = o.fog.gridX > 0 ? o.fog.gridX : (size.paddedWidth() + 7) / 8;
            const double gy = o.fog.gridY > 0 ? o.fog.gridY : (size.paddedHeight() + 7) / 8;
            extra += 4 * 16.0 * gx * gy * o.fog.gridZ; // medium, 2 histories, integrated
        }
        if (o.clouds.enabled()) // three RGBA32F targets at 1/downsample² of the pixels
            extra += 3 * 16.0 * size.paddedWidth() * size.paddedHeight() /
                     double(o.clouds.downsample * o.clouds.downsample);
        if (s.volume) // its RGBA32F result; its samples' 3-D texture (R32F)
            extra += 16.0 * size.paddedWidth() * size.paddedHeight() +
                     4.0 * double(s.volume->volume.voxelCount());
        checkFrameFits(size, std::max(size.paddedWidth(), o.shadows.atlasSize),
                       std::max(size.paddedHeight(), o.shadows.atlasSize),
                       64.0 * size.paddedWidth() * size.paddedHeight() + extra);

        const bool perPixel = o.vertexAo && o.vertexAo->method == VertexAoMethod::DiskPixel;
        const std::optional<VertexAoParams> aoPerVertex = perPixel ? std::nullopt : o.vertexAo;
        const bool perVertex = aoPerVertex || o.indirect;
        if (perVertex)
            vertexAo = &graph.add(std::make_unique<VertexAoPass>(s, aoPerVertex, o.indirect));
        graph.add(std::make_unique<GBufferPass>(scene.items(), perVertex, s.surfels));
        if (perPixel)
            pixelAo = &graph.add(std::make_unique<DiskPixelAoPass>(
                s, o.vertexAo->disks, o.vertexAo->hierarchy, o.vertexAo->pixelExecution));
        if (o.shadows.enabled && !lights.empty()) {
            auto maps = std::make_unique<ShadowMapsPass>(o.shadows, scene.items(), lights,
                                                         scene.centre(), scene.radius());
            if (!maps->plan().lights.empty()) {
                shadow = &graph.add(std::move(maps));
                graph.add(std::make_unique<ShadowMaskPass>(*shadow));
            }
        }
        if (o.ssao) {
            // The bent normals are denoised only where the ambient looks them up: a sky
            // over a different ground, or the ambient specular.
            SsaoParams p = *o.ssao;
            p.blurBentNormals = o.ambientSpecular || s.environment ||
                                (s.groundAmbient && *s.groundAmbient != s.ambient);
            ssaoPass = &graph.add(
                std::make_unique<ScreenSpaceAoPass>(size.paddedWidth(), size.paddedHeight(), p));
            ssao = ssaoPass;
        }
        if (s.environment) {
            if (!s.environment->radiance)
                throw Error(fmt::format("{}: the environment has no map", s.name));
            environment = &graph.add(
                std::make_unique<EnvironmentPass>(*s.environment->radiance, o.environmentParams));
        }
        if (o.fog.enabled()) {
            // The ambient the fog scatters: the sky's mean radiance (sky and ground halves),
            // or the environment's (read from its SH9 every frame).
            const glm::vec3 ambient = 0.5f * (s.ambient + s.groundAmbient.value_or(s.ambient));
            fog = &graph.add(std::make_unique<FogPass>(o.fog, lights, shadow, environment, ambient,
                                                       scene.centre(), scene.radius()));
        }
        if (o.clouds.enabled())
            // Lit by the sun and the sky: the sky's radiance over the layer (the environment's
            // irradiance from above, read every frame), the ground's below it.
            clouds = &graph.add(std::make_unique<CloudPass>(
                o.clouds, lights, environment, s.ambient, s.groundAmbient.value_or(s.ambient),
                scene.centre(), scene.radius()));
        if (s.volume)
            volume = &graph.add(std::make_unique<VolumePass>(
                *s.volume, lights, 0.5f * (s.ambient + s.groundAmbient.value_or(s.ambient))));
        DeferredLightingPass::Params lp;
        lp.multiBounce = o.ssao && o.ssao->gtao.multiBounce;
        lp.ambient = s.ambient;
        lp.groundAmbient = s.groundAmbient;
        lp.ambientSpecular = o.ambientSpecular;
        lp.background = s.background;
        if (s.environment) {
            lp.environmentRotationDegrees = s.environment->rotationDegrees;
            lp.sunDirection = s.environment->sunDirection;
            lp.sunLuminance = s.environment->sunLuminance;
            lp.sunRadiusDegrees = s.environment->sunRadiusDegrees;
            lp.backgroundRoughness = s.environment->backgroundRoughness;
        }
        DeferredLightingPass::Inputs in;
        in.ao = o.ssao || pixelAo;
        in.bentNormals = (o.ssao && o.ssao->method == SsaoMethod::Gtao) || pixelAo;
        if (in.bentNormals) lp.bentScale = o.ssao && o.ssao->halfResolution ? 2 : 1;
        in.shadows = shadow;
        in.fog = fog;
        in.clouds = clouds;
        in.volume = volume;
        in.environment = environment;
        lighting = &graph.add(std::make_unique<DeferredLightingPass>(target, lights, lp, in));
        luminance = &graph.add(std::make_unique<LuminancePass>(o.luminanceParams, target));
        adaptation =
            &graph.add(std::make_unique<AdaptationPass>(o.adaptationParams, o.ev100, o.adaptation));
        // The lighting runs before these two: it reads the previous frame's results.
        lighting->setPreExposureSources(&adaptation->state(), &luminance->result());
        if (o.bloom)
            // The eye's glare needs levels out to a tenth of the frame and more.
            bloom = &graph.add(std::make_unique<BloomPass>(o.width, o.height, o.bloomParams,
                                                           o.bloomParams.eye ? 12 : 6, target));
        std::string toneInput = o.bloom ? "bloomed" : "hdr";
        if (o.glare) {
            GlarePass::Params g = *o.glare;
            g.key = o.adaptationParams.key;
            graph.add(std::make_unique<GlarePass>(o.width, o.height, g, toneInput, target));
            toneInput = "glared";
        }
        const ToneMapSettings ts = toneSettings(o);
        if (o.op == Operator::ReinhardLocal) // its own passes, exposed as the global Reinhard
            graph
                .add(std::make_unique<ToneMapPass>(ts.reinhardLocal,
                                                   *globalCurve(Operator::Reinhard, ts), o.dither,
                                                   toneInput, target, o.display))
                .blueShift = o.blueShift;
        else if (o.op == Operator::Durand02) // anchored at B_99, moved by the adaptation
            graph
                .add(std::make_unique<ToneMapPass>(ts.durand, *globalCurve(Operator::Linear, ts),
                                                   o.dither, toneInput, target, o.display))
                .blueShift = o.blueShift;
        else
            graph
                .add(std::make_unique<ToneMapPass>(*globalCurve(o.op, ts), o.dither, toneInput,
                                                   target, o.display))
                .blueShift = o.blueShift;
        if (o.keepAllResources) graph.keepAll();
        if (aoPerVertex) { // readAo(): the occlusion in the base colour's alpha, where covered
            graph.keep("gbuffer.baseColor");
            graph.keep("gbuffer.viewDepth");
        }
        graph.compile(size);
    }

    int firstDirectionalLight() const {
        for (std::size_t i = 0; i < lights.size(); ++i)
            if (lights[i].type == Light::Type::Directional) return int(i);
        return -1;
    }

    /// The renderer's curve: `chiaro tonemap`'s defaults for a frame in cd/m². A frame exposed
    /// for itself (--no-adaptation) gets their automatic key too, so that it tone-maps like its
    /// --hdr-out does; a sequence or a manual exposure keeps the adaptation's middle grey (an
    /// automatic key would move with every frame).
    static ToneMapSettings toneSettings(const RenderOptions& o) {
        ToneMapSettings ts;
        ts.wardContrast.nitsPerUnit = ts.ward.nitsPerUnit = 1;
        ts.blueShift = o.blueShift;
        if (o.adaptation || o.ev100)
            ts.key = ts.reinhard.key = ts.reinhardLocal.key = o.adaptationParams.key;
        return ts;
    }
};

Renderer::Renderer(const RenderScene& scene, const RenderOptions& options) {
    options.validate();
    m = std::make_unique<Impl>(scene, options);
}

Renderer::~Renderer() = default;

void Renderer::updateSky(const EnvironmentLight& e, const Light& sunLight) {
    Impl& r = *m;
    if (!r.environment || !e.radiance)
        throw Error("renderer: updateSky needs a scene rendered with an environment");
    const int sun = r.firstDirectionalLight();
    if (sun < 0) throw Error("renderer: updateSky needs a scene with a sun");
    r.environment->update(*e.radiance);
    Light& l = r.lights[std::size_t(sun)];
    l.direction = glm::normalize(sunLight.direction);
    l.intensity = sunLight.intensity;
    l.colour = sunLight.colour;
    l.validate("the sky's sun");
    if (r.shadow) r.shadow->setLights(r.lights);
    r.lighting->setSunDisc(e.sunDirection, e.sunLuminance);
    if (r.vertexAo) r.vertexAo->updateLight(std::size_t(sun), l);
    if (r.volume) r.volume->setSun(l);
}

void Renderer::updateMesh(std::size_t object, const Mesh& mesh) {
    Impl& r = *m;
    // Checked before anything changes (the GPU mesh checks the counts before its upload).
    if (!mesh.hasNormals()) throw Error("renderer: updateMesh needs the pose's normals");
    r.scene.updateMesh(object, mesh);
    if (r.vertexAo) r.vertexAo->updateMesh(object, mesh);
    if (r.pixelAo) r.pixelAo->updateMesh(object, mesh);
    if (r.shadow) r.shadow->invalidate();
}

const VertexAoPass* Renderer::vertexAo() const {
    return m->vertexAo;
}

const DiskPixelAoPass* Renderer::diskPixelAo() const {
    return m->pixelAo;
}

void Renderer::render(const Camera& camera, float dt, bool cut) {
    Impl& r = *m;
    camera.validate();
    if (camera.width != r.options.width || camera.height != r.options.height)
        throw Error("renderer: the camera's size differs from the renderer's");
    const FrameContext frame = frameContext(camera, r.options.aoGuardBand, r.scene, dt, cut);
    r.renders = 1;
    // The first frame has no previous one, whatever the caller says.
    const bool settle = cut || !r.rendered;
    r.rendered = true;
    if (!r.target.preExposed || !settle) {
        r.lighting->setPreExposure(std::nullopt); // the previous frame's exposure, on the GPU
        r.graph.execute(frame);
        return;
    }
    // A cut has no previous frame. A wide-range storage with a manual exposure knows its
    // pre-exposure; otherwise render, read back what the frame gave, and render again with the
    // pre-exposure it asks for until the two agree within half a stop (each try measures the
    // frame better: what a weak format clipped at one pre-exposure fits at the next).
    const bool known = r.options.ev100 && r.target.preExposureTop() == 0;
    float pre =
        known ? r.options.adaptationParams.key / luminanceFromEv100(*r.options.ev100) : 1.0f;
    for (;; ++r.renders) {
        r.lighting->setPreExposure(pre);
        r.graph.execute(frame);
        const AdaptationState a = r.adaptation->read();
        const float next = r.target.nextPreExposure(a.exposure, a.adaptedLuminance,
                                                    r.luminance->read().highLuminance, pre);
        if (known || r.renders == 5 || !(std::isfinite(next) && next > 0) ||
            std::abs(std::log2(next / pre)) <= 0.5f)
            break;
        pre = next;
    }
    r.lighting->setPreExposure(std::nullopt);
}

const HdrTarget& Renderer::hdrTarget() const {
    return m->target;
}

float Renderer::preExposure() const {
    return m->lighting->preExposure();
}

HdrTraffic Renderer::hdrTraffic() const {
    const RenderOptions& o = m->options;
    HdrTraffic t;
    t.readers.push_back({"luminance", 1});
    if (o.bloom) t.readers.push_back({"bloom", 2}); // prefilter, composite
    if (o.glare) t.readers.push_back({"glare", 2}); // bright pass, composite
    if (!o.bloom && !o.glare) t.readers.push_back({"tonemap", 1});
    for (const auto& r : t.readers) t.reads += r.reads;
    const double pixels = double(o.width) * double(o.height);
    t.bytesPerFrame = (1 + t.reads) * pixels * m->target.bitsPerPixel() / 8;
    t.rgba16fBytesPerFrame = (1 + t.reads) * pixels * 8;
    return t;
}

int Renderer::lastRenderCount() const {
    return m->renders;
}

bool Renderer::setTunables(const RenderOptions& next) {
    Impl& r = *m;
    RenderOptions same = next; // next, with the current tunables: the rest must not differ
    RenderOptions current = r.options;
    for (const RenderParameter& p : renderParameters()) {
        float* to = p.field(same);
        float* from = p.field(current);
        if (to && from) *to = *from;
    }
    same.ev100 = current.ev100;
    if (!(same == current)) return false;
    // The tone curve is built with its key (and, for a still exposed for itself, Reinhard's
    // automatic key instead): what changes it needs a new curve, so a new renderer.
    if (next.adaptationParams.key != current.adaptationParams.key ||
        next.ev100.has_value() != current.ev100.has_value())
        return false;
    next.validate();
    r.options = next;
    r.adaptation->setParams(next.adaptationParams, next.ev100);
    if (r.bloom) r.bloom->setParams(next.bloomParams);
    if (r.ssaoPass) {
        SsaoParams p = r.ssaoPass->params(); // keeps the renderer's blurBentNormals
        p.radius = next.ssao->radius;
        p.gtao.falloff = next.ssao->gtao.falloff;
        p.gtao.thickness = next.ssao->gtao.thickness;
        r.ssaoPass->setParams(p);
    }
    return true;
}

const RenderOptions& Renderer::options() const {
    return m->options;
}

EncodedImage Renderer::readDisplay() const {
    const gpu::Texture2D& display = m->graph.texture("display");
    if (display.format() == GL_RGBA16) {
        const std::vector<std::uint16_t> rgba = gpu::readRgba16(display);
        return rgbFromGlRgba16(rgba.data(), display.width(), display.height());
    }
    const std::vector<std::uint8_t> rgba = gpu::readRgba8(display);
    return rgbFromGlRgba8(rgba.data(), display.width(), display.height());
}

Image Renderer::readHdr() const {
    return m->lighting->read(m->graph.texture("hdr"));
}

Image Renderer::readAo() const {
    const int W = m->options.width, H = m->options.height, g = m->options.aoGuardBand;
    if (m->vertexAo && m->vertexAo->params()) { // the G-buffer's occlusion; 1 where empty
        Image ao = readCroppedAlpha(m->graph.texture("gbuffer.baseColor"), g, W, H);
        const Image depth = readCroppedRed(m->graph.texture("gbuffer.viewDepth"), g, W, H);
        for (std::size_t i = 0; i < ao.pixelCount(); ++i)
            if (depth.data()[i] <= 0.0f) ao.data()[i] = 1.0f;
        return ao;
    }
    if (m->pixelAo) return readCroppedRed(m->pixelAo->ao(), g, W, H);
    Image out(W, H, 1);
    if (!m->ssao) {
        std::fill(out.data(), out.data() + out.pixelCount(), 1.0f);
        return out;
    }
    return readCroppedRed(m->ssao->ao(), g, W, H);
}

AdaptationState Renderer::adaptation() const {
    return m->adaptation->read();
}

LuminanceResult Renderer::luminance() const {
    return m->luminance->read();
}

std::vector<std::uint32_t> Renderer::luminanceHistogram() const {
    return m->luminance->histogram();
}

std::vector<gpu::GpuTimers::Entry> Renderer::passTimes() {
    return m->graph.passTimes();
}

ToneMapSettings Renderer::toneMapSettings() const {
    return Impl::toneSettings(m->options);
}

const std::vector<std::string>& Renderer::shadowWarnings() const {
    static const std::vector<std::string> none;
    return m->shadow ? m->shadow->plan().warnings : none;
}

std::span<const Light> Renderer::lights() const {
    return m->lights;
}

const ShadowMapsPass* Renderer::shadowMaps() const {
    return m->shadow;
}

const VolumePass* Renderer::volume() const {
    return m->volume;
}

const CloudPass* Renderer::clouds() const {
    return m->clouds;
}

const FrameGraph& Renderer::graph() const {
    return m->graph;
}

} // namespace chiaro::render
