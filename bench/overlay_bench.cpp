// The viewer's ImGui overlay without a window: Dear ImGui's OpenGL 3 backend (the viewer's,
// loading GL through libepoxy) draws a panel set like the viewer's — two windows, a menu
// bar, 14 sliders, combos, two 240-point plots, a 12-row timer table, a picture-in-picture
// image — into a 1920×1080 RGBA8 target on a headless EGL context, and GL timer queries
// time it, and so does the wall clock between glFinish calls (llvmpipe rasterises at the
// flush, so its timer queries miss most of the work; on a GPU the two agree, the wall clock
// adding the submission). In the same run, a blit of a 1080p RGBA8 frame (what the viewer does to
// show the frame) gives a memory-bound reference. Goal (the viewer issue): under 1 ms on an
// H100-class GPU. Usage: overlay_bench [frames=200]
#include "chiaro/gpu/context.h"
#include "chiaro/gpu/gl.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <imgui.h>
#include <imgui_impl_opengl3.h>
#include <string>
#include <vector>

using namespace chiaro;

namespace {

void panels(const gpu::Texture2D& picture, std::vector<float>& a, std::vector<float>& b,
            int frame) {
    if (ImGui::BeginMainMenuBar()) {
        if (ImGui::BeginMenu("File")) ImGui::EndMenu();
        if (ImGui::BeginMenu("View")) ImGui::EndMenu();
        ImGui::Text("  builtin  1920x1080");
        ImGui::EndMainMenuBar();
    }
    ImGui::SetNextWindowPos(ImVec2(8, 28));
    ImGui::SetNextWindowSize(ImVec2(440, 980));
    ImGui::Begin("chiaro");
    static float values[14] = {0.5f, 0.0f, 0.1f, 0.4f, 4.0f, 0.18f, 0.04f, 4.0f, 0.5f, 8.0f};
    static int combo = 0;
    static bool checks[4] = {true, true, true, false};
    const char* items[] = {"reinhard", "aces", "agx", "hable"};
    ImGui::Combo("operator", &combo, items, 4);
    for (int i = 0; i < 4; ++i)
        ImGui::Checkbox(("option " + std::to_string(i)).c_str(), &checks[i]);
    ImGui::Combo("AO", &combo, items, 4);
    for (int i = 0; i < 14; ++i)
        ImGui::SliderFloat(("tunable " + std::to_string(i)).c_str(), &values[i], 0.0f, 10.0f);
    a[std::size_t(frame) % a.size()] = std::sin(float(frame) * 0.1f);
    b[std::size_t(frame) % b.size()] = std::cos(float(frame) * 0.07f);
    ImGui::Text("adapted 61.2 cd/m2  measured 57.6 cd/m2  EV100 8.9");
    ImGui::PlotLines("adapted", a.data(), int(a.size()), 0, nullptr, -1, 1, ImVec2(0, 50));
    ImGui::PlotLines("measured", b.data(), int(b.size()), 0, nullptr, -1, 1, ImVec2(0, 50));
    if (ImGui::BeginTable("passes", 2, ImGuiTableFlags_RowBg)) {
        for (int i = 0; i < 12; ++i) {
            ImGui::TableNextRow();
            ImGui::TableNextColumn();
            ImGui::Text("pass %d", i);
            ImGui::TableNextColumn();
            ImGui::Text("%8.3f ms", 0.1 * i + 0.01 * (frame % 7));
        }
        ImGui::EndTable();
    }
    ImGui::PlotLines("frame ms", b.data(), int(b.size()), 0, nullptr, -1, 1, ImVec2(0, 50));
    ImGui::End();
    ImGui::SetNextWindowPos(ImVec2(1300, 700));
    ImGui::Begin("hdr", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    ImGui::Image(ImTextureID(std::intptr_t(picture.id())), ImVec2(576, 324), ImVec2(0, 1),
                 ImVec2(1, 0));
    ImGui::End();
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

} // namespace

int main(int argc, char** argv) {
    const int frames = argc > 1 ? std::max(10, std::atoi(argv[1])) : 200;
    const int W = 1920, H = 1080;
    gpu::EglContext context;
    std::printf("GPU: %s (%s)\n", context.info().renderer.c_str(), context.info().version.c_str());
    const gpu::Texture2D target(GL_RGBA8, W, H), frame(GL_RGBA8, W, H), picture(GL_RGBA8, W, H);
    const gpu::Framebuffer fbo, source;
    glNamedFramebufferTexture(fbo.id(), GL_COLOR_ATTACHMENT0, target.id(), 0);
    glNamedFramebufferTexture(source.id(), GL_COLOR_ATTACHMENT0, frame.id(), 0);
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = ImVec2(float(W), float(H));
    ImGui::StyleColorsDark();
    ImGui_ImplOpenGL3_Init("#version 450 core");
    std::vector<float> a(240, 0.0f), b(240, 0.0f);
    gpu::GpuTimers timers;
    std::vector<double> overlay, blit, overlayWall, blitWall;
    using Clock = std::chrono::steady_clock;
    auto ms = [](Clock::time_point a, Clock::time_point b) {
        return std::chrono::duration<double, std::milli>(b - a).count();
    };
    int vertices = 0, lists = 0;
    for (int f = 0; f < frames + gpu::GpuTimers::kLatency; ++f) {
        io.DeltaTime = 1.0f / 60.0f;
        ImGui_ImplOpenGL3_NewFrame();
        ImGui::NewFrame();
        panels(picture, a, b, f);
        ImGui::Render();
        glBindFramebuffer(GL_FRAMEBUFFER, fbo.id());
        glFinish();
        const auto t0 = Clock::now();
        {
            gpu::ScopedGpuTimer t(timers, "blit");
            glBlitNamedFramebuffer(source.id(), fbo.id(), 0, 0, W, H, 0, 0, W, H,
                                   GL_COLOR_BUFFER_BIT, GL_NEAREST);
        }
        glFinish();
        const auto t1 = Clock::now();
        {
            gpu::ScopedGpuTimer t(timers, "overlay");
            ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        }
        glFinish();
        const auto t2 = Clock::now();
        timers.endFrame();
        vertices = ImGui::GetDrawData()->TotalVtxCount;
        lists = ImGui::GetDrawData()->CmdListsCount;
        if (f >= gpu::GpuTimers::kLatency) {
            for (const auto& [name, t] : timers.milliseconds())
                (name == "overlay" ? overlay : blit).push_back(t);
            blitWall.push_back(ms(t0, t1));
            overlayWall.push_back(ms(t1, t2));
        }
    }
    context.check("the overlay");
    const double o = median(overlay), bl = median(blit), ow = median(overlayWall),
                 bw = median(blitWall);
    std::printf("overlay %dx%d: %d draw lists, %d vertices, medians over %d frames:\n", W, H, lists,
                vertices, frames);
    std::printf("  overlay  GPU timer %.4f ms   wall (glFinish to glFinish) %.4f ms\n", o, ow);
    std::printf("  blit of a %dx%d RGBA8 frame (memory-bound reference): GPU timer %.4f ms   "
                "wall %.4f ms\n",
                W, H, bl, bw);
    std::printf("  overlay / blit (wall) = %.2f; goal: overlay < 1 ms on an H100-class GPU\n",
                bw > 0 ? ow / bw : 0.0);
    ImGui_ImplOpenGL3_Shutdown();
    ImGui::DestroyContext();
    return 0;
}
