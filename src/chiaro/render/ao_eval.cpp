#include "chiaro/render/ao_eval.h"

#include "chiaro/ao/screen_ao.h"
#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/env/environment.h"
#include "chiaro/env/sh9.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/io/canvas.h"
#include "chiaro/render/passes/disk_pixel_ao/disk_pixel_ao_pass.h"
#include "chiaro/scene/camera_path.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>
#include <glm/trigonometric.hpp>

namespace chiaro::render {

void AoMetricsAccumulator::add(const Image& ao, const Image& ref, const Image& depth) {
    const int W = ref.width(), H = ref.height();
    if (ao.width() != W || ao.height() != H || depth.width() != W || depth.height() != H)
        throw Error("AO metrics: images of different sizes");
    auto covered = [&](int x, int y) { return depth.at(x, y) > 0.0f; };
    auto err = [&](int x, int y) { return double(ao.at(x, y)) - double(ref.at(x, y)); };
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            if (!covered(x, y)) continue;
            const double e = err(x, y);
            m_se += e * e;
            m_sum += e;
            ++m_n;
            if (x < m_edge || y < m_edge || x >= W - m_edge || y >= H - m_edge) {
                m_edgeSe += e * e;
                ++m_edgeN;
            }
            // High-pass of the error where the whole 3×3 neighbourhood is geometry: what the
            // reference does not have, i.e. banding and noise (not smooth bias).
            if (x == 0 || y == 0 || x == W - 1 || y == H - 1) continue;
            double mean = 0;
            bool full = true;
            for (int dy = -1; dy <= 1 && full; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    if (!covered(x + dx, y + dy)) {
                        full = false;
                        break;
                    }
                    mean += err(x + dx, y + dy);
                }
            if (!full) continue;
            const double hp = e - mean / 9.0;
            m_hp += hp * hp;
            ++m_hpN;
        }
}

AoMetrics AoMetricsAccumulator::finish() const {
    AoMetrics m;
    m.pixels = m_n;
    m.edgePixels = m_edgeN;
    if (m_n) {
        m.rmse = std::sqrt(m_se / double(m_n));
        m.bias = m_sum / double(m_n);
    }
    if (m_edgeN) m.edgeRmse = std::sqrt(m_edgeSe / double(m_edgeN));
    if (m_n > m_edgeN) m.interiorRmse = std::sqrt((m_se - m_edgeSe) / double(m_n - m_edgeN));
    m.edgeExcess =
        std::sqrt(std::max(0.0, m.edgeRmse * m.edgeRmse - m.interiorRmse * m.interiorRmse));
    if (m_hpN) m.noise = std::sqrt(m_hp / double(m_hpN));
    return m;
}

namespace {
void checkViewCount(int count) {
    if (count < 1 || count > 64)
        throw ParameterError("views", fmt::format("must be within 1..64 (got {})", count));
}
} // namespace

std::vector<Camera> aoEvalViews(const RenderScene& scene, int count, int width, int height,
                                bool inside, std::optional<Bounds> focus) {
    checkViewCount(count);
    std::vector<Camera> views;
    const Bounds b = focus ? *focus : scene.bounds();
    const glm::vec3 c = b.centre(), e = b.hi - b.lo;
    for (int k = 0; k < count; ++k) {
        Camera cam;
        const float t = (float(k) + 0.5f) / float(count);
        const float a = 2.0f * 3.14159265f * t + 0.6f;
        if (!scene.path.empty()) {
            cam = cameraOnPath(scene, t, width, height);
        } else if (k == 0 && scene.camera && !inside) {
            cam = *scene.camera;
        } else if (inside) { // from one side of the interior across to the other, at eye level
            const glm::vec3 dir(std::cos(a), 0.0f, std::sin(a));
            cam.eye = glm::vec3(c.x, b.lo.y + 0.12f * e.y, c.z) + 0.32f * e * dir;
            cam.target = glm::vec3(c.x, b.lo.y + 0.22f * e.y, c.z) - 0.32f * e * dir;
            cam.fovYDegrees = 60;
        } else {
            cam = frameBounds(b, width, height, 45.0f, glm::vec3(std::cos(a), 0.55f, std::sin(a)));
        }
        cam.width = width;
        cam.height = height;
        cam.validate();
        views.push_back(cam);
    }
    return views;
}

namespace {
double sumAoPasses(const std::vector<std::pair<std::string, double>>& times,
                   std::vector<std::pair<std::string, double>>* passes) {
    double total = 0;
    for (const auto& [name, ms] : times)
        if (name.rfind("ao.", 0) == 0) {
            total += ms;
            if (passes) passes->emplace_back(name, ms);
        }
    return total;
}
} // namespace

void AoEvalVariant::validate() const {
    if (guardBand < 0 || guardBand > 512)
        throw ParameterError("guard band",
                             fmt::format("must be within 0..512 (got {})", guardBand));
    params.validate();
}

void AoEvalSettings::validate() const {
    if (width < 1 || height < 1 || width > 16384 || height > 16384)
        throw ParameterError(
            "size", fmt::format("must be within 1..16384 per side (got {}x{})", width, height));
    if (!(std::isfinite(radius) && radius > 0))
        throw ParameterError("radius", fmt::format("must be positive (got {})", radius));
    if (referenceSamples < 1 || referenceSamples > 65536)
        throw ParameterError("reference samples",
                             fmt::format("must be within 1..65536 (got {})", referenceSamples));
    if (edge < 1 || 2 * edge >= std::min(width, height))
        throw ParameterError("edge", "must be at least 1 and less than half the image");
    checkViewCount(views);
    if (timeWidth < 0 || timeHeight < 0 || timeWidth > 16384 || timeHeight > 16384)
        throw ParameterError("time size", "must be within 0..16384 per side");
}

namespace {

/// The truth of the environment's diffuse lighting per view, and what the estimates need.
struct LightingTruth {
    env::Sh9 sh;
    // lux: shadowed by everything (no max distance), and only by what is within R, the
    // occlusion the AO methods model; then world-space unit vectors.
    std::vector<Image> irradiance, localIrradiance, normals, bent;
};

/// View-space vectors (3 channels) of a camera's image to world space, normalised; zero
/// vectors stay zero.
Image worldFromView(const Image& v, const Camera& cam) {
    if (v.empty()) return {};
    const glm::mat3 toWorld = glm::transpose(glm::mat3(cam.view()));
    Image out(v.width(), v.height(), 3);
    for (int y = 0; y < v.height(); ++y)
        for (int x = 0; x < v.width(); ++x) {
            const glm::vec3 d = v.rgb(x, y);
            const float l = glm::length(d);
            out.setRgb(x, y, l > 0 ? toWorld * (d / l) : glm::vec3(0));
        }
    return out;
}

/// Sums of the diffuse-lighting error of one estimate, E = A · SH9(n or bent), over views.
class LightingScore {
  public:
    void add(const LightingTruth& t, std::size_t view, const Image& depth, const Image* ao,
             const Image* bent) {
        const Image& ref = t.irradiance[view];
        const Image& local = t.localIrradiance[view];
        const Image& n = t.normals[view];
        for (int y = 0; y < depth.height(); ++y)
            for (int x = 0; x < depth.width(); ++x) {
                if (!(depth.at(x, y) > 0)) continue;
                glm::vec3 dir = n.rgb(x, y);
                if (bent) {
                    const glm::vec3 b = bent->rgb(x, y);
                    if (glm::dot(b, b) > 0.25f) dir = glm::normalize(b);
                }
                const float a = ao ? ao->at(x, y) : 1.0f;
                const double e = luminance(a * t.sh.irradiance(dir));
                m_full.add(e, luminance(ref.rgb(x, y)));
                m_local.add(e, luminance(local.rgb(x, y)));
            }
    }
    AoEvalLighting finish(std::string name) const {
        AoEvalLighting l;
        l.name = std::move(name);
        l.relativeRmse = m_full.rmse();
        l.bias = m_full.bias();
        l.localRelativeRmse = m_local.rmse();
        l.localBias = m_local.bias();
        return l;
    }

  private:
    struct Sums {
        double se = 0, ref2 = 0, diff = 0, ref = 0;
        void add(double e, double r) {
            se += (e - r) * (e - r);
            ref2 += r * r;
            diff += e - r;
            ref += r;
        }
        double rmse() const { return ref2 > 0 ? std::sqrt(se / ref2) : 0.0; }
        double bias() const { return ref > 0 ? diff / ref : 0.0; }
    };
    Sums m_full, m_local;
};

} // namespace

namespace {

// A disks-pixel variant: the object-space AO of every pixel of each view's G-buffer with
// the reference's max distance; its time is the wall time of one frame at the timing size
// (on a software GL driver the per-pixel step is CPU work, which GPU timers do not see).
AoEvalMethodResult evaluateDisksPixel(const RenderScene& scene, const std::vector<Camera>& views,
                                      const AoEvalResult& result, const std::vector<Image>& depths,
                                      const AoEvalSettings& s, AoFrame& frame,
                                      const LightingTruth* truth,
                                      std::vector<AoEvalLighting>* lighting,
                                      const std::string& name) {
    AoEvalMethodResult mr;
    AoMetricsAccumulator acc(s.edge);
    DiskAoParams params;
    params.maxDistance = s.radius;
    DiskPixelAoPass pass(scene, params, DiskHierarchyParams{});
    LightingScore aoOnly;
    for (std::size_t k = 0; k < views.size(); ++k) {
        frame.renderGBuffer(views[k], 0);
        pass.run(frame.gbuffer(), frame.view(), frame.projection());
        mr.images.push_back(frame.readCropped(pass.ao()));
        acc.add(mr.images.back(), result.references[k], depths[k]);
        if (truth) aoOnly.add(*truth, k, depths[k], &mr.images.back(), nullptr);
    }
    mr.metrics = acc.finish();
    if (truth) lighting->push_back(aoOnly.finish(name + ": AO"));
    if (s.timeWidth > 0 && s.timeHeight > 0) {
        Camera big = views[0];
        big.width = s.timeWidth;
        big.height = s.timeHeight;
        frame.renderGBuffer(big, 0);
        pass.run(frame.gbuffer(), frame.view(), frame.projection()); // warm: compiled, sized
        glFinish();
        const auto start = std::chrono::steady_clock::now();
        pass.run(frame.gbuffer(), frame.view(), frame.projection());
        glFinish();
        mr.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count();
        mr.passMs = {{pass.onCpu() ? "diskPixelAo (CPU)" : "diskPixelAo", mr.ms}};
    }
    return mr;
}

} // namespace

AoEvalResult evaluateAo(const RenderScene& scene, const std::vector<Camera>& views,
                        const std::vector<AoEvalVariant>& variants, const AoEvalSettings& s,
                        ProgressBar* progress) {
    if (variants.empty()) throw UsageError("no AO methods to evaluate");
    s.validate(); // every check before the reference, which takes the longest
    for (const AoEvalVariant& v : variants) v.validate();
    AoEvalResult result;
    result.views = views;
    const Mesh mesh = scene.worldMesh();
    if (mesh.triangleCount() == 0) throw Error(fmt::format("{}: no triangles", scene.name));
    EmbreeDevice device;
    EmbreeScene rt(device, mesh);
    AoParams ap;
    ap.samples = s.referenceSamples;
    ap.maxDistance = s.radius;
    ap.validate();
    std::vector<Image> depths;
    // With an environment: the truth of its diffuse lighting (no max distance: every
    // occluder shadows), the world normals the estimates use, and the SH9 they light with.
    std::optional<LightingTruth> truth;
    std::function<glm::vec3(glm::vec3)> radiance;
    if (s.environment) {
        truth.emplace();
        truth->sh = env::projectSh9(*s.environment);
        radiance = [&](glm::vec3 d) { return env::sampleEquirect(*s.environment, d); };
    }
    for (const Camera& cam : views) {
        ScreenAo gt =
            renderScreenAo(rt, mesh, cam, ap, bool(truth), nullptr, truth ? &radiance : nullptr);
        if (truth) {
            truth->localIrradiance.push_back(std::move(gt.irradiance));
            AoParams open = ap;
            open.maxDistance = std::numeric_limits<float>::infinity();
            ScreenAo lit = renderScreenAo(rt, mesh, cam, open, false, nullptr, &radiance);
            truth->irradiance.push_back(std::move(lit.irradiance));
            truth->normals.push_back(worldFromView(gt.normal, cam));
            truth->bent.push_back(worldFromView(gt.bent, cam));
            result.referenceSeconds += lit.stats.seconds;
            result.referenceRays += lit.stats.rays;
        }
        result.references.push_back(std::move(gt.ao));
        depths.push_back(std::move(gt.depth));
        result.referenceSeconds += gt.stats.seconds;
        result.referenceRays += gt.stats.rays;
        if (progress) progress->add();
    }
    if (truth) {
        // The bounds of what screen-space AO could reach: the ray-traced AO (with the same
        // max distance) along the normal and along its own bent normal.
        LightingScore none, rtAo, rtBent;
        for (std::size_t k = 0; k < views.size(); ++k) {
            none.add(*truth, k, depths[k], nullptr, nullptr);
            rtAo.add(*truth, k, depths[k], &result.references[k], nullptr);
            rtBent.add(*truth, k, depths[k], &result.references[k], &truth->bent[k]);
        }
        result.lighting.push_back(none.finish("no AO"));
        result.lighting.push_back(rtAo.finish("ray-traced AO"));
        result.lighting.push_back(rtBent.finish("ray-traced AO + bent normal"));
    }
    std::size_t covered = 0, open = 0;
    for (std::size_t k = 0; k < views.size(); ++k)
        for (std::size_t i = 0; i < depths[k].pixelCount(); ++i)
            if (depths[k].data()[i] > 0) {
                ++covered;
                open += result.references[k].data()[i] >= 0.99f;
            }
    result.referenceOpenFraction = covered ? double(open) / double(covered) : 0.0;
    if (result.referenceOpenFraction >= 0.95)
        result.warnings.push_back(fmt::format(
            "the reference AO is >= 0.99 at {:.1f}% of the pixels: R = {:.3g} is small for this "
            "scene (are its units millimetres?), so every method scores alike; give a larger "
            "radius",
            100 * result.referenceOpenFraction, s.radius));
    AoFrame frame(scene);
    for (const AoEvalVariant& v : variants) {
        AoEvalMethodResult mr;
        AoMetricsAccumulator acc(s.edge);
        if (v.disksPixel) {
            result.methods.push_back(evaluateDisksPixel(scene, views, result, depths, s, frame,
                                                        truth ? &*truth : nullptr, &result.lighting,
                                                        v.name));
            if (progress) progress->add();
            continue;
        }
        std::optional<ScreenSpaceAoPass> pass;
        SsaoParams params = v.params;
        const bool gtao = params.method == SsaoMethod::Gtao;
        if (truth && gtao) params.blurBentNormals = true; // as the renderer does when lit by them
        LightingScore aoOnly, withBent;
        bool bentMeasured = true;
        for (std::size_t k = 0; k < views.size(); ++k) {
            frame.renderGBuffer(views[k], v.guardBand);
            if (!pass) pass.emplace(frame.gbuffer().width(), frame.gbuffer().height(), params);
            mr.images.push_back(frame.runAo(*pass));
            acc.add(mr.images.back(), result.references[k], depths[k]);
            if (truth) {
                aoOnly.add(*truth, k, depths[k], &mr.images.back(), nullptr);
                const gpu::Texture2D& b = pass->bentNormals();
                if (gtao && b.width() == frame.gbuffer().width() &&
                    b.height() == frame.gbuffer().height()) {
                    const Image bent = worldFromView(
                        readCroppedRgb(b, frame.guardBand(), views[k].width, views[k].height),
                        views[k]);
                    withBent.add(*truth, k, depths[k], &mr.images.back(), &bent);
                } else {
                    bentMeasured = false;
                }
            }
        }
        mr.metrics = acc.finish();
        if (truth) {
            result.lighting.push_back(aoOnly.finish(v.name + ": AO"));
            if (gtao && bentMeasured)
                result.lighting.push_back(withBent.finish(v.name + ": AO + bent normal"));
        }
        if (s.timeWidth > 0 && s.timeHeight > 0) { // GPU time at the timing size, view 0
            Camera big = views[0];
            big.width = s.timeWidth;
            big.height = s.timeHeight;
            frame.renderGBuffer(big, v.guardBand);
            ScreenSpaceAoPass timed(frame.gbuffer().width(), frame.gbuffer().height(), v.params);
            gpu::GpuTimers timers;
            for (int i = 0; i < 3; ++i) { // the first run compiles and warms caches
                timed.run(frame.gbuffer(), frame.view(), frame.projection(), i == 0, &timers);
                timers.endFrame();
            }
            timers.finish();
            mr.ms = sumAoPasses(timers.milliseconds(), &mr.passMs);
        }
        result.methods.push_back(std::move(mr));
        if (progress) progress->add();
    }
    return result;
}

glm::vec3 aoErrorHeat(float e) {
    const float t = std::clamp(e / 0.5f, 0.0f, 1.0f) * 3.0f;
    const glm::vec3 code = t < 1   ? glm::vec3(t, 0, 0)
                           : t < 2 ? glm::vec3(1, t - 1, 0)
                                   : glm::vec3(1, 1, t - 2);
    return {srgbEotf(code.x), srgbEotf(code.y), srgbEotf(code.z)};
}

namespace {

Image toDisplay(const Image& ao) { // AO values shown as codes: display-linear = EOTF(ao)
    Image out(ao.width(), ao.height(), 3);
    for (int y = 0; y < ao.height(); ++y)
        for (int x = 0; x < ao.width(); ++x)
            out.setRgb(x, y, glm::vec3(srgbEotf(std::clamp(ao.at(x, y), 0.0f, 1.0f))));
    return out;
}

Image heatMap(const Image& ao, const Image& ref) {
    Image out(ao.width(), ao.height(), 3);
    for (int y = 0; y < ao.height(); ++y)
        for (int x = 0; x < ao.width(); ++x)
            out.setRgb(x, y, aoErrorHeat(std::abs(ao.at(x, y) - ref.at(x, y))));
    return out;
}
} // namespace

Image aoEvalSheet(const AoEvalResult& r, const std::vector<AoEvalVariant>& variants,
                  int tileWidth) {
    if (r.views.empty()) throw Error("AO sheet: no views");
    const int cols = 1 + int(variants.size());
    const int tileHeight =
        std::max(1, int(std::lround(double(tileWidth) * r.views[0].height / r.views[0].width)));
    const int label = 22, gap = 4;
    const int W = cols * (tileWidth + gap) + gap;
    const int rowH = label + tileHeight + gap;
    const int H = int(r.views.size()) * 2 * rowH + 40 + gap;
    Canvas canvas(W, H, glm::vec3(0.02f));
    const glm::vec3 white(0.9f);
    for (std::size_t k = 0; k < r.views.size(); ++k) {
        const int y0 = int(k) * 2 * rowH + gap;
        for (int c = 0; c < cols; ++c) {
            const int x0 = gap + c * (tileWidth + gap);
            if (c == 0) {
                canvas.text(x0 + 2, y0 + 16, fmt::format("view {}: ray-traced", k), white, 14);
                canvas.paste(toDisplay(r.references[k]), x0, y0 + label, tileWidth, tileHeight);
                canvas.text(x0 + 2, y0 + rowH + 16, "|method - reference|", white, 14);
                continue;
            }
            const auto& m = r.methods[std::size_t(c - 1)];
            canvas.text(
                x0 + 2, y0 + 16,
                fmt::format("{}  RMSE {:.3f}", variants[std::size_t(c - 1)].name, m.metrics.rmse),
                white, 14);
            canvas.paste(toDisplay(m.images[k]), x0, y0 + label, tileWidth, tileHeight);
            canvas.paste(heatMap(m.images[k], r.references[k]), x0, y0 + rowH + label, tileWidth,
                         tileHeight);
        }
    }
    // Legend of the heat map.
    const int ly = H - 30;
    for (int i = 0; i < 200; ++i)
        canvas.fillRect(gap + 160 + i, ly, 1, 14, aoErrorHeat(0.5f * float(i) / 199.0f));
    canvas.text(gap, ly + 12, "|error| 0 .. 0.5:", white, 14);
    return std::move(canvas.image());
}

} // namespace chiaro::render
