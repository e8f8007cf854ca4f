#include "viewer.h"

#include "chiaro/ao/raytraced.h"
#include "chiaro/core/error.h"
#include "chiaro/gpu/glfw_context.h"
#include "chiaro/gpu/shader_source.h"
#include "chiaro/gpu/transfer.h"
#include "chiaro/io/image_io.h"
#include "chiaro/render/render_parameters.h"
#include "chiaro/scene/camera_path.h"
#include "chiaro/tonemap/global_tone_map.h"
#include "chiaro/tonemap/operators.h"
#include "ground_truth.h"
#include "inspector.h"
#include "orbit_camera.h"
#include "viewer_script.h"

#include <GLFW/glfw3.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <deque>
#include <fmt/format.h>
#include <fstream>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>
#include <imgui_internal.h> // ErrorCheckEndFrameRecover: a panel that threw leaves no window open
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace chiaro::viewer {

namespace {

constexpr int kPlotFrames = 240;

/// Live GL names of each kind, counted by asking the driver about every name up to a bound:
/// the leak check of the viewer's tests (resizing and reloading must bring it back).
int countGlNames() {
    int n = 0;
    for (GLuint id = 1; id < 8192; ++id)
        n += glIsTexture(id) + glIsBuffer(id) + glIsFramebuffer(id) + glIsVertexArray(id) +
             glIsProgram(id) + glIsSampler(id) + glIsQuery(id) + glIsShader(id);
    return n;
}

/// Saves the window's back buffer (panels included) as PNG.
void saveWindow(const fs::path& path, int w, int h) {
    std::vector<std::uint8_t> rgba(std::size_t(w) * std::size_t(h) * 4);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    writeEncoded(path, rgbFromGlRgba8(rgba.data(), w, h));
}

class Viewer {
  public:
    Viewer(const ViewerOptions& o, const SceneLoader& loader, const Logger& log)
        : m_opt(o), m_loader(loader), m_log(log), m_ui(!o.hideUi), m_vsync(o.vsync) {}
    ~Viewer();
    int run(const std::string& scene);

    // Input, from GLFW's callbacks and from the script alike.
    void onKey(int key, int mods);
    void onButton(int button, bool down, int mods);
    void onCursor(double x, double y);
    void onScroll(double dy);
    void onDrop(const std::string& path);
    void showError(const std::string& what) { fail(what); }

  private:
    void open(const std::string& path, bool first);
    /// A new Renderer for m_options at width × height (0: the current size); false: the old
    /// one is kept, and the error shown.
    bool rebuild(int width = 0, int height = 0);
    void applyOptions();
    void frame(float dt);
    void drawPanels();
    void tunablePanel();
    void skyPanel();
    void histogramPanel();
    void setSky(const env::SkyParams& p); ///< the sun moves: sky, cube, shadows follow
    void inspectorPanel();
    void groundTruthPanel();
    void stepScript();
    void setControl(const std::string& name, const json& value);
    Camera currentCamera() const;
    /// The part of a texture that is the frame: (x0, y0, x1, y1) in its texels.
    glm::ivec4 frameRegion(const gpu::Texture2D& t) const;
    void screenshot(const fs::path& path);
    void hdrCapture(const fs::path& path);
    void startGroundTruth(int samples);
    void pollGroundTruth();
    void toggleRecording();
    void writeStats(const fs::path& path);
    void fail(const std::string& what) {
        if (what != m_error) m_log.warn("{}", what); // once, not every frame it recurs
        m_error = what;
    }
    /// The next name not taken: captures of earlier sessions are kept.
    fs::path capturePath(const char* stem, const char* ext) {
        fs::path p;
        do {
            p = m_opt.captureDirectory / fmt::format("{}-{:04d}{}", stem, m_captures++, ext);
        } while (fs::exists(p));
        return p;
    }

    ViewerOptions m_opt;
    const SceneLoader& m_loader;
    const Logger& m_log;
    std::unique_ptr<gpu::GlfwContext> m_context;
    std::optional<gpu::ShaderDirectoryOverride> m_shaderDirectory;
    LoadedScene m_scene;
    std::string m_sceneName;
    render::RenderOptions m_options;              ///< what the panels ask for
    std::optional<render::SsaoParams> m_aoWhenOn; ///< the AO to turn back on
    /// The AO shown: none, a screen-space method, or the disks per vertex.
    std::string aoName() const {
        if (m_options.vertexAo)
            return std::string(enumName<render::VertexAoMethod>(render::kVertexAoMethodNames,
                                                                m_options.vertexAo->method));
        return m_options.ssao ? render::ssaoMethodName(m_options.ssao->method) : "none";
    }
    int m_aoQuality = 2; ///< the panel's preset (high)
    std::unique_ptr<render::Renderer> m_renderer;
    int m_width = 0, m_height = 0; ///< the renderer's size (the framebuffer's)
    int m_failedWidth = 0, m_failedHeight = 0;
    bool m_optionsChanged = false, m_cut = true, m_ui, m_vsync, m_quit = false;
    OrbitCamera m_orbit;
    std::optional<Camera> m_exact; ///< the scene's camera, exactly, until the user moves
    int m_cameraIndex = 0;
    std::string m_error;   ///< shown in the window
    std::string m_warning; ///< the scene's load warnings, shown too
    std::string m_shaderStatus;
    bool m_buttons[3] = {false, false, false};
    double m_mouseX = 0, m_mouseY = 0;
    // Inspector.
    std::unique_ptr<Inspector> m_inspector;
    std::string m_inspect = "none";
    bool m_inspectFull = false;
    InspectView m_view;
    std::string m_probe;
    const gpu::Texture2D* m_inspected = nullptr; ///< drawn this frame
    std::unique_ptr<Inspector> m_heatInspector;  ///< the ground truth's error map
    const gpu::Texture2D* m_heatShown = nullptr;
    std::optional<gpu::Framebuffer> m_blit; ///< made once the window's context is current
    // Plots and timers.
    std::deque<float> m_adapted, m_target, m_frameMs;
    gpu::GpuTimers m_overlayTimer; ///< the ImGui overlay's GPU time
    double m_cpuFrameMs = 0;       ///< the window's frame time, smoothed
    // Ground truth.
    std::unique_ptr<GroundTruthAo> m_gt;
    std::optional<GroundTruthResult> m_gtResult;
    std::optional<AoError> m_gtError;
    gpu::Texture2D m_gtHeat;
    int m_gtSamples = 256;
    bool m_gtWait = false;
    // Script.
    std::vector<ScriptEvent> m_script;
    std::size_t m_scriptPos = 0;
    int m_wait = 0;
    fs::path m_waitFile;
    struct Drag {
        glm::vec2 from, to;
        int button = 0, frames = 1, done = 0;
    };
    std::optional<Drag> m_drag;
    // Camera paths.
    std::optional<fs::path> m_recordPath;
    std::vector<std::pair<glm::vec3, glm::vec3>> m_recorded;
    RenderScene m_playScene; ///< holds the path being played (cameraOnPath's input)
    int m_playFrame = -1, m_playFrames = 0;
    int m_captures = 0;
    std::uint64_t m_frame = 0;
};

Viewer* viewerOf(GLFWwindow* w) {
    return static_cast<Viewer*>(glfwGetWindowUserPointer(w));
}

/// Runs an input handler from one of GLFW's C callbacks: no exception may unwind through
/// GLFW's frames, so a failure becomes the window's error line.
template <class F>
void guarded(GLFWwindow* w, F&& f) {
    try {
        f(*viewerOf(w));
    } catch (const std::exception& e) {
        viewerOf(w)->showError(e.what());
    }
}

Viewer::~Viewer() {
    m_gt.reset();
    if (m_context) {
        m_context->makeCurrent();
        m_renderer.reset();
        m_inspector.reset();
        m_heatInspector.reset();
        m_gtHeat = {};
        m_blit.reset();
        m_overlayTimer = {};
        ImGui_ImplOpenGL3_Shutdown();
        ImGui_ImplGlfw_Shutdown();
        ImGui::DestroyContext();
    }
}

void Viewer::open(const std::string& path, bool first) {
    try {
        // Everything is made aside and taken only once the new renderer exists: a scene
        // that loads but cannot be rendered (a broken shader in the hot-reload folder, a
        // texture past the GPU's limits) leaves the current one running, untouched.
        LoadedScene s = m_loader(path);
        render::RenderOptions o = s.options;
        o.keepAllResources = true;
        o.width = m_width;
        o.height = m_height;
        const Camera camera = s.camera ? *s.camera : cameraOnPath(s.scene, 0.0f, m_width, m_height);
        auto renderer = std::make_unique<render::Renderer>(s.scene, o);
        m_gt.reset();
        m_gtResult.reset();
        m_gtError.reset();
        m_renderer = std::move(renderer);
        m_scene = std::move(s);
        m_sceneName = path;
        m_options = o;
        m_aoQuality = 2;
        if (m_options.ssao) {
            m_aoWhenOn = m_options.ssao;
        } else {
            m_aoWhenOn = render::SsaoParams{};
            m_aoWhenOn->radius = defaultAoRadius(m_scene.subject, m_scene.scene.unitsAreMetres);
        }
        m_exact = camera;
        m_orbit = OrbitCamera(camera);
        if (!m_scene.subject.empty()) m_orbit.speed = m_scene.subject.radius() * 0.5f;
        m_cameraIndex = 0;
        m_cut = true;
        m_error.clear();
        m_warning.clear();
        for (const std::string& w : m_scene.warnings)
            m_warning += (m_warning.empty() ? "" : "\n") + w;
        glfwSetWindowTitle(m_context->window(), fmt::format("chiaro view: {}", path).c_str());
        m_log.info("view: {}", path);
    } catch (const std::exception& e) {
        if (first) throw;
        fail(fmt::format("{} (the current scene stays)", e.what()));
    }
}

bool Viewer::rebuild(int width, int height) {
    render::RenderOptions o = m_options;
    o.width = width > 0 ? width : m_width;
    o.height = height > 0 ? height : m_height;
    try {
        auto r = std::make_unique<render::Renderer>(m_scene.scene, o);
        m_renderer.reset();
        m_renderer = std::move(r);
        m_options = o;
        m_width = o.width;
        m_height = o.height;
        m_cut = true;
        return true;
    } catch (const std::exception& e) {
        fail(e.what());
        return false;
    }
}

void Viewer::applyOptions() {
    if (!m_optionsChanged) return;
    m_optionsChanged = false;
    try {
        m_options.validate();
    } catch (const std::exception& e) {
        fail(e.what());
        m_options = m_renderer->options();
        return;
    }
    if (m_renderer && m_renderer->setTunables(m_options)) return;
    if (!rebuild()) m_options = m_renderer->options(); // back to what runs
}

Camera Viewer::currentCamera() const {
    if (m_playFrame >= 0)
        return cameraOnPath(m_playScene, float(m_playFrame) / float(std::max(m_playFrames - 1, 1)),
                            m_width, m_height);
    if (m_exact) {
        Camera c = *m_exact;
        c.width = m_width;
        c.height = m_height;
        return c;
    }
    return m_orbit.camera(m_width, m_height);
}

void Viewer::onKey(int key, int mods) {
    switch (key) {
    case GLFW_KEY_H:
    case GLFW_KEY_F1:
        m_ui = !m_ui;
        break;
    case GLFW_KEY_F:
        m_exact.reset();
        m_orbit.frame(m_scene.subject.empty() ? m_scene.scene.bounds() : m_scene.subject,
                      currentCamera().fovYDegrees);
        break;
    case GLFW_KEY_C: {
        const auto& cams = m_scene.scene.cameras;
        if (cams.empty()) break;
        m_cameraIndex = (m_cameraIndex + 1) % int(cams.size());
        m_exact = cams[std::size_t(m_cameraIndex)];
        m_orbit.reset(*m_exact);
        m_cut = true;
        break;
    }
    case GLFW_KEY_TAB:
        m_orbit.setFly(!m_orbit.flying());
        break;
    case GLFW_KEY_P:
        screenshot(capturePath("chiaro-view", ".png"));
        break;
    case GLFW_KEY_X:
        hdrCapture(capturePath("chiaro-view", ".exr"));
        break;
    case GLFW_KEY_K:
        toggleRecording();
        break;
    case GLFW_KEY_G:
        startGroundTruth(m_gtSamples);
        break;
    case GLFW_KEY_I:
        m_inspectFull = !m_inspectFull;
        break;
    case GLFW_KEY_R:
        if (m_opt.shaderDirectory.empty()) {
            fail("shader reload: no shader folder (run from a build folder, or give "
                 "--shader-dir)");
            break;
        }
        if (!m_shaderDirectory) m_shaderDirectory.emplace(m_opt.shaderDirectory); // from now on
        if (rebuild()) {
            m_shaderStatus =
                fmt::format("shaders reloaded from {}", m_opt.shaderDirectory.string());
            m_error.clear();
        } else {
            m_shaderStatus = "the last good shaders are kept";
        }
        break;
    case GLFW_KEY_V:
        m_vsync = !m_vsync;
        glfwSwapInterval(m_vsync ? 1 : 0);
        break;
    case GLFW_KEY_ESCAPE:
        m_quit = true;
        break;
    default:
        break;
    }
    (void)mods;
}

void Viewer::onButton(int button, bool down, int mods) {
    if (button < 0 || button > 2) return;
    m_buttons[button] = down;
    if (button == GLFW_MOUSE_BUTTON_RIGHT && down && m_renderer) {
        // Orbit around the point under the cursor: its view depth from the G-buffer.
        const auto& g = m_renderer->graph();
        if (!g.has("gbuffer.viewDepth")) return;
        const gpu::Texture2D& d = g.texture("gbuffer.viewDepth");
        const int band = m_renderer->options().aoGuardBand;
        const int px = int(m_mouseX) + band, py = m_height - 1 - int(m_mouseY) + band;
        const float z = Inspector::probe(d, px, py).x;
        if (z > 0) {
            const Camera c = currentCamera();
            const Ray ray = c.primaryRay(float(m_mouseX), float(m_mouseY));
            const glm::vec3 forward = glm::normalize(c.target - c.eye);
            m_exact.reset();
            m_orbit.reset(c);
            m_orbit.setCentre(c.eye + ray.direction * (z / glm::dot(ray.direction, forward)));
        }
    }
    (void)mods;
}

void Viewer::onCursor(double x, double y) {
    const float dx = float(x - m_mouseX), dy = float(y - m_mouseY);
    m_mouseX = x;
    m_mouseY = y;
    if (!m_buttons[0] && !m_buttons[2]) return;
    if (m_exact) {
        m_orbit.reset(currentCamera());
        m_exact.reset();
    }
    if (m_buttons[0]) m_orbit.drag(dx, dy);
    if (m_buttons[2]) m_orbit.pan(dx, dy, m_height);
}

void Viewer::onScroll(double dy) {
    if (m_exact) {
        m_orbit.reset(currentCamera());
        m_exact.reset();
    }
    m_orbit.dolly(float(dy));
}

void Viewer::onDrop(const std::string& path) {
    open(path, false);
}

void Viewer::screenshot(const fs::path& path) {
    try {
        writeEncoded(path, m_renderer->readDisplay());
        m_log.info("view: wrote {}", path.string());
    } catch (const std::exception& e) {
        fail(e.what());
    }
}

void Viewer::hdrCapture(const fs::path& path) {
    try {
        WriteOptions wo;
        wo.whiteLuminance = 1.0f; // cd/m², as render --hdr-out
        writeImage(path, m_renderer->readHdr(), wo);
        m_log.info("view: wrote {} (cd/m²)", path.string());
    } catch (const std::exception& e) {
        fail(e.what());
    }
}

void Viewer::toggleRecording() {
    if (!m_recordPath) {
        m_recordPath = capturePath("camera-path", ".json");
        m_recorded.clear();
        return;
    }
    json j = json::array();
    for (const auto& [eye, target] : m_recorded)
        j.push_back({{"eye", {eye.x, eye.y, eye.z}}, {"target", {target.x, target.y, target.z}}});
    try {
        if (m_recorded.size() < 2) throw Error("a camera path needs at least two frames");
        std::ofstream out(*m_recordPath);
        out << j.dump(1) << "\n";
        if (!out) throw IoError(*m_recordPath, "cannot write");
        m_log.info("view: wrote {} ({} key points; chiaro render --camera-path reads it)",
                   m_recordPath->string(), m_recorded.size());
    } catch (const std::exception& e) {
        fail(e.what());
    }
    m_recordPath.reset();
}

void Viewer::startGroundTruth(int samples) {
    if (!m_options.ssao) {
        fail("ground truth: turn AO on first (the reference uses the AO's radius)");
        return;
    }
    m_gt.reset();
    m_gtResult.reset();
    m_gtError.reset();
    m_gt = std::make_unique<GroundTruthAo>(m_scene.scene, currentCamera(), m_options.ssao->radius,
                                           samples);
}

void Viewer::pollGroundTruth() {
    if (!m_gt) return;
    if (auto r = m_gt->poll()) {
        m_gtResult = std::move(*r);
        const Camera now = currentCamera();
        const Camera& then = m_gt->camera();
        if (now.eye == then.eye && now.target == then.target && now.width == then.width &&
            now.height == then.height && m_options.ssao &&
            m_options.ssao->radius == m_gt->radius()) {
            m_gtError = aoError(m_renderer->readAo(), *m_gtResult);
            // The heat map on 0..0.5, as ao eval's contact sheet; rows bottom first for GL.
            const Image& heat = m_gtError->heat;
            const int W = heat.width(), H = heat.height();
            if (m_gtHeat.width() != W || m_gtHeat.height() != H)
                m_gtHeat = gpu::Texture2D(GL_R32F, W, H);
            for (int y = 0; y < H; ++y)
                glTextureSubImage2D(m_gtHeat.id(), 0, 0, H - 1 - y, W, 1, GL_RED, GL_FLOAT,
                                    heat.data() + std::size_t(y) * std::size_t(W));
        } else {
            m_gtError.reset(); // another view or radius: "trace again" to compare
        }
    }
    if (!m_gt->error().empty()) {
        fail("ground truth: " + m_gt->error());
        m_gt.reset();
    }
}

void Viewer::writeStats(const fs::path& path) {
    const Camera c = currentCamera();
    int wx = 0, wy = 0, ww = 0, wh = 0;
    glfwGetWindowPos(m_context->window(), &wx, &wy);
    glfwGetWindowSize(m_context->window(), &ww, &wh);
    json passes = json::object();
    double total = 0;
    for (const auto& t : m_renderer->passTimes()) {
        passes[t.name] = t.ms;
        if (t.depth == 0) total += t.ms;
    }
    const render::AdaptationState a = m_renderer->adaptation();
    json j = {{"frame", m_frame},
              {"scene", m_sceneName},
              {"width", m_width},
              {"height", m_height},
              {"window", {wx, wy, ww, wh}},
              {"camera",
               {{"eye", {c.eye.x, c.eye.y, c.eye.z}},
                {"target", {c.target.x, c.target.y, c.target.z}},
                {"up", {c.up.x, c.up.y, c.up.z}},
                {"fovy", c.fovYDegrees}}},
              {"yaw", m_orbit.yawDegrees()},
              {"pitch", m_orbit.pitchDegrees()},
              {"gl_names", countGlNames()},
              {"error", m_error},
              {"warning", m_warning},
              {"shader_status", m_shaderStatus},
              {"ao", aoName()},
              {"adapted_cd_m2", a.adaptedLuminance},
              {"pass_ms", passes},
              {"frame_ms", total},
              {"window_frame_ms", m_cpuFrameMs},
              {"frames_per_second", m_cpuFrameMs > 0 ? 1000.0 / m_cpuFrameMs : 0.0},
              {"overlay_ms", m_overlayTimer.milliseconds().empty()
                                 ? 0.0
                                 : m_overlayTimer.milliseconds().front().second},
              {"resources", m_renderer->graph().resourceNames()},
              {"probe", m_probe}};
    if (m_gtError)
        j["ground_truth"] = {
            {"samples", m_gtResult->samples}, {"rmse", m_gtError->rmse}, {"bias", m_gtError->bias}};
    std::ofstream out(path);
    out << j.dump(2) << "\n";
}

void Viewer::setControl(const std::string& name, const json& v) {
    if (name == "ao") {
        const std::string method = v.get<std::string>();
        if (m_options.ssao) m_aoWhenOn = m_options.ssao;
        if (method == "none" || method == "disks" || method == "disks-gpu" ||
            method == "disks-pixel") {
            m_options.ssao.reset();
            m_options.aoGuardBand = 0;
            m_options.vertexAo.reset();
            if (method != "none") { // object-space: per vertex, one AO at a time
                render::VertexAoParams v;
                v.method =
                    parseEnum<render::VertexAoMethod>(render::kVertexAoMethodNames, method, "ao");
                // As `render --disk-max-distance auto`: an interior gets the local AO.
                v.disks.maxDistance = render::autoDiskMaxDistance(m_scene.scene, m_scene.subject,
                                                                  currentCamera().eye);
                m_options.vertexAo = v;
            }
        } else {
            render::SsaoParams p = m_options.ssao ? *m_options.ssao : *m_aoWhenOn;
            p.method = render::parseSsaoMethod(method);
            m_options.ssao = p;
            m_options.vertexAo.reset();
        }
    } else if (name == "op") {
        m_options.op = parseOperator(v.get<std::string>());
    } else if (name == "exposure") {
        if (v.is_string() && v.get<std::string>() == "auto")
            m_options.ev100.reset();
        else
            m_options.ev100 = v.get<float>();
    } else if (name == "bloom") {
        m_options.bloom = v.get<bool>();
    } else if (name == "indirect") { // per-vertex indirect light, gathered with rays
        if (v.get<bool>()) {
            render::IndirectParams p;
            p.method = render::IndirectMethod::Rays;
            m_options.indirect = m_options.indirect.value_or(p);
        } else {
            m_options.indirect.reset();
        }
    } else if (name == "adaptation") {
        m_options.adaptation = v.get<bool>();
    } else if (name == "inspect") {
        m_inspect = v.get<std::string>();
        if (m_inspect != "none") {
            const gpu::Texture2D& t = m_renderer->graph().texture(m_inspect);
            m_view = defaultInspectView(m_inspect, t.format());
        }
        return;
    } else if (name == "inspect-mode") {
        m_inspectFull = v.get<std::string>() == "full";
        return;
    } else if (name == "ui") {
        m_ui = v.get<bool>();
        return;
    } else if (name == "sun elevation" || name == "sun azimuth" || name == "turbidity") {
        if (!m_scene.sky) throw Error(fmt::format("{}: the scene is not lit by --sky", name));
        env::SkyParams p = *m_scene.sky;
        (name == "sun elevation" ? p.sunElevationDegrees
         : name == "sun azimuth" ? p.sunAzimuthDegrees
                                 : p.turbidity) = v.get<float>();
        setSky(p);
        return;
    } else {
        const render::RenderParameter& p = render::renderParameter(name);
        float* f = p.field(m_options);
        if (!f) throw Error(fmt::format("{}: its pass is off", name));
        *f = v.get<float>();
    }
    m_optionsChanged = true;
}

void Viewer::stepScript() {
    if (m_drag) { // one step of a drag per frame, through the input handlers
        Drag& d = *m_drag;
        if (d.done == 0) {
            onCursor(d.from.x, d.from.y);
            onButton(d.button, true, 0);
        }
        ++d.done;
        const glm::vec2 p = glm::mix(d.from, d.to, float(d.done) / float(d.frames));
        onCursor(p.x, p.y);
        if (d.done == d.frames) {
            onButton(d.button, false, 0);
            m_drag.reset();
        }
        return;
    }
    if (m_gtWait) {
        if (m_gt && !m_gt->done()) return;
        m_gtWait = false;
        pollGroundTruth();
    }
    if (m_wait > 0) {
        --m_wait;
        return;
    }
    if (!m_waitFile.empty()) {
        if (!fs::exists(m_waitFile)) return;
        m_waitFile.clear();
    }
    while (m_scriptPos < m_script.size()) {
        const ScriptEvent& e = m_script[m_scriptPos++];
        const json& a = e.args;
        try {
            if (e.type == "wait") {
                m_wait = a.get<int>();
                return;
            } else if (e.type == "key") {
                static const std::pair<const char*, int> names[] = {
                    {"TAB", GLFW_KEY_TAB}, {"ESCAPE", GLFW_KEY_ESCAPE}, {"F1", GLFW_KEY_F1}};
                const std::string k = a.get<std::string>();
                int code = -1;
                for (const auto& [n, c] : names)
                    if (k == n) code = c;
                if (code < 0 && k.size() == 1 && std::isalpha(static_cast<unsigned char>(k[0])))
                    code = GLFW_KEY_A + (std::toupper(static_cast<unsigned char>(k[0])) - 'A');
                if (code < 0) throw Error(fmt::format("script: unknown key '{}'", k));
                onKey(code, 0);
            } else if (e.type == "drag") {
                Drag d;
                d.from = {a["from"][0].get<float>(), a["from"][1].get<float>()};
                d.to = {a["to"][0].get<float>(), a["to"][1].get<float>()};
                const std::string b = a.value("button", "left");
                d.button = b == "left" ? 0 : b == "right" ? 1 : 2;
                d.frames = a.value("frames", 10);
                m_drag = d;
                return;
            } else if (e.type == "scroll") {
                onScroll(a.get<double>());
            } else if (e.type == "set") {
                setControl(a["name"].get<std::string>(), a["value"]);
                applyOptions();
                return; // what follows sees a frame rendered with the change
            } else if (e.type == "resize") {
                glfwSetWindowSize(m_context->window(), a[0].get<int>(), a[1].get<int>());
                return; // the next frame sees the new size
            } else if (e.type == "open" || e.type == "drop") {
                onDrop(a.get<std::string>());
                return;
            } else if (e.type == "reload-shaders") {
                onKey(GLFW_KEY_R, 0);
                return;
            } else if (e.type == "screenshot") {
                const fs::path p = a["file"].get<std::string>();
                if (a["ui"].get<bool>())
                    saveWindow(p, m_width, m_height); // drawn this frame
                else
                    screenshot(p);
            } else if (e.type == "hdr") {
                hdrCapture(a.get<std::string>());
            } else if (e.type == "ground-truth") {
                startGroundTruth(a.is_object() ? a.value("samples", m_gtSamples) : m_gtSamples);
                m_gtWait = true;
                return;
            } else if (e.type == "record") {
                m_recordPath = a.get<std::string>();
                m_recorded.clear();
            } else if (e.type == "stop") {
                if (m_recordPath) toggleRecording();
                m_playFrame = -1;
            } else if (e.type == "play") {
                m_playScene.path = loadCameraPath(a.get<std::string>());
                m_playFrames = int(m_playScene.path.size());
                m_playFrame = 0;
            } else if (e.type == "wait-file") {
                m_waitFile = a.get<std::string>();
                return;
            } else if (e.type == "stats") {
                writeStats(a.get<std::string>());
            } else if (e.type == "quit") {
                m_quit = true;
                return;
            }
        } catch (const std::exception& ex) {
            fail(fmt::format("script event {} ({}): {}", m_scriptPos - 1, e.type, ex.what()));
        }
    }
}

void Viewer::tunablePanel() {
    // The operator and the exposure.
    const std::vector<std::string> ops = operatorNames(true);
    const std::string current(operatorName(m_options.op));
    if (ImGui::BeginCombo("operator", current.c_str())) {
        for (const std::string& n : ops)
            if (ImGui::Selectable(n.c_str(), n == current)) setControl("op", n);
        ImGui::EndCombo();
    }
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s", std::string(operatorInfo(m_options.op).summary).c_str());
    bool autoExposure = !m_options.ev100;
    if (ImGui::Checkbox("auto exposure", &autoExposure))
        setControl("exposure", autoExposure ? json("auto") : json(m_renderer->adaptation().ev100));
    if (m_options.ev100) {
        float ev = *m_options.ev100;
        if (ImGui::SliderFloat("EV100", &ev, -6.0f, 20.0f, "%.1f")) setControl("exposure", ev);
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("Manual exposure: EV100 of the luminance mapped to middle grey");
    }
    bool adapt = m_options.adaptation;
    if (ImGui::Checkbox("eye adaptation", &adapt)) setControl("adaptation", adapt);
    bool bloom = m_options.bloom;
    if (ImGui::Checkbox("bloom", &bloom)) setControl("bloom", bloom);
    bool indirect = m_options.indirect.has_value();
    if (ImGui::Checkbox("indirect light", &indirect)) setControl("indirect", indirect);
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("One bounce of the lights per vertex, gathered with rays, every "
                          "light shadowed (--indirect rays; start with --indirect disks for "
                          "the disks): only as fine as the mesh");
    // AO method and quality.
    const char* methods[] = {"none", "crytek", "hemisphere", "hbao",
                             "gtao", "disks",  "disks-gpu",  "disks-pixel"};
    const std::string ao = aoName();
    if (ImGui::BeginCombo("AO", ao.c_str())) {
        for (const char* m : methods)
            if (ImGui::Selectable(m, ao == m)) setControl("ao", m);
        ImGui::EndCombo();
    }
    if (m_options.ssao) {
        static const char* qualities[] = {"low", "medium", "high", "ultra"};
        if (ImGui::Combo("AO quality", &m_aoQuality, qualities, 4)) {
            m_options.ssao->applyQuality(render::SsaoQuality(m_aoQuality));
            m_optionsChanged = true;
        }
    }
    // Every tunable, from the list the CLI's options come from.
    std::string_view pass;
    for (const render::RenderParameter& p : render::renderParameters()) {
        float* f = p.field(m_options);
        if (!f) continue;
        if (p.pass != pass) {
            pass = p.pass;
            ImGui::Separator();
            ImGui::TextDisabled("%s", std::string(pass).c_str());
        }
        const std::string label(p.name);
        // Clamped, also when a value is typed (Ctrl+click): the range is the parameter's.
        ImGuiSliderFlags flags = ImGuiSliderFlags_AlwaysClamp;
        if (p.logarithmic) flags |= ImGuiSliderFlags_Logarithmic;
        if (ImGui::SliderFloat(label.c_str(), f, float(p.min), float(p.max), "%.3g", flags))
            m_optionsChanged = true;
        if (ImGui::IsItemHovered())
            ImGui::SetTooltip("%s\n%s%s%s  (%s)", std::string(p.help).c_str(),
                              p.unit.empty() ? "" : "unit: ", std::string(p.unit).c_str(),
                              p.unit.empty() ? "" : "\n", std::string(p.option).c_str());
    }
}

void Viewer::setSky(const env::SkyParams& p) {
    p.validate();
    env::SkyLighting sky = env::skyLighting(p, m_scene.skyRotationDegrees);
    sky.environment.backgroundRoughness = m_scene.scene.environment->backgroundRoughness;
    m_renderer->updateSky(sky.environment, sky.sun);
    // The scene follows too, so that a later rebuild (a resize, an option) keeps this sky.
    m_scene.scene.environment = sky.environment;
    for (Light& l : m_scene.scene.lights)
        if (l.type == Light::Type::Directional) {
            l.direction = glm::normalize(sky.sun.direction);
            l.intensity = sky.sun.intensity;
            l.colour = sky.sun.colour;
            break;
        }
    m_scene.sky = p;
}

void Viewer::histogramPanel() {
    const std::vector<std::uint32_t> bins = m_renderer->luminanceHistogram();
    int lo = -1, hi = -1;
    for (int i = 0; i < int(bins.size()); ++i)
        if (bins[std::size_t(i)]) {
            if (lo < 0) lo = i;
            hi = i;
        }
    if (lo < 0) {
        ImGui::TextUnformatted("no lit pixels");
        return;
    }
    lo = std::max(0, lo - 4);
    hi = std::min(int(bins.size()) - 1, hi + 4);
    const int n = hi - lo + 1;
    std::vector<float> counts(static_cast<std::size_t>(n)), curve(static_cast<std::size_t>(n));
    // The curve as the GPU applies it this frame: the renderer's settings, the eye's state.
    ToneMapSettings ts = m_renderer->toneMapSettings();
    const render::AdaptationState a = m_renderer->adaptation();
    const render::LuminanceResult lum = m_renderer->luminance();
    ts.frame = glsl::FrameLuminance{a.adaptedLuminance, lum.lowLuminance, lum.highLuminance,
                                    lum.maxLuminance};
    const glsl::GlobalCurve c = *globalCurve(m_options.op, ts);
    const glsl::GlobalExposure e = glsl::exposureScale(c, *ts.frame);
    auto log2L = [&](float bin) {
        return render::kLuminanceHistogramLog2Min + bin * render::kLuminanceBinStops;
    };
    for (int i = 0; i < n; ++i) {
        counts[std::size_t(i)] = float(bins[std::size_t(lo + i)]);
        const float L = std::exp2(log2L(float(lo + i) + 0.5f));
        const glm::vec3 d = glsl::globalToneMap(c.op, glm::vec3(L), e.scale, c.saturation,
                                                e.whiteSq, e.lwMax, c.bias, e.ldScale);
        curve[std::size_t(i)] = glsl::srgbOetf(d.y); // the display code, 0..1
    }
    ImGui::PlotHistogram("pixels", counts.data(), n, 0, nullptr, 0.0f, FLT_MAX, ImVec2(0, 70));
    ImGui::PlotLines("display", curve.data(), n, 0, nullptr, 0.0f, 1.0f, ImVec2(0, 70));
    ImGui::Text("%.3g .. %.3g cd/m², %.2f-stop bins", double(std::exp2(log2L(float(lo)))),
                double(std::exp2(log2L(float(hi + 1)))), double(render::kLuminanceBinStops));
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("The histogram of the frame's log2 luminance (the luminance pass's), "
                          "and under it the display value the current curve and exposure give "
                          "each bin");
}

void Viewer::skyPanel() {
    env::SkyParams p = *m_scene.sky;
    bool changed = false;
    ImGui::SliderFloat("sun elevation", &p.sunElevationDegrees, 0.0f, 90.0f, "%.1f°");
    changed |= ImGui::IsItemDeactivatedAfterEdit(); // re-prefiltering takes a moment
    ImGui::SliderFloat("sun azimuth", &p.sunAzimuthDegrees, 0.0f, 360.0f, "%.0f°");
    changed |= ImGui::IsItemDeactivatedAfterEdit();
    ImGui::SliderFloat("turbidity", &p.turbidity, 1.7f, 10.0f, "%.1f");
    changed |= ImGui::IsItemDeactivatedAfterEdit();
    if (ImGui::IsItemHovered())
        ImGui::SetTooltip("Preetham et al. 1999: 1.7 a clear sky .. 10 haze");
    if (changed) {
        try {
            setSky(p);
        } catch (const std::exception& e) {
            fail(e.what());
        }
    } else {
        *m_scene.sky = p; // the slider shows where it is while dragged
    }
}

void Viewer::inspectorPanel() {
    const auto& g = m_renderer->graph();
    if (ImGui::BeginCombo("resource", m_inspect.c_str())) {
        if (ImGui::Selectable("none", m_inspect == "none")) m_inspect = "none";
        for (const std::string& n : g.resourceNames()) {
            try {
                (void)g.texture(n); // buffers are not pictures
            } catch (const Error&) {
                continue;
            }
            if (ImGui::Selectable(n.c_str(), n == m_inspect)) setControl("inspect", n);
        }
        ImGui::EndCombo();
    }
    if (m_inspect == "none") return;
    int mode = int(m_view.mode);
    if (ImGui::Combo("mode", &mode, kInspectModeNames, IM_ARRAYSIZE(kInspectModeNames)))
        m_view.mode = InspectMode(mode);
    ImGui::SliderInt("channel", &m_view.channel, 0, 3);
    ImGui::DragFloatRange2("range", &m_view.lo, &m_view.hi, 0.01f, -10.0f, 1e4f);
    if (m_view.mode == InspectMode::FalseColour)
        ImGui::Text("false colour: 10^%.1f .. 10^%.1f cd/m² (blue → red)", m_view.lo, m_view.hi);
    ImGui::Checkbox("full window (I)", &m_inspectFull);
    ImGui::TextUnformatted(m_probe.c_str());
}

void Viewer::groundTruthPanel() {
    if (ImGui::Button("trace again")) startGroundTruth(m_gtSamples);
    if (m_gt && !m_gt->done()) {
        ImGui::SameLine();
        ImGui::Text("tracing … %d/%d rays", m_gtResult ? m_gtResult->samples : 0,
                    m_gt->targetSamples());
    }
    if (m_gtResult)
        ImGui::Text("Embree: %d rays/px, %.2f s, %.1f Mrays/s", m_gtResult->samples,
                    m_gtResult->seconds, m_gtResult->mraysPerSecond);
    if (m_gtError) {
        ImGui::Text("SSAO: RMSE %.4f  bias %+.4f", m_gtError->rmse, m_gtError->bias);
        const float w = ImGui::GetContentRegionAvail().x;
        const float h = w * float(m_gtHeat.height()) / float(std::max(m_gtHeat.width(), 1));
        ImGui::TextUnformatted("|SSAO - reference| on 0 .. 0.5:");
        if (m_heatShown)
            ImGui::Image(ImTextureID(std::intptr_t(m_heatShown->id())), ImVec2(w, h), ImVec2(0, 1),
                         ImVec2(1, 0));
    } else if (m_gtResult) {
        ImGui::TextUnformatted("the camera moved: trace again to compare");
    }
}

void Viewer::drawPanels() {
    if (ImGui::BeginMainMenuBar()) {
        if (ImGui::BeginMenu("File")) {
            static char path[1024] = "";
            ImGui::InputText("##open", path, sizeof(path));
            ImGui::SameLine();
            if (ImGui::MenuItem("Open")) open(path, false);
            if (ImGui::MenuItem("Screenshot", "P")) screenshot(capturePath("chiaro-view", ".png"));
            if (ImGui::MenuItem("HDR capture (cd/m²)", "X"))
                hdrCapture(capturePath("chiaro-view", ".exr"));
            if (ImGui::MenuItem(m_recordPath ? "Stop recording" : "Record camera path", "K"))
                toggleRecording();
            if (ImGui::MenuItem("Reload shaders", "R")) onKey(GLFW_KEY_R, 0);
            if (ImGui::MenuItem("Quit", "Esc")) m_quit = true;
            ImGui::EndMenu();
        }
        if (ImGui::BeginMenu("View")) {
            if (ImGui::MenuItem("Hide panels", "H")) m_ui = false;
            if (ImGui::MenuItem("V-sync", "V", m_vsync)) onKey(GLFW_KEY_V, 0);
            if (ImGui::MenuItem("Frame the scene", "F")) onKey(GLFW_KEY_F, 0);
            if (ImGui::MenuItem("Fly camera", "Tab", m_orbit.flying())) onKey(GLFW_KEY_TAB, 0);
            for (std::size_t i = 0; i < m_scene.scene.cameras.size(); ++i)
                if (ImGui::MenuItem(fmt::format("scene camera {}", i).c_str())) {
                    m_exact = m_scene.scene.cameras[i];
                    m_orbit.reset(*m_exact);
                    m_cameraIndex = int(i);
                    m_cut = true;
                }
            ImGui::EndMenu();
        }
        ImGui::Text("  %s  %dx%d", m_sceneName.c_str(), m_width, m_height);
        ImGui::EndMainMenuBar();
    }
    // The layout: controls on the left, measurements on the right, pictures (ground truth,
    // the inspected resource) at the bottom between them.
    constexpr float kLeftWidth = 440.0f;
    ImGui::SetNextWindowPos(ImVec2(8, 28), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSizeConstraints(ImVec2(kLeftWidth, 0),
                                        ImVec2(kLeftWidth, float(m_height) - 36));
    ImGui::SetNextWindowBgAlpha(0.85f);
    ImGui::Begin("chiaro", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    ImGui::PushItemWidth(-190.0f); // room for the labels
    if (!m_error.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.4f, 0.35f, 1.0f));
        ImGui::TextWrapped("%s", m_error.c_str());
        ImGui::PopStyleColor();
        if (ImGui::SmallButton("dismiss")) m_error.clear();
    }
    if (!m_warning.empty()) {
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.8f, 0.3f, 1.0f));
        ImGui::TextWrapped("%s", m_warning.c_str());
        ImGui::PopStyleColor();
    }
    if (!m_shaderStatus.empty()) ImGui::TextWrapped("%s", m_shaderStatus.c_str());
    if (ImGui::CollapsingHeader("Tone mapping, exposure, passes", ImGuiTreeNodeFlags_DefaultOpen))
        tunablePanel();
    if (m_scene.sky && ImGui::CollapsingHeader("Sky (Preetham)")) skyPanel();
    if (ImGui::CollapsingHeader("Inspector")) inspectorPanel();
    if (ImGui::CollapsingHeader("Ground truth AO")) {
        ImGui::SliderInt("rays per pixel", &m_gtSamples, 16, 4096, "%d",
                         ImGuiSliderFlags_Logarithmic);
        if (ImGui::Button("ray-trace this view (G)")) startGroundTruth(m_gtSamples);
    }
    ImGui::PopItemWidth();
    ImGui::End();
    // What the frame measures, in a window of its own on the right: the eye, the histogram
    // under the curve, the GPU's time.
    const float mw = std::min(400.0f, float(m_width) * 0.32f);
    ImGui::SetNextWindowPos(ImVec2(float(m_width) - mw - 8, 28), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSizeConstraints(ImVec2(mw, 0), ImVec2(mw, float(m_height) - 36));
    ImGui::SetNextWindowBgAlpha(0.85f);
    ImGui::Begin("frame", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    ImGui::PushItemWidth(-110.0f);
    if (ImGui::CollapsingHeader("Eye adaptation", ImGuiTreeNodeFlags_DefaultOpen)) {
        const render::AdaptationState a = m_renderer->adaptation();
        ImGui::Text("adapted %.3g cd/m²  measured %.3g cd/m²  EV100 %.1f", a.adaptedLuminance,
                    a.targetLuminance, a.ev100);
        std::vector<float> ad(m_adapted.begin(), m_adapted.end()),
            tg(m_target.begin(), m_target.end());
        float lo = 1e30f, hi = -1e30f;
        for (float v : ad) lo = std::min(lo, v), hi = std::max(hi, v);
        for (float v : tg) lo = std::min(lo, v), hi = std::max(hi, v);
        if (!ad.empty()) {
            ImGui::PlotLines("adapted log10", ad.data(), int(ad.size()), 0, nullptr, lo - 0.1f,
                             hi + 0.1f, ImVec2(0, 50));
            ImGui::PlotLines("measured log10", tg.data(), int(tg.size()), 0, nullptr, lo - 0.1f,
                             hi + 0.1f, ImVec2(0, 50));
        }
    }
    if (ImGui::CollapsingHeader("GPU time", ImGuiTreeNodeFlags_DefaultOpen)) {
        double total = 0;
        if (ImGui::BeginTable("passes", 2, ImGuiTableFlags_RowBg)) {
            for (const auto& t : m_renderer->passTimes()) {
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::Text("%*s%s", 2 * t.depth, "", t.name.c_str());
                ImGui::TableNextColumn();
                ImGui::Text("%8.3f ms", t.ms);
                if (t.depth == 0) total += t.ms;
            }
            ImGui::EndTable();
        }
        std::vector<float> ms(m_frameMs.begin(), m_frameMs.end());
        ImGui::Text("GPU %.2f ms/frame, window %.1f frames/s", total, ImGui::GetIO().Framerate);
        if (!ms.empty())
            ImGui::PlotLines("frame ms", ms.data(), int(ms.size()), 0, nullptr, 0.0f, FLT_MAX,
                             ImVec2(0, 50));
    }
    if (ImGui::CollapsingHeader("Histogram and tone curve", ImGuiTreeNodeFlags_DefaultOpen))
        histogramPanel();
    ImGui::PopItemWidth();
    ImGui::End();
    const float middle = std::max(0.0f, float(m_width) - kLeftWidth - mw - 32);
    if (m_gt) { // its own window, bottom left of the middle, while a trace or its result is
        const float w = std::clamp(middle * 0.7f, 300.0f, 420.0f);
        ImGui::SetNextWindowPos(ImVec2(kLeftWidth + 16, float(m_height) - 8), ImGuiCond_Always,
                                ImVec2(0, 1));
        ImGui::SetNextWindowSize(ImVec2(w, 0), ImGuiCond_Always);
        ImGui::SetNextWindowBgAlpha(0.85f);
        bool open = true;
        ImGui::Begin("Ground truth AO", &open, ImGuiWindowFlags_NoSavedSettings);
        groundTruthPanel();
        ImGui::End();
        if (!open) {
            m_gt.reset();
            m_gtResult.reset();
            m_gtError.reset();
        }
    }
    // Picture-in-picture of the inspected resource, bottom right of the middle.
    if (m_inspect != "none" && !m_inspectFull && m_inspected) {
        const float w = std::clamp(middle * 0.5f - 16, 200.0f, float(m_width) * 0.3f);
        const float h = w * float(m_inspected->height()) / float(std::max(m_inspected->width(), 1));
        ImGui::SetNextWindowPos(ImVec2(float(m_width) - mw - 16, float(m_height) - 8),
                                ImGuiCond_Always, ImVec2(1, 1));
        ImGui::Begin(m_inspect.c_str(), nullptr,
                     ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoSavedSettings);
        ImGui::Image(ImTextureID(std::intptr_t(m_inspected->id())), ImVec2(w, h), ImVec2(0, 1),
                     ImVec2(1, 0));
        ImGui::End();
    }
}

void Viewer::frame(float dt) {
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(m_context->window(), &fw, &fh);
    if (fw > 0 && fh > 0 && (fw != m_width || fh != m_height) &&
        (fw != m_failedWidth || fh != m_failedHeight)) {
        if (!rebuild(fw, fh)) { // too large for the GPU: keep the frame, try no more at that size
            m_failedWidth = fw;
            m_failedHeight = fh;
        }
    }
    applyOptions();
    // Fly keys (held).
    GLFWwindow* w = m_context->window();
    if (!ImGui::GetIO().WantCaptureKeyboard) {
        const float step = m_orbit.speed * dt * (glfwGetKey(w, GLFW_KEY_LEFT_SHIFT) ? 5.0f : 1.0f);
        const float f = float(glfwGetKey(w, GLFW_KEY_W) - glfwGetKey(w, GLFW_KEY_S));
        const float r = float(glfwGetKey(w, GLFW_KEY_D) - glfwGetKey(w, GLFW_KEY_A));
        const float u = float(glfwGetKey(w, GLFW_KEY_E) - glfwGetKey(w, GLFW_KEY_Q));
        if (f != 0 || r != 0 || u != 0) {
            if (m_exact) {
                m_orbit.reset(currentCamera());
                m_exact.reset();
            }
            m_orbit.fly(f * step, r * step, u * step);
        }
    }
    const Camera camera = currentCamera();
    m_renderer->render(camera, dt, m_cut);
    m_cut = false;
    m_context->check("rendering a frame");
    if (m_recordPath && (m_recorded.empty() || m_recorded.back().first != camera.eye ||
                         m_recorded.back().second != camera.target))
        m_recorded.emplace_back(camera.eye, camera.target);
    if (m_playFrame >= 0 && ++m_playFrame >= m_playFrames) m_playFrame = -1;
    // Plots.
    const render::AdaptationState a = m_renderer->adaptation();
    auto push = [](std::deque<float>& q, float v) {
        q.push_back(v);
        if (q.size() > kPlotFrames) q.pop_front();
    };
    push(m_adapted, std::log10(std::max(a.adaptedLuminance, 1e-6f)));
    push(m_target, std::log10(std::max(a.targetLuminance, 1e-6f)));
    double total = 0;
    for (const auto& t : m_renderer->passTimes())
        if (t.depth == 0) total += t.ms;
    push(m_frameMs, float(total));
    // What the window shows: the frame, or the inspected resource over all of it.
    const auto& g = m_renderer->graph();
    m_inspected = nullptr;
    if (m_inspect != "none") {
        try {
            const gpu::Texture2D& t = g.texture(m_inspect);
            const render::HdrTarget& hdr = m_renderer->hdrTarget();
            const bool decode = m_inspect == "hdr" && hdr.needsBlock();
            m_inspected = decode ? &m_inspector->draw(t, m_view, hdr, g.buffer("hdr.block"))
                                 : &m_inspector->draw(t, m_view);
            // The probe: the texel under the cursor, through the same mapping the full-window
            // view uses (a padded target shows its frame, anything else all of itself).
            const glm::ivec4 r = frameRegion(t);
            const int px = r.x + int(float(m_mouseX) * float(r.z - r.x) / float(m_width));
            const int py =
                r.y + int(float(m_height - 1 - m_mouseY) * float(r.w - r.y) / float(m_height));
            m_probe = fmt::format(
                "({}, {}) {}", int(m_mouseX), int(m_mouseY),
                describeProbe(m_inspect, t.format(),
                              decode ? Inspector::probe(t, px, py, hdr, m_renderer->preExposure())
                                     : Inspector::probe(t, px, py),
                              m_view));
        } catch (const std::exception& e) {
            m_inspect = "none";
            fail(fmt::format("inspector: {}", e.what()));
        }
    }
    m_heatShown = nullptr;
    if (m_gtError && m_gtHeat) {
        InspectView heat;
        heat.mode = InspectMode::Heat;
        heat.hi = 0.5f;
        m_heatShown = &m_heatInspector->draw(m_gtHeat, heat);
    }
    const gpu::Texture2D& shown =
        m_inspected && m_inspectFull ? *m_inspected : g.texture("display");
    glNamedFramebufferTexture(m_blit->id(), GL_COLOR_ATTACHMENT0, shown.id(), 0);
    const glm::ivec4 r = frameRegion(shown);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glViewport(0, 0, m_width, m_height);
    glDisable(GL_FRAMEBUFFER_SRGB); // the display target holds sRGB codes already
    glBlitNamedFramebuffer(m_blit->id(), 0, r.x, r.y, r.z, r.w, 0, 0, m_width, m_height,
                           GL_COLOR_BUFFER_BIT,
                           r.z - r.x == m_width && r.w - r.y == m_height ? GL_NEAREST : GL_LINEAR);
    // Detached: the framebuffer must not keep a texture alive past a rebuild.
    glNamedFramebufferTexture(m_blit->id(), GL_COLOR_ATTACHMENT0, 0, 0);
}

glm::ivec4 Viewer::frameRegion(const gpu::Texture2D& t) const {
    // A target of the padded G-buffer's size (the frame plus the guard band on every side,
    // at any divisor) shows the frame's part; any other (the shadow map, a lookup table, a
    // half-resolution AO of another size) is shown whole.
    const int g = m_renderer->options().aoGuardBand;
    const int pw = m_width + 2 * g, ph = m_height + 2 * g;
    for (int divisor : {1, 2}) {
        const int w = (pw + divisor - 1) / divisor, h = (ph + divisor - 1) / divisor;
        if (t.width() == w && t.height() == h) {
            const int b = g / divisor;
            return {b, b, t.width() - b, t.height() - b};
        }
    }
    return {0, 0, t.width(), t.height()};
}

int Viewer::run(const std::string& scene) {
    m_context = std::make_unique<gpu::GlfwContext>(m_opt.width, m_opt.height, "chiaro view",
                                                   m_opt.visible, /*debug=*/false);
    GLFWwindow* w = m_context->window();
    glfwSetWindowPos(w, 0, 0);
    glfwSetWindowUserPointer(w, this);
    glfwSwapInterval(m_vsync ? 1 : 0);
    // Ours first: ImGui's backend chains to them and tells us whether it wants the input.
    glfwSetKeyCallback(w, [](GLFWwindow* win, int key, int, int action, int mods) {
        if (action == GLFW_PRESS && !ImGui::GetIO().WantCaptureKeyboard)
            guarded(win, [&](Viewer& v) { v.onKey(key, mods); });
    });
    glfwSetMouseButtonCallback(w, [](GLFWwindow* win, int button, int action, int mods) {
        if (action == GLFW_PRESS && ImGui::GetIO().WantCaptureMouse) return;
        guarded(win, [&](Viewer& v) { v.onButton(button, action == GLFW_PRESS, mods); });
    });
    glfwSetCursorPosCallback(w, [](GLFWwindow* win, double x, double y) {
        guarded(win, [&](Viewer& v) { v.onCursor(x, y); });
    });
    glfwSetScrollCallback(w, [](GLFWwindow* win, double, double dy) {
        if (!ImGui::GetIO().WantCaptureMouse) guarded(win, [&](Viewer& v) { v.onScroll(dy); });
    });
    glfwSetDropCallback(w, [](GLFWwindow* win, int count, const char** paths) {
        if (count > 0) guarded(win, [&](Viewer& v) { v.onDrop(paths[0]); });
    });
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr; // no imgui.ini beside the user's files
    ImGui::StyleColorsDark();
    ImGui_ImplGlfw_InitForOpenGL(w, true);
    ImGui_ImplOpenGL3_Init("#version 450 core");
    // An explicit --shader-dir compiles from that folder from the start; otherwise the
    // embedded shaders run until R asks for the source tree's.
    if (!m_opt.shaderDirectory.empty() && m_opt.shaderDirectoryFromStart)
        m_shaderDirectory.emplace(m_opt.shaderDirectory);
    m_inspector = std::make_unique<Inspector>();
    m_blit.emplace();
    m_heatInspector = std::make_unique<Inspector>();
    glfwGetFramebufferSize(w, &m_width, &m_height);
    open(scene, true);
    if (!m_opt.script.empty()) m_script = loadScript(m_opt.script);
    const bool scripted = !m_opt.script.empty() || m_opt.frames > 0;
    auto last = std::chrono::steady_clock::now();
    while (!m_quit && !glfwWindowShouldClose(w)) {
        glfwPollEvents();
        const auto now = std::chrono::steady_clock::now();
        // Scripted runs advance 1/60 s a frame, whatever the machine: the same script gives
        // the same eye adaptation on llvmpipe and on a GPU.
        const float dt = scripted
                             ? 1.0f / 60.0f
                             : std::min(0.1f, std::chrono::duration<float>(now - last).count());
        const double frameMs = std::chrono::duration<double, std::milli>(now - last).count();
        m_cpuFrameMs = m_frame < 2 ? frameMs : 0.9 * m_cpuFrameMs + 0.1 * frameMs;
        last = now;
        try { // nothing the user does ends the session: the error shows in the window
            pollGroundTruth();
            frame(dt);
        } catch (const std::exception& e) {
            fail(e.what());
        }
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        ImGui::NewFrame();
        try {
            if (m_ui) drawPanels();
        } catch (const std::exception& e) {
            ImGui::ErrorCheckEndFrameRecover(nullptr); // close what the panel left open
            fail(e.what());
        }
        ImGui::Render();
        {
            gpu::ScopedGpuTimer t(m_overlayTimer, "overlay");
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        }
        m_overlayTimer.endFrame();
        ++m_frame;
        try {
            stepScript(); // after drawing: a screenshot with "ui" reads this back buffer
        } catch (const std::exception& e) {
            fail(e.what());
        }
        if (m_opt.frames > 0 && m_frame >= std::uint64_t(m_opt.frames) &&
            m_scriptPos >= m_script.size())
            m_quit = true;
        if (m_scriptPos >= m_script.size() && !m_script.empty() && !m_drag && m_wait == 0 &&
            !m_gtWait && m_waitFile.empty() && m_opt.frames == 0)
            m_quit = true; // a script's end is the end of a scripted session
        m_context->swapBuffers();
    }
    // --screenshot: the last frame, however the session ended (frames, script, window).
    if (!m_opt.screenshot.empty()) {
        try {
            writeEncoded(m_opt.screenshot, m_renderer->readDisplay());
            m_log.info("view: wrote {}", m_opt.screenshot.string());
        } catch (const std::exception& e) {
            throw IoError(m_opt.screenshot, e.what());
        }
    }
    return 0;
}

} // namespace

int runViewer(const ViewerOptions& options, const std::string& scene, const SceneLoader& loader,
              const Logger& log) {
    Viewer v(options, loader, log);
    return v.run(scene);
}

} // namespace chiaro::viewer
