#include "chiaro/render/pipeline_views.h"

#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/io/canvas.h"
#include "chiaro/io/hdr_display.h"
#include "chiaro/render/passes/shadow/shadow_maps_pass.h"
#include "chiaro/render/shadow_eval.h"
#include "chiaro/tonemap/contact_sheet.h"
#include "chiaro/tonemap/luminance_stats.h"
#include "chiaro/tonemap/operators.h"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <glm/common.hpp>

namespace chiaro::render {
namespace {

// EV100 of a luminance: L = 2^EV · 12.5 / 100 cd/m².
float ev100Of(float l) {
    return std::log2(std::max(l, 1e-9f) * 100.0f / 12.5f);
}

// A picture with its caption above (and room for a legend below when asked).
Image captioned(const Image& picture, const std::string& title, const std::string& note,
                int legendHeight = 0) {
    const int pad = 8, caption = 44;
    Canvas c(picture.width() + 2 * pad, picture.height() + caption + legendHeight + pad,
             glm::vec3(0.08f));
    c.text(pad, 20, title, glm::vec3(0.92f), 16);
    c.text(pad, 38, note, glm::vec3(0.6f), 13);
    c.paste(picture, pad, caption, picture.width(), picture.height());
    return std::move(c.image());
}

// A reduced-resolution intermediate shown at the frame's size (nearest texel), so that its
// blur reads at its true scale and every caption has the same size.
Image atSize(const Image& img, int width, int height) {
    Image big(width, height, 3);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            big.setRgb(x, y,
                       img.rgb(std::min(img.width() - 1, x * img.width() / width),
                               std::min(img.height() - 1, y * img.height() / height)));
    return big;
}

} // namespace

glm::vec3 evColour(float ev, float lowEv, float highEv) {
    // A camera false-colour scale: dark blue, cyan, green, yellow, orange, red, white.
    const glm::vec3 stops[] = {{0.05f, 0.05f, 0.35f}, {0.0f, 0.45f, 0.9f}, {0.0f, 0.75f, 0.3f},
                               {0.95f, 0.9f, 0.1f},   {1.0f, 0.5f, 0.0f},  {0.9f, 0.05f, 0.05f},
                               {1.0f, 1.0f, 1.0f}};
    if (!std::isfinite(ev)) ev = std::isnan(ev) || ev < 0 ? lowEv : highEv; // NaN: the bottom
    const float t = std::clamp((ev - lowEv) / std::max(highEv - lowEv, 1e-3f), 0.0f, 1.0f) * 6.0f;
    const int i = std::min(int(t), 5);
    return glm::mix(stops[i], stops[i + 1], t - float(i));
}

std::vector<PipelineView> pipelineViews(const Renderer& renderer,
                                        std::span<const AdaptationSample> history) {
    const FrameGraph& graph = renderer.graph();
    const RenderOptions& o = renderer.options();
    const Image hdr = renderer.readHdr();
    const AdaptationState a = renderer.adaptation();
    const LuminanceResult lum = renderer.luminance();
    ToneMapSettings ts = renderer.toneMapSettings();
    ts.frame = glsl::FrameLuminance{a.adaptedLuminance, lum.lowLuminance, lum.highLuminance,
                                    lum.maxLuminance};
    // An HDR intermediate through the frame's tone curve, scaled to `width` pixels wide.
    const auto display = [&](const Image& img) { return toneMap(img, o.op, ts).display; };
    std::vector<PipelineView> views;

    // The scene luminance in false colour, one colour band per stop, with its legend.
    {
        const float lowEv = std::floor(ev100Of(std::max(lum.lowLuminance, 1e-6f))) - 1.0f;
        const float highEv = std::ceil(ev100Of(std::max(lum.maxLuminance, 1e-6f)));
        Image data(hdr.width(), hdr.height(), 1), colours(hdr.width(), hdr.height(), 3);
        for (int y = 0; y < hdr.height(); ++y)
            for (int x = 0; x < hdr.width(); ++x) {
                const float l = luminance(hdr.rgb(x, y));
                data.at(x, y) = l;
                colours.setRgb(x, y, evColour(std::floor(ev100Of(l)), lowEv, highEv));
            }
        const int legend = 44;
        Image pic = captioned(colours, "scene luminance (false colour, EV100)",
                              fmt::format("adapted {:.3g} cd/m² = EV100 {:.1f}; 1 band = 1 stop",
                                          a.adaptedLuminance, a.ev100),
                              legend);
        Canvas c(pic.width(), pic.height(), glm::vec3(0.08f));
        c.paste(pic, 0, 0, pic.width(), pic.height());
        const int x0 = 8, y0 = pic.height() - legend + 4, w = pic.width() - 16;
        const int bands = std::max(1, int(highEv - lowEv));
        for (int b = 0; b < bands; ++b) {
            const int bx = x0 + w * b / bands, bw = w * (b + 1) / bands - w * b / bands;
            c.fillRect(bx, y0, bw, 14, evColour(lowEv + float(b), lowEv, highEv));
            if (bands <= 24 || b % 2 == 0)
                c.text(bx + 2, y0 + 30, fmt::format("{}", int(lowEv) + b), glm::vec3(0.9f), 12);
        }
        views.push_back({"luminance", "scene luminance", std::move(data), std::move(c.image())});
    }
    views.push_back(
        {"hdr", "the HDR frame (lighting, before bloom)", hdr.clone(),
         captioned(display(hdr), "HDR frame, before bloom",
                   fmt::format("{:.3g} .. {:.3g} cd/m²", lum.minLuminance, lum.maxLuminance))});

    // The shadow mask (deferred shadowing): each shadowed light's visibility, white lit.
    if (const ShadowMapsPass* maps = renderer.shadowMaps(); maps && graph.has("shadow.mask")) {
        for (const ShadowPlan::Entry& e : maps->plan().lights) {
            const Image mask = readShadowMask(renderer, e.channel);
            Image img(hdr.width(), hdr.height(), 3);
            for (std::size_t i = 0; i < mask.pixelCount(); ++i)
                for (int c = 0; c < 3; ++c) img.data()[3 * i + std::size_t(c)] = mask.data()[i];
            std::string label =
                fmt::format("shadow mask: light {} ({})", e.light,
                            enumName<Light::Type>(kLightTypeNames,
                                                  renderer.lights()[std::size_t(e.light)].type));
            views.push_back({fmt::format("shadow-mask-{}", e.light), label, img.clone(),
                             captioned(img, label,
                                       fmt::format("{} view(s) of {}² in the atlas; white lit",
                                                   e.viewCount, e.tileSize))});
        }
    }

    // The glare's bright pass and star and ghosts, when the frame has them.
    if (graph.has("glare.bright")) {
        for (const auto& [name, label] :
             {std::pair<const char*, const char*>{"glare.bright", "glare bright pass (1/4 res)"},
              {"glare.star", "star streaks (1/4 res)"},
              {"glare.ghosts", "lens ghosts (1/4 res)"}}) {
            Image img = gpu::readImage(graph.texture(name), false);
            std::string stem = std::string(name).substr(6);
            float brightest = 0;
            for (std::size_t i = 0; i < img.pixelCount() * 3; ++i)
                brightest = std::max(brightest, img.data()[i]);
            views.push_back(
                {"glare-" + stem, label, img.clone(),
                 captioned(display(atSize(img, hdr.width(), hdr.height())), label,
                           brightest > 0 ? "through the frame's tone curve"
                                         : "empty: nothing is above the bright pass's threshold "
                                           "for this adaptation")});
        }
    }
    // The bloom chain's levels (after the up pass: each holds the spread energy of ever wider
    // blurs).
    if (graph.has("bloom.chain")) {
        const gpu::Texture2D& chain = graph.texture("bloom.chain");
        int levels = 1;
        glGetTextureParameteriv(chain.id(), GL_TEXTURE_IMMUTABLE_LEVELS, &levels);
        for (int level = 0; level < levels; ++level) {
            const int w = std::max(1, chain.width() >> level),
                      h = std::max(1, chain.height() >> level);
            const std::vector<float> px = gpu::readFloats(chain, GL_RGBA, 4, level);
            Image img(w, h, 3);
            for (int y = 0; y < h; ++y)
                for (int x = 0; x < w; ++x) {
                    const float* p =
                        px.data() + 4 * (std::size_t(y) * std::size_t(w) + std::size_t(x));
                    img.setRgb(x, y, glm::vec3(p[0], p[1], p[2]));
                }
            const Image big = atSize(img, hdr.width(), hdr.height());
            views.push_back(
                {fmt::format("bloom-level-{}", level),
                 fmt::format("bloom level {} ({} × {})", level, w, h), std::move(img),
                 captioned(display(big), fmt::format("bloom level {} ({} x {})", level, w, h),
                           "the spread bright part, through the tone curve")});
        }
    }

    // The histogram with the tone curve and the exposure markers (chiaro compare's plot).
    {
        const ToneMapResult r = toneMap(hdr, o.op, ts);
        const LuminanceStats stats = computeLuminanceStats(hdr);
        std::vector<SheetEntry> entries{
            {std::string(operatorName(o.op)), &r.display, r.curve, r.curveWorldPerInputUnit, {}}};
        Image plot = makeCurvePlot(entries, stats, std::max(480, hdr.width()), 300);
        views.push_back(
            {"histogram", "histogram and tone curve", plot.clone(),
             captioned(
                 plot, "luminance histogram and the tone curve",
                 fmt::format("log-average {:.3g}, adapted {:.3g}, 1% {:.3g}, 99% {:.3g} cd/m²",
                             lum.logAverage, a.adaptedLuminance, lum.lowLuminance,
                             lum.highLuminance))});
    }

    // The adaptation over time: adapted and target luminance (log scale) per frame.
    {
        const int w = std::max(480, hdr.width()), h = 260, left = 60, bottom = 30;
        Canvas c(w, h, glm::vec3(0.12f));
        float lo = 1e30f, hi = 1e-30f, t1 = 0;
        for (const auto& s : history) {
            lo = std::min({lo, s.adapted, s.target});
            hi = std::max({hi, s.adapted, s.target});
            t1 = std::max(t1, s.seconds);
        }
        if (history.empty()) lo = hi = 1;
        const float l0 = std::floor(std::log10(std::max(lo, 1e-6f))) - 0.5f;
        const float l1 = std::ceil(std::log10(std::max(hi, 1e-6f))) + 0.5f;
        const auto px = [&](float t) { return left + (w - left - 10) * (t1 > 0 ? t / t1 : 0.5f); };
        const auto py = [&](float l) {
            return float(h - bottom) -
                   float(h - bottom - 10) * (std::log10(std::max(l, 1e-6f)) - l0) / (l1 - l0);
        };
        for (float d = std::ceil(l0); d <= l1; d += 1.0f) {
            c.line(float(left), py(std::pow(10.0f, d)), float(w - 10), py(std::pow(10.0f, d)),
                   glm::vec3(0.25f), 1.0f);
            c.text(4, int(py(std::pow(10.0f, d))) + 4, fmt::format("1e{}", int(d)), glm::vec3(0.7f),
                   12);
        }
        for (std::size_t i = 0; i < history.size(); ++i) {
            const auto& s = history[i];
            if (i > 0) {
                const auto& p = history[i - 1];
                c.line(px(p.seconds), py(p.target), px(s.seconds), py(s.target),
                       glm::vec3(0.9f, 0.6f, 0.2f));
                c.line(px(p.seconds), py(p.adapted), px(s.seconds), py(s.adapted),
                       glm::vec3(0.3f, 0.8f, 1.0f), 2.0f);
            }
            c.fillRect(int(px(s.seconds)) - 2, int(py(s.adapted)) - 2, 4, 4,
                       glm::vec3(0.3f, 0.8f, 1.0f));
        }
        c.text(left, h - 8,
               fmt::format("time 0 .. {:.2f} s   blue: adapted   orange: target (cd/m²)", t1),
               glm::vec3(0.8f), 12);
        Image plot = std::move(c.image());
        views.push_back(
            {"adaptation", "adaptation over time", plot.clone(),
             captioned(plot, "eye adaptation over the sequence",
                       fmt::format("{} frame(s); last: adapted {:.3g}, target {:.3g} cd/m²",
                                   history.size(), a.adaptedLuminance, a.targetLuminance))});
    }

    // The display frame.
    {
        const EncodedImage d = renderer.readDisplay();
        const DisplaySignal& signal = o.display;
        Image img(d.width, d.height, 3);
        for (int y = 0; y < d.height; ++y)
            for (int x = 0; x < d.width; ++x) {
                const std::size_t i = 3 * (std::size_t(y) * std::size_t(d.width) + std::size_t(x));
                if (!signal.hdr()) { // sRGB codes back to linear display values
                    const std::uint8_t* p = d.bytes8.get() + i;
                    const auto lin = [](std::uint8_t v) { return srgbEotf(float(v) / 255.0f); };
                    img.setRgb(x, y, glm::vec3(lin(p[0]), lin(p[1]), lin(p[2])));
                    continue;
                }
                // PQ/HLG back to display light over the peak (BT.2020 primaries, shown as
                // they are: a little less saturated than on an HDR display).
                const std::uint16_t* p = d.bytes16.get() + i;
                const glm::vec3 s = glm::vec3(p[0], p[1], p[2]) / 65535.0f;
                const glm::vec3 nits = signal.transfer == Transfer::Pq
                                           ? glm::vec3(pqDecode(s.x), pqDecode(s.y), pqDecode(s.z))
                                           : hlgDecodeDisplay(s, signal.peakNits);
                img.setRgb(x, y, glm::min(nits / signal.peakNits, glm::vec3(1.0f)));
            }
        const std::string what =
            !signal.hdr()
                ? "8-bit sRGB"
                : fmt::format("16-bit {} at {:.0f} cd/m², shown linear",
                              signal.transfer == Transfer::Pq ? "PQ" : "HLG", signal.peakNits);
        views.push_back({"display", "the display frame", img.clone(),
                         captioned(img, "display frame (tone-mapped, " + what + ")",
                                   fmt::format("{}, EV100 {:.1f}", operatorName(o.op), a.ev100))});
    }
    return views;
}

Image pipelineSheet(std::span<const PipelineView> views, const std::string& title, int tileWidth,
                    int columns) {
    if (views.empty()) throw Error("pipeline sheet: no views");
    columns = std::max(1, columns);
    int tileHeight = 0;
    for (const auto& v : views)
        tileHeight = std::max(tileHeight, int(std::lround(double(tileWidth) * v.picture.height() /
                                                          std::max(1, v.picture.width()))));
    const int pad = 10, header = 34;
    const int rows = (int(views.size()) + columns - 1) / columns;
    Canvas c(pad + columns * (tileWidth + pad), header + rows * (tileHeight + pad),
             glm::vec3(0.05f));
    c.text(pad, 24, title, glm::vec3(0.92f), 18);
    for (std::size_t i = 0; i < views.size(); ++i) {
        const int col = int(i) % columns, row = int(i) / columns;
        c.paste(views[i].picture, pad + col * (tileWidth + pad), header + row * (tileHeight + pad),
                tileWidth, tileHeight);
    }
    return std::move(c.image());
}

} // namespace chiaro::render
