#include "chiaro/render/vertex_ao_eval.h"

#include "chiaro/ao/embree.h"
#include "chiaro/ao/prt.h"
#include "chiaro/ao/raytraced.h"
#include "chiaro/core/color.h"
#include "chiaro/core/error.h"
#include "chiaro/io/canvas.h"
#include "chiaro/render/ao_eval.h"
#include "chiaro/render/disk_ao_pass.h"
#include "chiaro/render/hemicube_ao.h"
#include "chiaro/render/prt_render.h"
#include "chiaro/scene/procedural.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fmt/format.h>

namespace chiaro::render {

namespace {
constexpr float kY0 = 0.282095f, kPi = 3.14159265f;
constexpr std::size_t kMaxBruteForce = 200000; // O(n²): 114 s at 88k vertices on 2 cores

bool isDiskMethod(const std::string& name) {
    return name == "disks" || name == "disks-hier" || name == "disks-gpu" ||
           name == "disks-gpu-hier" || name == "disks-tri";
}

/// The disk AO of `mesh` by one of the disk methods.
std::vector<float> diskMethodAo(const std::string& name, const Mesh& mesh,
                                const VertexAoEvalParams& params) {
    if (name == "disks-tri") return diskAoTriangles(mesh, params.disks, params.hierarchy);
    const DiskElements e = diskElements(mesh);
    if (name == "disks") return diskAoBruteForce(e, params.disks);
    if (name == "disks-gpu") return DiskAoPass().run(e, params.disks);
    const DiskTree tree = buildDiskTree(e);
    if (name == "disks-hier") return diskAoHierarchy(e, tree, params.disks, params.hierarchy);
    return DiskAoPass().runTree(e, tree, params.disks, params.hierarchy); // disks-gpu-hier
}
} // namespace

const std::vector<std::string>& vertexAoMethodNames() {
    static const std::vector<std::string> names = {"raytraced", "disks",           "disks-hier",
                                                   "disks-tri", "disks-gpu",       "disks-gpu-hier",
                                                   "hemicube",  "hemicube-jitter", "prt"};
    return names;
}

void VertexAoEvalParams::validate() const {
    const auto& known = vertexAoMethodNames();
    if (methods.empty()) throw UsageError("ao eval --vertex: no methods");
    for (const auto& m : methods)
        if (std::find(known.begin(), known.end(), m) == known.end())
            throw UsageError(fmt::format("unknown vertex AO method '{}' (known: {})", m,
                                         fmt::join(known, ", ")));
    if (samples < 1 || samples > 65536)
        throw ParameterError("samples", fmt::format("must be within 1..65536 (got {})", samples));
    if (referenceSamples < 1 || referenceSamples > 65536)
        throw ParameterError("reference samples",
                             fmt::format("must be within 1..65536 (got {})", referenceSamples));
    disks.validate();
    hierarchy.validate();
    hemicube.validate();
}

VertexAoEvaluation evaluateVertexAo(const Mesh& mesh, const VertexAoEvalParams& params,
                                    ProgressBar* progress) {
    using Clock = std::chrono::steady_clock;
    params.validate();
    if (!mesh.hasNormals()) throw Error("ao eval --vertex needs vertex normals");
    const bool bruteForce =
        std::find(params.methods.begin(), params.methods.end(), "disks") != params.methods.end() ||
        std::find(params.methods.begin(), params.methods.end(), "disks-gpu") !=
            params.methods.end();
    if (bruteForce && mesh.vertexCount() > kMaxBruteForce)
        throw UsageError(fmt::format("ao eval --vertex: {} vertices is more than the brute-force "
                                     "disks take ({}; O(n^2): hours); leave 'disks' and "
                                     "'disks-gpu' out of --methods",
                                     mesh.vertexCount(), kMaxBruteForce));
    std::vector<std::uint8_t> used(mesh.vertexCount(), 0);
    for (const auto& t : mesh.triangles) used[t.x] = used[t.y] = used[t.z] = 1;
    VertexAoEvaluation out;
    out.vertices = std::size_t(std::count(used.begin(), used.end(), std::uint8_t(1)));
    if (progress) progress->setTotal(1 + params.methods.size());

    EmbreeDevice device;
    const EmbreeScene scene(device, mesh);
    AoParams oracle;
    oracle.samples = params.referenceSamples;
    // Its own scrambles: with seed 0 the methods' 64 rays would be the oracle's first 64,
    // and their error would read low (correlated with the reference).
    oracle.seed = 0x5eed0ac1u;
    auto t0 = Clock::now();
    out.reference = bakeVertexAo(scene, mesh, oracle, false).ao;
    out.referenceSeconds = std::chrono::duration<double>(Clock::now() - t0).count();
    if (progress) progress->add();

    for (const std::string& name : params.methods) {
        VertexAoMethodResult r;
        r.name = name;
        t0 = Clock::now();
        if (name == "raytraced") {
            AoParams p;
            p.samples = params.samples;
            r.ao = bakeVertexAo(scene, mesh, p, false).ao;
        } else if (isDiskMethod(name)) {
            r.ao = diskMethodAo(name, mesh, params);
        } else if (name == "hemicube" || name == "hemicube-jitter") {
            HemicubeParams hp = params.hemicube;
            hp.jitter = name == "hemicube-jitter";
            r.ao = bakeHemicubeAo(mesh, hp).ao;
        } else { // prt: band 0 of the shadowed transfer, T0 = pi AO Y0
            PrtParams p;
            p.samples = params.samples;
            const PrtBake bake = bakePrt(scene, mesh, p);
            r.ao.resize(mesh.vertexCount());
            for (std::size_t v = 0; v < r.ao.size(); ++v)
                r.ao[v] = used[v] ? bake.transfer[v * 9] / (kPi * kY0) : 1.0f;
        }
        r.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
        double se = 0, bias = 0, worst = 0;
        for (std::size_t v = 0; v < mesh.vertexCount(); ++v) {
            if (!used[v]) continue;
            const double d = double(r.ao[v]) - double(out.reference[v]);
            se += d * d;
            bias += d;
            worst = std::max(worst, std::abs(d));
        }
        const double n = double(std::max<std::size_t>(out.vertices, 1));
        r.rmse = std::sqrt(se / n);
        r.bias = bias / n;
        r.maxError = worst;
        out.methods.push_back(std::move(r));
        if (progress) progress->add();
    }
    return out;
}

Image drawVertexValues(const Mesh& mesh, std::span<const float> values, const Camera& camera) {
    if (values.size() != mesh.vertexCount()) throw Error("drawVertexValues: one value per vertex");
    // Band 0 only, T0 = value, L0 = 1, albedo pi: the pass's radiance is the value itself.
    std::vector<float> transfer(mesh.vertexCount() * 9, 0.0f);
    for (std::size_t v = 0; v < mesh.vertexCount(); ++v) transfer[v * 9] = values[v];
    std::vector<glm::vec3> light(9, glm::vec3(0.0f));
    light[0] = glm::vec3(1.0f);
    return PrtRenderer(mesh, transfer, 3).render(camera, light, glm::vec3(kPi), 2);
}

Image vertexAoPicture(const Image& drawn, glm::vec3 background) {
    Image rgb(drawn.width(), drawn.height(), 3);
    for (int y = 0; y < drawn.height(); ++y)
        for (int x = 0; x < drawn.width(); ++x) {
            const float* p = drawn.row(y) + 4 * x;
            const float a = p[3];
            const float ao = a > 0 ? std::clamp(p[0] / a, 0.0f, 1.0f) : 0.0f;
            rgb.setRgb(x, y, a * glm::vec3(srgbEotf(ao)) + (1 - a) * background);
        }
    return rgb;
}

Image vertexAoSheet(const Mesh& mesh, const VertexAoEvaluation& e, const Camera& camera) {
    const glm::vec3 background(0.02f), white(0.9f);
    auto draw = [&](const std::vector<float>& values) {
        return drawVertexValues(mesh, values, camera);
    };
    const Image reference = draw(e.reference);
    const int w = camera.width, h = camera.height, label = 22, gap = 4;
    const int cols = 1 + int(e.methods.size());
    Canvas canvas(cols * (w + gap) + gap, 2 * (label + h + gap) + 36, background);
    auto tile = [&](const Image& rgba, const Image* against, int x0, int y0) {
        Image rgb(w, h, 3);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const float* p = rgba.row(y) + 4 * x;
                const float a = p[3];
                glm::vec3 c = background;
                if (a > 0) {
                    const float ao = std::clamp(p[0] / a, 0.0f, 1.0f);
                    c = against ? aoErrorHeat(std::abs(
                                      ao - std::clamp(against->row(y)[4 * x] / std::max(a, 1e-6f),
                                                      0.0f, 1.0f)))
                                : glm::vec3(srgbEotf(ao));
                    c = a * c + (1 - a) * background;
                }
                rgb.setRgb(x, y, c);
            }
        canvas.paste(rgb, x0, y0, w, h);
    };
    canvas.text(gap, label - 6, fmt::format("ray-traced oracle"), white, 14);
    tile(reference, nullptr, gap, label);
    for (std::size_t k = 0; k < e.methods.size(); ++k) {
        const int x0 = gap + int(k + 1) * (w + gap);
        const auto& m = e.methods[k];
        canvas.text(x0, label - 6, fmt::format("{}  RMSE {:.3f}", m.name, m.rmse), white, 14);
        const Image img = draw(m.ao);
        tile(img, nullptr, x0, label);
        tile(img, &reference, x0, 2 * label + h + gap);
    }
    const int ly = canvas.image().height() - 26;
    for (int i = 0; i < 200; ++i)
        canvas.fillRect(gap + 160 + i, ly, 1, 14, aoErrorHeat(0.5f * float(i) / 199.0f));
    canvas.text(gap, ly + 12, "|error| 0 .. 0.5:", white, 14);
    return std::move(canvas.image());
}

namespace {
/// One method's AO of `mesh`, timed (the oracle is not needed here).
double timeMethod(const std::string& name, const Mesh& mesh, const VertexAoEvalParams& params) {
    const auto t0 = std::chrono::steady_clock::now();
    if (isDiskMethod(name)) {
        diskMethodAo(name, mesh, params);
    } else if (name == "hemicube" || name == "hemicube-jitter") {
        HemicubeParams hp = params.hemicube;
        hp.jitter = name == "hemicube-jitter";
        bakeHemicubeAo(mesh, hp);
    } else {
        EmbreeDevice device;
        const EmbreeScene scene(device, mesh);
        if (name == "raytraced") {
            AoParams p;
            p.samples = params.samples;
            bakeVertexAo(scene, mesh, p, false);
        } else {
            PrtParams p;
            p.samples = params.samples;
            bakePrt(scene, mesh, p);
        }
    }
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
} // namespace

std::vector<ScalingSeries> measureScaling(const std::vector<std::string>& methods,
                                          const std::vector<int>& segments,
                                          const VertexAoEvalParams& params, double budgetSeconds,
                                          ProgressBar* progress) {
    VertexAoEvalParams check = params;
    check.methods = methods;
    check.validate();
    if (progress) progress->setTotal(methods.size() * segments.size());
    std::vector<ScalingSeries> out;
    for (const std::string& m : methods) out.push_back({m, {}});
    for (int seg : segments) {
        const Mesh torus = makeTorus({0, 0, 0}, 2.0f, 0.7f, seg);
        for (std::size_t k = 0; k < methods.size(); ++k) {
            ScalingSeries& s = out[k];
            const bool over = !s.points.empty() && s.points.back().seconds > budgetSeconds;
            if (!over)
                s.points.push_back({torus.vertexCount(), timeMethod(methods[k], torus, params)});
            if (progress) progress->add();
        }
    }
    return out;
}

Image scalingPlot(const std::vector<ScalingSeries>& series, int width, int height) {
    const glm::vec3 background(0.03f), ink(0.85f), grid(0.12f);
    const glm::vec3 colours[] = {{0.95f, 0.35f, 0.2f}, {0.3f, 0.75f, 0.3f}, {0.3f, 0.5f, 0.95f},
                                 {0.9f, 0.8f, 0.2f},   {0.8f, 0.4f, 0.9f},  {0.4f, 0.85f, 0.9f}};
    Canvas c(width, height, background);
    const int left = 80, right = width - 170, top = 30, bottom = height - 50;
    double xlo = 1e30, xhi = 0, ylo = 1e30, yhi = 0;
    for (const auto& s : series)
        for (const auto& p : s.points) {
            xlo = std::min(xlo, std::log10(double(p.vertices)));
            xhi = std::max(xhi, std::log10(double(p.vertices)));
            const double y = std::log10(std::max(p.seconds, 1e-6));
            ylo = std::min(ylo, y);
            yhi = std::max(yhi, y);
        }
    if (!(xhi > xlo)) xhi = xlo + 1;
    if (!(yhi > ylo)) yhi = ylo + 1;
    xlo = std::floor(xlo), xhi = std::ceil(xhi), ylo = std::floor(ylo), yhi = std::ceil(yhi);
    auto X = [&](double v) { return float(left + (v - xlo) / (xhi - xlo) * (right - left)); };
    auto Y = [&](double v) { return float(bottom - (v - ylo) / (yhi - ylo) * (bottom - top)); };
    for (double d = xlo; d <= xhi + 1e-9; d += 1) {
        c.line(X(d), float(top), X(d), float(bottom), grid, 1.0f);
        c.text(int(X(d)) - 14, bottom + 20, fmt::format("1e{}", int(d)), ink, 13);
    }
    for (double d = ylo; d <= yhi + 1e-9; d += 1) {
        c.line(float(left), Y(d), float(right), Y(d), grid, 1.0f);
        c.text(8, int(Y(d)) + 5,
               d >= 0 ? fmt::format("{:g} s", std::pow(10.0, d))
                      : fmt::format("{:g} ms", 1e3 * std::pow(10.0, d)),
               ink, 13);
    }
    c.text(left + (right - left) / 2 - 40, height - 8, "vertices", ink, 14);
    c.text(left, top - 10, "time per evaluation (log-log; dashed: slopes 1 and 2)", ink, 14);
    // Guides of slope 1 and 2 through the first point of the first series.
    if (!series.empty() && !series[0].points.empty()) {
        const double x0 = std::log10(double(series[0].points[0].vertices)),
                     y0 = std::log10(std::max(series[0].points[0].seconds, 1e-6));
        for (int slope : {1, 2}) {
            const double x1 = std::min(xhi, x0 + (yhi - y0) / slope);
            for (double t = 0; t < 1; t += 0.08) {
                const double a = x0 + (x1 - x0) * t, b = x0 + (x1 - x0) * std::min(1.0, t + 0.04);
                c.line(X(a), Y(y0 + slope * (a - x0)), X(b), Y(y0 + slope * (b - x0)), ink * 0.5f,
                       1.0f);
            }
        }
    }
    for (std::size_t k = 0; k < series.size(); ++k) {
        const glm::vec3 col = colours[k % 6];
        const auto& pts = series[k].points;
        for (std::size_t i = 0; i < pts.size(); ++i) {
            const float x = X(std::log10(double(pts[i].vertices))),
                        y = Y(std::log10(std::max(pts[i].seconds, 1e-6)));
            c.fillRect(int(x) - 3, int(y) - 3, 7, 7, col);
            if (i + 1 < pts.size())
                c.line(x, y, X(std::log10(double(pts[i + 1].vertices))),
                       Y(std::log10(std::max(pts[i + 1].seconds, 1e-6))), col, 2.0f);
        }
        c.fillRect(right + 16, top + 10 + 24 * int(k), 14, 14, col);
        c.text(right + 38, top + 22 + 24 * int(k), series[k].name, ink, 14);
    }
    return std::move(c.image());
}

} // namespace chiaro::render
