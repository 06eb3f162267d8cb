// The viewer's GUI cost: Dear ImGui's demo window (ImGui::ShowDemoWindow, at its default place
// and size: about 550 x 680 pixels of text, widgets and a translucent background) drawn by
// apps::ImGuiRenderer over a 1280 x 720 RGBA8 frame, headless, at 1 and 2 threads. Reports ms
// per GUI frame, the draw calls and pixels shaded, and `crc`, a hash of the pixels one render
// gives over a fixed background, so that a faster renderer can show it draws the same bytes.
// Built with the viewer only (it needs ImGui). Release builds only.
#include <benchmark/benchmark.h>

#include <cstdint>

#include <glm/vec4.hpp>
#include <imgui.h>

#include "apps/imgui_renderer.hpp"
#include "raster/surface.hpp"

using namespace tessera;

namespace {

constexpr int width = 1280, height = 720;

/// FNV-1a over the surface's bytes, folded to 32 bits (a counter is a double).
std::uint32_t crc_of(const raster::Surface& s) {
    std::uint32_t h = 2166136261u;
    for (const std::byte b : s.bytes()) h = (h ^ std::uint32_t(b)) * 16777619u;
    return h;
}

/// A frame-like background: smooth gradients, so blending has varied destinations.
void fill_background(raster::Surface& s) {
    for (int y = 0; y < s.height(); ++y) {
        for (int x = 0; x < s.width(); ++x) {
            s.store(x, y, glm::vec4(float(x) / float(s.width()), float(y) / float(s.height()), 0.4f, 1.0f));
        }
    }
}

/// args: threads.
void BM_ImGuiDemoWindow(benchmark::State& st) {
    ImGuiContext* context = ImGui::CreateContext();
    {
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr;
        io.DisplaySize = ImVec2(float(width), float(height));
        io.DeltaTime = 1.0f / 60.0f;
        ImGui::StyleColorsDark();
        apps::ImGuiRenderer renderer(int(st.range(0)));
        // A few frames: the first lays the windows out.
        for (int frame = 0; frame < 3; ++frame) {
            ImGui::NewFrame();
            ImGui::ShowDemoWindow();
            ImGui::Render();
        }
        const ImDrawData* data = ImGui::GetDrawData();
        raster::Surface target(width, height, raster::Format::R8G8B8A8_UNORM);
        fill_background(target);
        renderer.render(data, target);
        st.counters["crc"] = double(crc_of(target));
        for (auto _ : st) {
            renderer.render(data, target);
            benchmark::DoNotOptimize(target.bytes().data());
        }
        st.counters["draw_calls"] = double(renderer.last_draw_calls());
        st.counters["pixels"] = double(renderer.last_stats().pixels_shaded);
        st.counters["triangles"] = double(renderer.last_stats().rasterized);
    }
    ImGui::DestroyContext(context);
}

}  // namespace

BENCHMARK(BM_ImGuiDemoWindow)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();
