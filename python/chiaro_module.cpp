// The Python module `chiaro._chiaro` (imported by the package `chiaro`): the library's image
// I/O, luminance statistics, tone mapping and ray-traced AO on numpy arrays. Thin, like the
// CLI: it converts arrays and keywords, calls the library with the GIL released, and turns
// the library's errors into Python's (UsageError and ParameterError → ValueError with the
// same one-line message, IoError → OSError, any other chiaro::Error → RuntimeError).
//
// Arrays: images are float32 (height, width, channels), row 0 at the top, C order; results
// are returned without a copy (the array owns the library's buffer); a float32 C-contiguous
// input is read in place (Image::view), never written; others are converted once.
#include "chiaro/ao/embree.h"
#include "chiaro/ao/raytraced.h"
#include "chiaro/core/enum_names.h"
#include "chiaro/core/error.h"
#include "chiaro/gpu/context.h"
#include "chiaro/io/image_io.h"
#include "chiaro/io/mesh_export.h"
#include "chiaro/render/renderer.h"
#include "chiaro/scene/camera_path.h"
#include "chiaro/scene/mesh.h"
#include "chiaro/scene/mesh_import.h"
#include "chiaro/scene/procedural.h"
#include "chiaro/scene/scene_loader.h"
#include "chiaro/tonemap/luminance_stats.h"
#include "chiaro/tonemap/operator_options.h"
#include "chiaro/tonemap/operators.h"

#include <cstdint>
#include <cstring>
#include <fmt/format.h>
#include <limits>
#include <memory>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

namespace py = pybind11;
using json = nlohmann::json;

namespace chiaro::python {

namespace {

/// A JSON value as the Python object scripts expect (dict, list, float, int, str, bool,
/// None).
py::object toPython(const json& j) {
    switch (j.type()) {
    case json::value_t::object: {
        py::dict d;
        for (const auto& [k, v] : j.items()) d[py::str(k)] = toPython(v);
        return d;
    }
    case json::value_t::array: {
        py::list l;
        for (const auto& v : j) l.append(toPython(v));
        return l;
    }
    case json::value_t::string:
        return py::str(j.get<std::string>());
    case json::value_t::boolean:
        return py::bool_(j.get<bool>());
    case json::value_t::number_integer:
        return py::int_(j.get<std::int64_t>());
    case json::value_t::number_unsigned:
        return py::int_(j.get<std::uint64_t>());
    case json::value_t::number_float:
        return py::float_(j.get<double>());
    default:
        return py::none();
    }
}

/// A keyword's value as setOperatorOption takes it.
json fromPython(const std::string& name, const py::handle& v) {
    if (py::isinstance<py::bool_>(v)) return v.cast<bool>();
    if (py::isinstance<py::int_>(v)) return v.cast<std::int64_t>();
    if (py::isinstance<py::float_>(v)) return v.cast<double>();
    if (py::isinstance<py::str>(v)) return v.cast<std::string>();
    throw UsageError(fmt::format("{} takes a number, a string or a bool (got {})", name,
                                 std::string(py::str(v.get_type().attr("__name__")))));
}

/// The library's Image as an array that owns it: (height, width, channels) float32.
py::array_t<float> toArray(Image&& image) {
    auto* owned = new Image(std::move(image));
    py::capsule free(owned, [](void* p) { delete static_cast<Image*>(p); });
    const py::ssize_t h = owned->height(), w = owned->width(), c = owned->channels();
    return py::array_t<float>({h, w, c},
                              {py::ssize_t(owned->stride() * sizeof(float)),
                               py::ssize_t(c * sizeof(float)), py::ssize_t(sizeof(float))},
                              owned->data(), free);
}

/// An 8/16-bit raster as a uint8/uint16 (height, width, channels) array that owns it.
py::array toArray(EncodedImage&& image) {
    auto* owned = new EncodedImage(std::move(image));
    py::capsule free(owned, [](void* p) { delete static_cast<EncodedImage*>(p); });
    const py::ssize_t h = owned->height, w = owned->width, c = owned->channels;
    if (owned->bits == 8) return py::array_t<std::uint8_t>({h, w, c}, owned->bytes8.get(), free);
    return py::array_t<std::uint16_t>({h, w, c}, owned->bytes16.get(), free);
}

/// A float32 (height, width[, channels]) array as an Image: a view of the array's memory
/// when it is float32 and C-contiguous, else a converted copy (float64, a slice …), which
/// `keep` holds. ValueError for other shapes.
Image toImage(const py::array& a, const char* what,
              py::array_t<float, py::array::c_style | py::array::forcecast>& keep) {
    if (a.ndim() != 2 && a.ndim() != 3)
        throw UsageError(fmt::format("{} must be a (height, width[, channels]) array (got {} "
                                     "dimensions)",
                                     what, a.ndim()));
    const py::ssize_t h = a.shape(0), w = a.shape(1), c = a.ndim() == 3 ? a.shape(2) : 1;
    if (c < 1 || c > 4)
        throw UsageError(fmt::format("{} must have 1 to 4 channels (got {})", what, c));
    if (h < 1 || w < 1 || h > (1 << 20) || w > (1 << 20))
        throw UsageError(fmt::format("{} must be at least 1x1 pixels (got {}x{})", what, w, h));
    keep = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(a);
    if (!keep) throw UsageError(fmt::format("{} must hold numbers", what));
    if (reinterpret_cast<std::uintptr_t>(keep.data()) % alignof(float) != 0) {
        // A misaligned buffer (np.frombuffer at an odd offset): read a copy instead.
        py::array_t<float, py::array::c_style> copy(
            std::vector<py::ssize_t>(keep.shape(), keep.shape() + keep.ndim()));
        std::memcpy(copy.mutable_data(), keep.data(), std::size_t(keep.nbytes()));
        keep = std::move(copy);
    }
    // Read only through the const Image the callers pass on: the array is never written.
    return Image::view(const_cast<float*>(keep.data()), int(w), int(h), int(c));
}

/// Display encoding from the keywords tonemap and write_image share.
EncodeOptions encodeOptions(int bits, std::optional<double> gamma, const std::string& dither,
                            const std::string& display, double peakNits) {
    EncodeOptions e;
    e.bits = bits;
    if (gamma) {
        e.transfer = Transfer::Gamma;
        e.gamma = float(*gamma);
    }
    if (display == "pq" || display == "hlg") {
        if (gamma) throw UsageError("gamma is for SDR displays (display='sdr')");
        e.transfer = display == "pq" ? Transfer::Pq : Transfer::Hlg;
        e.peakNits = float(peakNits);
    } else if (display != "sdr") {
        throw UsageError(fmt::format("display must be sdr, pq or hlg (got '{}')", display));
    }
    e.dither = parseDither(dither);
    e.validate();
    return e;
}

py::array readImagePy(const std::filesystem::path& path, std::uint64_t maxPixels) {
    Image image;
    {
        py::gil_scoped_release release;
        ReadOptions ro;
        ro.maxPixels = maxPixels;
        image = readImage(path, ro);
    }
    return toArray(std::move(image));
}

py::object readImageInfoPy(const std::filesystem::path& path) {
    ImageInfo info;
    {
        py::gil_scoped_release release;
        info = readImageInfo(path);
    }
    return toPython(imageInfoJson(info));
}

void writeImagePy(const std::filesystem::path& path, const py::array& image, int pngCompression,
                  int quality, bool half, bool srgb, std::optional<double> gamma, int bits,
                  const std::string& dither, const std::string& display, double peakNits) {
    WriteOptions wo;
    wo.pngCompression = pngCompression;
    wo.jpegQuality = quality;
    wo.exrHalf = half;
    wo.encodeFloat = srgb;
    const bool eight = py::isinstance<py::array_t<std::uint8_t>>(image),
               sixteen = py::isinstance<py::array_t<std::uint16_t>>(image);
    // The codes' own bits; the file is tagged with the transfer they were encoded with
    // (sRGB, gamma, or PQ/HLG with a cICP chunk), as `chiaro tonemap` tags it.
    wo.encode = encodeOptions(eight ? 8 : sixteen ? 16 : bits, gamma, dither, display, peakNits);
    const char kind = image.dtype().kind();
    if ((kind == 'u' || kind == 'i' || kind == 'b') && !eight && !sixteen)
        throw UsageError(fmt::format("image: integer codes must be uint8 or uint16 in the "
                                     "machine's byte order (got {})",
                                     std::string(py::str(image.dtype()))));
    // Already encoded codes (tonemap's default result) are written as they are.
    if (eight || sixteen) {
        if (image.ndim() != 3 || image.shape(2) < 1 || image.shape(2) > 4)
            throw UsageError("an encoded image must be (height, width, channels)");
        if (image.shape(0) < 1 || image.shape(1) < 1 || image.shape(0) > (1 << 20) ||
            image.shape(1) > (1 << 20))
            throw UsageError(fmt::format("image must be at least 1x1 pixels and at most 2^20 "
                                         "a side (got {}x{})",
                                         image.shape(1), image.shape(0)));
        EncodedImage e;
        e.height = int(image.shape(0));
        e.width = int(image.shape(1));
        e.channels = int(image.shape(2));
        e.bits = eight ? 8 : 16;
        const std::size_t n = std::size_t(e.width) * e.height * e.channels;
        if (eight) {
            const auto a = py::array_t<std::uint8_t, py::array::c_style>::ensure(image);
            e.bytes8 = allocateLarge<std::uint8_t>(n);
            std::memcpy(e.bytes8.get(), a.data(), n);
        } else {
            const auto a = py::array_t<std::uint16_t, py::array::c_style>::ensure(image);
            e.bytes16 = allocateLarge<std::uint16_t>(n);
            std::memcpy(e.bytes16.get(), a.data(), n * 2);
        }
        py::gil_scoped_release release;
        writeEncoded(path, e, wo);
        return;
    }
    py::array_t<float, py::array::c_style | py::array::forcecast> keep;
    const Image img = toImage(image, "image", keep);
    py::gil_scoped_release release;
    writeImage(path, img, wo);
}

py::object luminanceStatsPy(const py::array& image, double delta, double low, double high) {
    py::array_t<float, py::array::c_style | py::array::forcecast> keep;
    const Image img = toImage(image, "image", keep);
    StatsOptions so;
    so.delta = delta;
    so.lowPercentile = low;
    so.highPercentile = high;
    LuminanceStats s;
    {
        py::gil_scoped_release release;
        s = computeLuminanceStats(img, so);
    }
    return toPython(luminanceStatsJson(s));
}

py::tuple tonemapPy(const py::array& image, const std::string& opName, bool encode,
                    std::optional<int> bits, std::optional<double> gamma, const std::string& dither,
                    const std::string& display, double peakNits, const py::kwargs& params) {
    const Operator op = parseOperator(opName);
    OperatorOptions options;
    for (const auto& [k, v] : params) {
        const std::string name = py::str(k);
        setOperatorOption(options, name, fromPython(name, v));
    }
    ToneMapSettings settings = toSettings(options);
    if (display != "sdr" && !options.ldmaxGiven) // the HDR display's peak is the range
        settings.ward.ldmax = settings.wardContrast.ldmax = settings.drago.ldmax =
            settings.mantiuk08.display.peak = peakNits;
    settings.validate(op);
    // 16 bits for an HDR display's signal unless asked, as the CLI does.
    const EncodeOptions e =
        encodeOptions(bits.value_or(display == "sdr" ? 8 : 16), gamma, dither, display, peakNits);
    py::array_t<float, py::array::c_style | py::array::forcecast> keep;
    const Image scene = toImage(image, "image", keep);
    ToneMapResult r;
    {
        py::gil_scoped_release release;
        // The const overload: the array is read, never written (bad pixels are cleaned in a
        // copy), so no copy of a clean input is made.
        r = toneMap(scene, op, settings, encode ? &e : nullptr);
    }
    json report = luminanceStatsJson(r.stats);
    report["operator"] = opName;
    report["parameters"] = r.parameters;
    report["warnings"] = r.warnings;
    if (!r.curve.empty()) report["curve"] = r.curve;
    py::object out = encode ? py::object(toArray(std::move(r.encoded)))
                            : py::object(toArray(std::move(r.display)));
    return py::make_tuple(out, toPython(report));
}

AoParams aoParams(int samples, float maxDistance, const std::string& falloff,
                  const std::string& sampler, std::uint32_t seed) {
    AoParams p;
    p.samples = samples;
    p.maxDistance = maxDistance;
    p.falloff =
        parseEnum(std::span<const EnumName<AoFalloff>>(kAoFalloffNames), falloff, "falloff");
    p.sampler =
        parseEnum(std::span<const EnumName<AoSampler>>(kAoSamplerNames), sampler, "sampler");
    p.seed = seed;
    p.validate();
    return p;
}

py::tuple aoBakePy(const py::array& vertices, const py::array& indices, py::object normals,
                   const std::string& mode, int samples, double maxDistance,
                   const std::string& falloff, const std::string& sampler, std::uint32_t seed) {
    if (mode != "vertex")
        throw UsageError(fmt::format("mode must be 'vertex' (got '{}'); texel maps need UVs: "
                                     "use the CLI's ao bake --mode texel",
                                     mode));
    const auto v = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(vertices);
    const auto t =
        py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(indices);
    if (!v || v.ndim() != 2 || v.shape(1) != 3)
        throw UsageError("vertices must be an (N, 3) array of positions");
    if (!t || t.ndim() != 2 || t.shape(1) != 3)
        throw UsageError("indices must be an (M, 3) array of vertex indices");
    Mesh mesh;
    const std::size_t n = std::size_t(v.shape(0)), m = std::size_t(t.shape(0));
    mesh.positions.resize(n);
    std::memcpy(mesh.positions.data(), v.data(), n * sizeof(glm::vec3));
    mesh.triangles.resize(m);
    for (std::size_t i = 0; i < m; ++i)
        for (int k = 0; k < 3; ++k) {
            const std::int64_t x = t.at(i, k);
            if (x < 0 || std::size_t(x) >= n)
                throw UsageError(
                    fmt::format("indices[{}, {}] = {} is not a vertex (0..{})", i, k, x, n - 1));
            mesh.triangles[i][k] = std::uint32_t(x);
        }
    if (!normals.is_none()) {
        const auto a =
            py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(normals);
        if (!a || a.ndim() != 2 || a.shape(0) != v.shape(0) || a.shape(1) != 3)
            throw UsageError("normals must be an (N, 3) array, one per vertex");
        mesh.normals.resize(n);
        std::memcpy(mesh.normals.data(), a.data(), n * sizeof(glm::vec3));
    }
    const AoParams p = aoParams(samples, float(maxDistance), falloff, sampler, seed);
    VertexAo ao;
    {
        py::gil_scoped_release release;
        MeshReport report;
        try {
            cleanMesh(mesh, report, "mesh");
        } catch (const IoError& e) { // arrays, not a file: a bad argument
            throw UsageError(e.what());
        }
        if (!mesh.hasNormals()) computeNormals(mesh, 180.0f); // smooth: no vertex is split
        if (mesh.vertexCount() != n) // smooth normals split no vertex; this would be a bug
            throw Error("internal error: computing normals changed the vertex count");
        EmbreeDevice device;
        const EmbreeScene scene(device, mesh);
        ao = bakeVertexAo(scene, mesh, p, /*bentNormals=*/true);
    }
    py::array_t<float> a(std::vector<py::ssize_t>{py::ssize_t(n)}),
        b(std::vector<py::ssize_t>{py::ssize_t(n), 3});
    std::memcpy(a.mutable_data(), ao.ao.data(), n * sizeof(float));
    std::memcpy(b.mutable_data(), ao.bent.data(), n * sizeof(glm::vec3));
    return py::make_tuple(a, b);
}

/// `chiaro ao bake MESH -o OUT --mode vertex` in-process: what a batch's task runs.
py::object aoBakeFilePy(const py::object& meshArg, const std::filesystem::path& outputPath,
                        int samples, const py::object& maxDistance, const std::string& falloff,
                        const std::string& sampler, std::uint32_t seed, float crease, bool ascii,
                        bool bentNormals) {
    const std::string meshPath = py::str(meshArg); // a str, a pathlib.Path, or builtin:NAME
    const std::string output = outputPath.string();
    const std::string ext = outputPath.extension().string();
    if (ext != ".ply" && ext != ".glb" && ext != ".gltf")
        throw UsageError(fmt::format("{}: ao_bake_file writes .ply, .glb or .gltf", output));
    std::string distance = "inf";
    if (py::isinstance<py::str>(maxDistance))
        distance = maxDistance.cast<std::string>();
    else
        distance = fmt::format("{}", maxDistance.cast<double>());
    json j;
    {
        py::gil_scoped_release release;
        ImportOptions io;
        io.creaseDegrees = crease;
        io.validate();
        std::string_view builtin;
        MeshReport report;
        const Mesh mesh = isBuiltinMesh(meshPath, &builtin) ? builtinMesh(builtin)
                                                            : importMesh(meshPath, io, &report);
        const Bounds bounds = mesh.bounds();
        float d = std::numeric_limits<float>::infinity();
        if (distance == "local")
            d = localAoDistance(bounds);
        else if (distance != "inf") {
            try {
                d = std::stof(distance);
            } catch (const std::exception&) {
                throw ParameterError(
                    "max distance",
                    fmt::format("must be 'inf', 'local' or a number (got '{}')", distance));
            }
        }
        const AoParams p = aoParams(samples, d, falloff, sampler, seed);
        EmbreeDevice device;
        const EmbreeScene scene(device, mesh);
        const VertexAo ao = bakeVertexAo(scene, mesh, p, /*bentNormals=*/true);
        const MeshExport view{mesh.positions,
                              mesh.normals,
                              mesh.uvs,
                              mesh.triangles,
                              ao.ao,
                              bentNormals || ext == ".ply" ? std::span<const glm::vec3>(ao.bent)
                                                           : std::span<const glm::vec3>(),
                              nullptr,
                              {},
                              {}};
        if (ext == ".ply")
            writePly(output, view, ascii ? PlyFormat::Ascii : PlyFormat::Binary);
        else
            writeGltf(output, view);
        j = {{"mesh", meshPath},
             {"output", output},
             {"triangles", mesh.triangleCount()},
             {"points", mesh.vertexCount()},
             {"rays", ao.stats.rays},
             {"seconds", ao.stats.seconds},
             {"bvh_build_seconds", scene.buildSeconds()},
             {"warnings", report.warnings()}};
    }
    return toPython(j);
}

/// The GPU renderer with its own headless EGL context and scene, kept between frames (a
/// Dask worker renders its frame range with one). The context is made current on the
/// thread that renders each frame.
class PyRenderer {
  public:
    PyRenderer(const std::string& scenePath, int width, int height, const std::string& op,
               std::optional<double> ev100, bool adaptation, bool bloom,
               const std::string& dither) {
        render::RenderOptions ro;
        ro.width = width;
        ro.height = height;
        ro.op = parseOperator(op);
        if (!operatorInfo(ro.op).rendered())
            throw UsageError(fmt::format("op '{}' is CPU only; the renderer takes: {}", op,
                                         fmt::join(renderedOperatorNames(), ", ")));
        if (ev100) ro.ev100 = float(*ev100);
        ro.adaptation = adaptation;
        ro.bloom = bloom;
        ro.dither = parseDither(dither);
        py::gil_scoped_release release;
        LoadOptions lo;
        lo.width = width;
        lo.height = height;
        m_scene = loadScene(scenePath, lo);
        m_context =
            std::make_unique<gpu::EglContext>(gpu::ContextOptions{gpu::Platform::Auto, false});
        m_renderer = std::make_unique<render::Renderer>(m_scene, ro);
        m_width = width;
        m_height = height;
    }
    /// One frame at `t` along the scene's camera path; the display codes.
    py::array render(double t, double dt, bool cut) {
        if (!(t >= 0 && t <= 1))
            throw UsageError(fmt::format("t must be within [0, 1] (got {})", t));
        if (!(dt > 0)) throw UsageError(fmt::format("dt must be > 0 seconds (got {})", dt));
        EncodedImage display;
        {
            py::gil_scoped_release release;
            m_context->makeCurrent();
            Camera cam = cameraOnPath(m_scene, float(t), m_width, m_height);
            cam.width = m_width;
            cam.height = m_height;
            m_renderer->render(cam, float(dt), cut);
            m_context->check("rendering a frame");
            display = m_renderer->readDisplay();
        }
        return toArray(std::move(display));
    }
    py::array readHdr() {
        Image hdr;
        {
            py::gil_scoped_release release;
            m_context->makeCurrent();
            hdr = m_renderer->readHdr();
        }
        return toArray(std::move(hdr));
    }
    py::dict adaptation() const {
        const render::AdaptationState a = m_renderer->adaptation();
        py::dict d;
        d["adapted_cd_m2"] = a.adaptedLuminance;
        d["target_cd_m2"] = a.targetLuminance;
        d["ev100"] = a.ev100;
        return d;
    }
    std::string gpu() const { return m_context->info().renderer; }

  private:
    RenderScene m_scene;
    std::unique_ptr<gpu::EglContext> m_context;
    std::unique_ptr<render::Renderer> m_renderer;
    int m_width = 0, m_height = 0;
};

/// tonemap's docstring: the keywords, then every operator with its parameters, from the
/// registry, so `help(chiaro.tonemap)` says what `chiaro operators` says.
std::string tonemapDoc() {
    std::string doc =
        "tonemap(image, op='reinhard', *, encode=True, bits=None, gamma=None, dither='none', "
        "display='sdr', peak_nits=1000, **params) -> (display, report)\n\n"
        "Tone-maps a float32 (height, width, channels) HDR image with one of chiaro's "
        "operators, as `chiaro tonemap` does.\n"
        "display: the encoded codes, uint8 (bits=8, the default for SDR) or uint16 (bits=16, "
        "the default for display='pq'/'hlg': BT.2100 PQ or HLG, BT.2020, peak_nits), sRGB "
        "unless gamma; with encode=False the linear "
        "display image, float32 in [0, 1].\n"
        "report: the input's luminance statistics, the parameters the operator used (after "
        "automatic estimation), its warnings and, for a global operator, its curve.\n"
        "params: the options of `chiaro tonemap`, '_' for '-' (key=0.18, white='max', "
        "sigma_s=12, nits_per_unit=179, human=True ...). Options: ";
    const std::vector<std::string> names = operatorOptionNames();
    for (std::size_t i = 0; i < names.size(); ++i) {
        std::string n = names[i];
        for (char& c : n)
            if (c == ' ') c = '_';
        doc += (i ? ", " : "") + n;
    }
    doc += ".\n\nOperators:\n";
    for (const OperatorInfo& info : operatorRegistry()) {
        doc += fmt::format("  {}: {}\n", info.name, info.summary);
        for (const OperatorParameter& p : info.parameters) {
            std::string n(p.name);
            for (char& c : n)
                if (c == ' ') c = '_';
            doc += fmt::format("      {} (default {:g}{}{}): {}\n", n, p.defaultValue,
                               p.unit.empty() ? "" : " ", p.unit, p.help);
        }
    }
    return doc;
}

py::list operatorsPy() {
    py::list l;
    for (const OperatorInfo& info : operatorRegistry()) {
        py::dict d;
        d["name"] = std::string(info.name);
        d["summary"] = std::string(info.summary);
        py::list params;
        for (const OperatorParameter& p : info.parameters) {
            py::dict q;
            q["name"] = std::string(p.name);
            q["default"] = p.defaultValue;
            q["min"] = p.min;
            q["max"] = p.max;
            q["unit"] = std::string(p.unit);
            q["help"] = std::string(p.help);
            params.append(q);
        }
        d["parameters"] = params;
        d["gpu"] = info.rendered();
        l.append(d);
    }
    return l;
}

} // namespace

} // namespace chiaro::python

PYBIND11_MODULE(_chiaro, m) {
    using namespace chiaro;
    using namespace chiaro::python;
    m.doc() = "chiaro: HDR image I/O, luminance statistics, tone mapping and ray-traced "
              "ambient occlusion on numpy arrays (the library behind the chiaro CLI).";
    // ParameterError and UsageError are ValueError, IoError OSError, the rest RuntimeError;
    // the message is the library's one line.
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const UsageError& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        } catch (const IoError& e) {
            PyErr_SetString(PyExc_OSError, e.what());
        } catch (const Error& e) {
            PyErr_SetString(PyExc_RuntimeError, e.what());
        }
    });

    m.def("read_image", &readImagePy, py::arg("path"), py::arg("max_pixels") = 1ull << 28,
          "read_image(path, max_pixels=2**28) -> float32 array (height, width, channels)\n\n"
          "Reads .hdr (EXPOSURE= divided out), .exr, .pfm, .png/.jpg/.tif (8/16-bit, "
          "linearised) as chiaro tonemap reads them. OSError naming the file on bad input.");
    m.def("read_image_info", &readImageInfoPy, py::arg("path"),
          "read_image_info(path) -> dict: format, width, height, channels, pixel_type, "
          "compression, tiled, exposure_header, white_luminance_cd_m2 (cd/m² of RGB 1, or None), "
          "as `chiaro info --json`");
    m.def("write_image", &writeImagePy, py::arg("path"), py::arg("image"), py::kw_only(),
          py::arg("png_compression") = 6, py::arg("quality") = 95, py::arg("half") = false,
          py::arg("srgb") = false, py::arg("gamma") = py::none(), py::arg("bits") = 8,
          py::arg("dither") = "none", py::arg("display") = "sdr", py::arg("peak_nits") = 1000.0,
          "write_image(path, image, *, png_compression=6, quality=95, half=False, srgb=False, "
          "gamma=None, bits=8, dither='none', display='sdr', peak_nits=1000)\n\n"
          "Writes atomically (a temporary file, then a rename). uint8/uint16 arrays (tonemap's "
          "result) are written as they are (.png .jpg .tif), tagged as encoded: give tonemap's "
          "gamma, or display='pq'/'hlg' (a 16-bit PNG with its cICP chunk, or .avif) and "
          "peak_nits; float32 arrays go to .exr .pfm "
          ".hdr linear (srgb=True encodes them), or to .png .jpg .tif display-encoded (sRGB, or "
          "gamma; bits 8 or 16; dither none, ordered, blue-noise).");
    m.def("luminance_stats", &luminanceStatsPy, py::arg("image"), py::kw_only(),
          py::arg("delta") = 1e-5, py::arg("low_percentile") = 1.0,
          py::arg("high_percentile") = 99.0,
          "luminance_stats(image, *, delta=1e-5, low_percentile=1, high_percentile=99) -> dict\n"
          "\nThe statistics of `chiaro info`: log-average (Reinhard eq. 1), min, max, mean, "
          "percentiles, dynamic range, and the NaN/Inf/negative/zero counts.");
    m.def("tonemap", &tonemapPy, py::arg("image"), py::arg("op") = "reinhard", py::kw_only(),
          py::arg("encode") = true, py::arg("bits") = py::none(), py::arg("gamma") = py::none(),
          py::arg("dither") = "none", py::arg("display") = "sdr", py::arg("peak_nits") = 1000.0,
          tonemapDoc().c_str());
    m.def("ao_bake", &aoBakePy, py::arg("vertices"), py::arg("indices"), py::kw_only(),
          py::arg("normals") = py::none(), py::arg("mode") = "vertex", py::arg("samples") = 64,
          py::arg("max_distance") = std::numeric_limits<double>::infinity(),
          py::arg("falloff") = "none", py::arg("sampler") = "sobol", py::arg("seed") = 0u,
          "ao_bake(vertices, indices, *, normals=None, mode='vertex', samples=64, "
          "max_distance=inf, falloff='none', sampler='sobol', seed=0) -> (ao, bent_normals)\n\n"
          "Ray-traced ambient occlusion (Embree) per vertex, as `chiaro ao bake --mode "
          "vertex`: ao is float32 (N,), accessibility 1 = open; bent_normals float32 (N, 3). "
          "vertices (N, 3), indices (M, 3) triangles; normals (N, 3), or None for smooth "
          "area-weighted ones.");
    m.def("ao_bake_file", &aoBakeFilePy, py::arg("mesh"), py::arg("output"), py::kw_only(),
          py::arg("samples") = 64, py::arg("max_distance") = py::str("inf"),
          py::arg("falloff") = "none", py::arg("sampler") = "sobol", py::arg("seed") = 0u,
          py::arg("crease") = 180.0f, py::arg("ascii") = false, py::arg("bent_normals") = false,
          "ao_bake_file(mesh, output, *, samples=64, max_distance='inf', falloff='none', "
          "sampler='sobol', seed=0, crease=180, ascii=False, bent_normals=False) -> dict\n\n"
          "`chiaro ao bake MESH -o OUTPUT` (vertex mode) in this process: reads the mesh "
          "(anything the CLI reads, or builtin:NAME), bakes and writes .ply/.glb/.gltf "
          "atomically; returns the statistics. max_distance: 'inf', 'local' or a number.");
    m.def(
        "tonemap_option_flags", [] { return operatorOptionFlags(); },
        "The tone-mapping options that are flags (take True/False), by their library names");
    m.def(
        "tonemap_option_names", [] { return operatorOptionNames(); },
        "Every tone-mapping option's library name (a keyword of tonemap with '_' for ' ')");
    py::class_<PyRenderer>(m, "Renderer",
                           "Renderer(scene='builtin', *, width=640, height=360, op='reinhard', "
                           "ev100=None, adaptation=True, bloom=True, dither='ordered')\n\n"
                           "chiaro's deferred GPU renderer (OpenGL 4.5 through headless EGL: "
                           "an NVIDIA GPU, or Mesa's llvmpipe) with its scene, as `chiaro "
                           "render`: lighting in cd/m², auto exposure with the eye's "
                           "adaptation (or a manual ev100), bloom, tone mapping. scene: "
                           "'builtin', a glTF file, or any mesh. It keeps its context and "
                           "scene between frames. Use it from the thread that made it (its "
                           "EGL context is current there).")
        .def(py::init<const std::string&, int, int, const std::string&, std::optional<double>, bool,
                      bool, const std::string&>(),
             py::arg("scene") = "builtin", py::kw_only(), py::arg("width") = 640,
             py::arg("height") = 360, py::arg("op") = "reinhard", py::arg("ev100") = py::none(),
             py::arg("adaptation") = true, py::arg("bloom") = true, py::arg("dither") = "ordered")
        .def("render", &PyRenderer::render, py::arg("t") = 0.0, py::kw_only(), py::arg("dt") = 0.04,
             py::arg("cut") = false,
             "render(t=0, *, dt=0.04, cut=False) -> uint8 (height, width, 3)\n\nOne frame "
             "with the camera at t in [0, 1] along the scene's camera path (its own camera "
             "when it has none), dt seconds after the previous one (the eye's adaptation); "
             "cut=True adapts at once (the first frame always does).")
        .def("read_hdr", &PyRenderer::readHdr,
             "The last frame before bloom and tone mapping: float32 (height, width, 3), cd/m²")
        .def("adaptation", &PyRenderer::adaptation,
             "The eye's state after the last frame: adapted_cd_m2, target_cd_m2, ev100")
        .def_property_readonly("gpu", &PyRenderer::gpu, "The GL renderer's name");
    m.def("operators", &operatorsPy,
          "operators() -> list of dicts: every tone-mapping operator with its summary and "
          "parameters (name, default, min, max, unit, help), as `chiaro operators --json`");
    m.attr("__version__") = "0.1.0";
}
