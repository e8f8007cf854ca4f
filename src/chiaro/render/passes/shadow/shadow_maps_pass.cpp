#include "chiaro/render/passes/shadow/shadow_maps_pass.h"

#include "chiaro/core/error.h"

#include <algorithm>
#include <cmath>
#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

namespace chiaro::render {

namespace {
// A perspective tile's filter border: the widest kernel (PCF's radius; PCSS's search and
// filter reach 16 texels), plus the bilinear tap.
int filterBorder(const ShadowSettings& s) {
    return (s.filter == ShadowFilter::Pcss ? 16 : int(std::ceil(s.pcfRadius))) + 2;
}
} // namespace

ShadowMapsPass::ShadowMapsPass(const ShadowSettings& settings, std::span<const DrawItem> items,
                               std::span<const Light> lights, glm::vec3 sceneCentre,
                               float sceneRadius)
    : m_settings((settings.validate(), settings)), m_items(items), m_lights(lights),
      m_sceneCentre(sceneCentre), m_sceneRadius(sceneRadius), m_plan(planShadows(lights, settings)),
      m_atlas(GL_DEPTH_COMPONENT32F, settings.atlasSize, settings.atlasSize),
      m_program(gpu::Program::graphics(gpu::loadShader("passes/shadow/shadow.vert"),
                                       gpu::loadShader("passes/shadow/empty.frag"))),
      m_viewsBuffer(std::max<std::size_t>(m_plan.views.size(), 1) * sizeof(glsl::ShadowViewGpu)),
      m_lightsBuffer(std::max<std::size_t>(m_plan.lights.size(), 1) * sizeof(glsl::ShadowLightGpu)),
      m_viewsGpu(m_plan.views.size()), m_lightsGpu(m_plan.lights.size()) {
    glTextureParameteri(m_atlas.id(), GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
    glTextureParameteri(m_atlas.id(), GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
    glTextureParameteri(m_atlas.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(m_atlas.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(m_atlas.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(m_atlas.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glNamedFramebufferTexture(m_fbo.id(), GL_DEPTH_ATTACHMENT, m_atlas.id(), 0);
    glNamedFramebufferDrawBuffer(m_fbo.id(), GL_NONE);
    if (glCheckNamedFramebufferStatus(m_fbo.id(), GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        throw Error("shadow atlas: framebuffer incomplete");
    // Cleared once: a tile never rendered (no frame yet) reads as unshadowed.
    const float one = 1.0f;
    glClearNamedFramebufferfv(m_fbo.id(), GL_DEPTH, 0, &one);
}

void ShadowMapsPass::setLights(std::span<const Light> lights) {
    if (lights.size() != m_lights.size()) throw Error("shadow maps: the light count changed");
    for (std::size_t i = 0; i < lights.size(); ++i)
        if (lights[i].type != m_lights[i].type) throw Error("shadow maps: a light's type changed");
    m_lights = lights;
    invalidate();
}

void ShadowMapsPass::declare(PassBuilder& b) {
    b.publishTexture("shadow.atlas", m_atlas);
    b.publishBuffer("shadow.views", m_viewsBuffer);
    b.publishBuffer("shadow.lights", m_lightsBuffer);
}

void ShadowMapsPass::execute(const PassContext& ctx) {
    run(ctx.frame());
}

void ShadowMapsPass::fitViews(const FrameContext& frame, bool cascades, bool others) {
    const float A = float(m_settings.atlasSize);
    const int border = filterBorder(m_settings);
    for (std::size_t k = 0; k < m_plan.lights.size(); ++k) {
        const ShadowPlan::Entry e = m_plan.lights[k];
        const Light& l = m_lights[std::size_t(e.light)];
        const bool cascaded = l.type == Light::Type::Directional && k == 0 &&
                              m_plan.lights[0].viewCount == m_settings.cascades;
        if (cascaded ? !cascades : !others) continue;
        glsl::ShadowLightGpu& g = m_lightsGpu[k];
        // A spot too wide for one perspective view (ShadowPlan: six faces) is looked up as a
        // point light's cube; its cone still limits what it reaches.
        const bool cube = e.viewCount == 6;
        const int type = l.type == Light::Type::Point || cube ? 0
                         : l.type == Light::Type::Spot        ? 1
                                                              : 2;
        g.views = glm::ivec4(e.firstView, e.viewCount, type, 0);
        g.cascadeEnd = glm::vec4(3.4e38f);
        g.spot = glm::vec4(0, 0, 0, -2);
        std::vector<ShadowView> views;
        if (l.type == Light::Type::Directional) {
            g.position = glm::vec4(glm::normalize(l.direction),
                                   std::tan(glm::radians(m_settings.sunAngularRadiusDegrees)));
            if (cascaded) {
                // The camera's depth range within the scene, split; each cascade also holds
                // the previous one's blend band, which fades into it. The output camera's,
                // not the guard band's wider one: the band's pixels are never lit, and a
                // guard band must not move the shadows.
                // The range is quantised, in steps of R/16, and the near plane follows the far
                // one rather than the frame's: so the splits, the spheres and the texel size
                // stay fixed while the camera moves within a step, and the snapped edges with
                // them (a range that followed the eye smoothly would change the texel size
                // every frame, and every edge would crawl).
                const Camera& cam = frame.camera;
                const float step = m_sceneRadius / 16;
                float far =
                    std::ceil((glm::length(cam.eye - m_sceneCentre) + m_sceneRadius) / step) * step;
                if (m_settings.maxDistance > 0) far = std::min(far, m_settings.maxDistance);
                const float near = far * 1e-3f;
                const std::vector<float> z =
                    cascadeSplits(near, far, e.viewCount, m_settings.splitLambda);
                for (int c = 0; c < e.viewCount; ++c) {
                    const float begin =
                        c == 0
                            ? z[0]
                            : z[std::size_t(c)] - m_settings.cascadeBlend *
                                                      (z[std::size_t(c)] - z[std::size_t(c) - 1]);
                    const auto [centre, radius] =
                        frustumSliceSphere(cam, begin, z[std::size_t(c) + 1]);
                    views.push_back(cascadeView(l.direction, centre, radius, e.tileSize,
                                                m_sceneCentre, m_sceneRadius));
                    g.cascadeEnd[c] = z[std::size_t(c) + 1];
                    m_plan.lights[k].cascadeEnd[std::size_t(c)] = z[std::size_t(c) + 1];
                }
            } else {
                views.push_back(cascadeView(l.direction, m_sceneCentre, m_sceneRadius, e.tileSize,
                                            m_sceneCentre, m_sceneRadius));
            }
        } else {
            g.position = glm::vec4(l.position, m_settings.lightRadius);
            g.cascadeEnd.x = l.range;
            if (l.type == Light::Type::Spot)
                g.spot = glm::vec4(glm::normalize(l.direction),
                                   std::cos(glm::radians(l.outerConeDegrees)));
            if (l.type == Light::Type::Spot && !cube)
                views.push_back(spotView(l, e.tileSize, border, m_sceneCentre, m_sceneRadius));
            else
                for (const ShadowView& v :
                     pointViews(l, e.tileSize, border, m_sceneCentre, m_sceneRadius))
                    views.push_back(v);
        }
        for (int i = 0; i < e.viewCount; ++i) {
            ShadowView& slot = m_plan.views[std::size_t(e.firstView + i)];
            const ShadowView& v = views[std::size_t(i)];
            slot.worldToClip = v.worldToClip;
            slot.perspective = v.perspective;
            slot.texelWorld = v.texelWorld;
            slot.zNear = v.zNear;
            slot.zFar = v.zFar;
            glsl::ShadowViewGpu& gv = m_viewsGpu[std::size_t(e.firstView + i)];
            gv.worldToClip = slot.worldToClip;
            gv.rect = glm::vec4(float(slot.x) / A, float(slot.y) / A, float(slot.size) / A,
                                float(slot.size) / A);
            gv.texel =
                glm::vec4(slot.texelWorld, slot.perspective ? 1.0f : 0.0f, slot.zNear, slot.zFar);
            renderView(slot);
        }
    }
}

void ShadowMapsPass::renderView(const ShadowView& v) {
    glViewport(v.x, v.y, v.size, v.size);
    glScissor(v.x, v.y, v.size, v.size);
    const float one = 1.0f;
    glClearNamedFramebufferfv(m_fbo.id(), GL_DEPTH, 0, &one);
    m_program.set("uLightViewProjection", v.worldToClip);
    for (const DrawItem& item : m_items) {
        if (!item.mesh) continue;
        m_program.set("uModel", item.model);
        item.mesh->draw();
    }
    ++m_lastRendered;
}

void ShadowMapsPass::run(const FrameContext& frame) {
    m_lastRendered = 0;
    if (m_plan.lights.empty()) return;
    const glm::mat4 key = frame.projection * frame.view;
    const bool cascades = key != m_cascadeKey;
    const bool others = !m_staticReady;
    if (!cascades && !others) return;
    glBindFramebuffer(GL_FRAMEBUFFER, m_fbo.id());
    glEnable(GL_SCISSOR_TEST);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDepthMask(GL_TRUE);
    glDisable(GL_CULL_FACE);
    // Slope-scaled raster offset: the depth a texel holds is its centre's, and a surface the
    // light grazes changes depth by several texels' worth across one texel; the offset of
    // (slope · 2 + 2 ulp) covers that quantisation. The filter's footprint is the mask's
    // receiver-plane bias (shadow_mask.comp).
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(2.0f, 2.0f);
    glUseProgram(m_program.id());
    fitViews(frame, cascades, others);
    glDisable(GL_POLYGON_OFFSET_FILL);
    glDisable(GL_SCISSOR_TEST);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    if (!m_viewsGpu.empty())
        m_viewsBuffer.upload(m_viewsGpu.data(), m_viewsGpu.size() * sizeof(glsl::ShadowViewGpu));
    if (!m_lightsGpu.empty())
        m_lightsBuffer.upload(m_lightsGpu.data(),
                              m_lightsGpu.size() * sizeof(glsl::ShadowLightGpu));
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_SHADER_STORAGE_BARRIER_BIT);
    m_cascadeKey = key;
    m_staticReady = true;
}

} // namespace chiaro::render
