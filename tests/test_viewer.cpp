// The viewer: ImGui's draw lists through Tessera's pipeline (headless), and `tessera view`
// under Xvfb (screenshot against the rendered frame, scripted keys, no display).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <sstream>
#include <string>

#include <glm/geometric.hpp>
#include <imgui.h>

#include "apps/imgui_renderer.hpp"
#include "cli_harness.hpp"
#include "raster/surface.hpp"
#include "scene/camera.hpp"
#include "scene/frame.hpp"
#include "scene/png_io.hpp"
#include "scene/surface_image.hpp"

using namespace tessera;

namespace {

// ---------------------------------------------------------------------------------------------
// Headless ImGui

/// An ImGui context of its own with a display of width x height and no platform backend.
struct HeadlessImGui {
    ImGuiContext* context;
    HeadlessImGui(int width, int height) : context(ImGui::CreateContext()) {
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr;
        io.DisplaySize = ImVec2(float(width), float(height));
        io.DeltaTime = 1.0f / 60.0f;
        ImGui::StyleColorsDark();
    }
    ~HeadlessImGui() { ImGui::DestroyContext(context); }
    HeadlessImGui(const HeadlessImGui&) = delete;
    HeadlessImGui& operator=(const HeadlessImGui&) = delete;
};

raster::Surface target(int width, int height, glm::vec4 background) {
    raster::Surface s(width, height, raster::Format::R8G8B8A8_UNORM);
    s.clear(background);
    return s;
}

/// 8-bit RGBA of one pixel.
glm::ivec4 rgba8(const raster::Surface& s, int x, int y) {
    const std::byte* p = s.texel_address(x, y);
    return {int(p[0]), int(p[1]), int(p[2]), int(p[3])};
}

const glm::vec4 green_background{0.1f, 0.6f, 0.2f, 1.0f};

}  // namespace

TEST_CASE("ImGuiRenderer draws a window with text inside its rectangle only", "[viewer][imgui]") {
    HeadlessImGui imgui(200, 120);
    apps::ImGuiRenderer renderer;
    REQUIRE(renderer.font_texture().width() > 0);
    raster::Surface surface = target(200, 120, green_background);
    const raster::Surface background = target(200, 120, green_background);
    const int left = 40, top = 30, width = 120, height = 60;
    // Two frames: the first lays the window out.
    for (int frame = 0; frame < 2; ++frame) {
        ImGui::NewFrame();
        ImGui::SetNextWindowPos(ImVec2(float(left), float(top)));
        ImGui::SetNextWindowSize(ImVec2(float(width), float(height)));
        ImGui::Begin("hello", nullptr, ImGuiWindowFlags_NoTitleBar);
        ImGui::TextUnformatted("Hello, Tessera");
        ImGui::End();
        ImGui::Render();
    }
    renderer.render(ImGui::GetDrawData(), surface);
    CHECK(renderer.last_draw_calls() > 0);

    int outside_changed = 0, inside_changed = 0, bright = 0;
    for (int y = 0; y < 120; ++y) {
        for (int x = 0; x < 200; ++x) {
            const bool changed = rgba8(surface, x, y) != rgba8(background, x, y);
            const bool inside = x >= left && x < left + width && y >= top && y < top + height;
            if (!inside && changed) ++outside_changed;
            if (inside && changed) ++inside_changed;
            const glm::ivec4 c = rgba8(surface, x, y);
            if (inside && c.x > 180 && c.y > 180 && c.z > 180) ++bright;  // the text is near-white
        }
    }
    CHECK(outside_changed == 0);
    CHECK(inside_changed == width * height);  // the window's background covers its rectangle
    CHECK(bright > 30);                       // and the glyphs are drawn from the font atlas
    // The text sits on the first line, near the top-left of the window's content.
    int bright_lower_half = 0;
    for (int y = top + height / 2; y < top + height; ++y) {
        for (int x = left; x < left + width; ++x) {
            const glm::ivec4 c = rgba8(surface, x, y);
            if (c.x > 180 && c.y > 180 && c.z > 180) ++bright_lower_half;
        }
    }
    CHECK(bright_lower_half == 0);
}

TEST_CASE("ImGuiRenderer clips each draw command to its ClipRect", "[viewer][imgui]") {
    HeadlessImGui imgui(200, 120);
    apps::ImGuiRenderer renderer;
    raster::Surface surface = target(200, 120, green_background);
    ImGui::NewFrame();
    ImDrawList* list = ImGui::GetForegroundDrawList();
    list->PushClipRect(ImVec2(50.0f, 40.0f), ImVec2(90.0f, 70.0f));
    list->AddRectFilled(ImVec2(0.0f, 0.0f), ImVec2(200.0f, 120.0f), IM_COL32(255, 0, 0, 255));
    list->PopClipRect();
    // A second command with another clip rectangle, in the same list.
    list->PushClipRect(ImVec2(150.0f, 10.0f), ImVec2(160.0f, 20.0f));
    list->AddRectFilled(ImVec2(0.0f, 0.0f), ImVec2(200.0f, 120.0f), IM_COL32(0, 0, 255, 255));
    list->PopClipRect();
    ImGui::Render();
    renderer.render(ImGui::GetDrawData(), surface);
    CHECK(renderer.last_draw_calls() == 2);

    const glm::ivec4 green = rgba8(target(1, 1, green_background), 0, 0);
    int wrong = 0;
    for (int y = 0; y < 120; ++y) {
        for (int x = 0; x < 200; ++x) {
            glm::ivec4 expected = green;
            if (x >= 50 && x < 90 && y >= 40 && y < 70) expected = {255, 0, 0, 255};
            if (x >= 150 && x < 160 && y >= 10 && y < 20) expected = {0, 0, 255, 255};
            if (rgba8(surface, x, y) != expected) ++wrong;
        }
    }
    CHECK(wrong == 0);
}

TEST_CASE("ImGuiRenderer blends with source alpha and samples other textures by id", "[viewer][imgui]") {
    HeadlessImGui imgui(64, 64);
    apps::ImGuiRenderer renderer;
    raster::Surface surface = target(64, 64, {0.0f, 0.0f, 1.0f, 1.0f});
    // A 2 x 2 user texture: red, green / blue, white; drawn 1:1 texel-for-pixel quads of 8 x 8.
    const std::uint8_t texels[] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 255, 255, 255};
    const pipeline::Texture2D user(texels, 2, 2, 4);
    ImGui::NewFrame();
    ImDrawList* list = ImGui::GetForegroundDrawList();
    list->AddRectFilled(ImVec2(8.0f, 8.0f), ImVec2(24.0f, 24.0f), IM_COL32(255, 0, 0, 128));
    // Half-transparent white over the lower-left quarter of the red square.
    list->AddRectFilled(ImVec2(8.0f, 16.0f), ImVec2(16.0f, 24.0f), IM_COL32(255, 255, 255, 64));
    list->AddImage(ImTextureID(&user), ImVec2(40.0f, 40.0f), ImVec2(56.0f, 56.0f));
    ImGui::Render();
    renderer.render(ImGui::GetDrawData(), surface);

    // red over blue at alpha 128/255: r = 255 a, b = 255 (1 - a).
    const glm::ivec4 mixed = rgba8(surface, 20, 10);
    CHECK(std::abs(mixed.x - 128) <= 1);
    CHECK(mixed.y == 0);
    CHECK(std::abs(mixed.z - 127) <= 1);
    CHECK(mixed.w == 255);
    // white at 64/255 over that mix.
    const float a = 64.0f / 255.0f;
    const glm::ivec4 twice = rgba8(surface, 10, 20);
    CHECK(std::abs(twice.x - int(std::lround(255.0f * a + 128.0f * (1.0f - a)))) <= 1);
    CHECK(std::abs(twice.y - int(std::lround(255.0f * a))) <= 1);
    CHECK(std::abs(twice.z - int(std::lround(255.0f * a + 127.0f * (1.0f - a)))) <= 1);
    CHECK(rgba8(surface, 4, 4) == glm::ivec4(0, 0, 255, 255));  // untouched
    // The image: each texel over an 8 x 8 block; at the blocks' centres bilinear filtering
    // between texels of the 2 x 2 texture still gives the texel (clamped at the edges).
    CHECK(rgba8(surface, 41, 41) == glm::ivec4(255, 0, 0, 255));
    CHECK(rgba8(surface, 54, 41) == glm::ivec4(0, 255, 0, 255));
    CHECK(rgba8(surface, 41, 54) == glm::ivec4(0, 0, 255, 255));
    CHECK(rgba8(surface, 54, 54) == glm::ivec4(255, 255, 255, 255));
}

TEST_CASE("ImGuiRenderer refuses to start without a context and draws nothing for no data", "[viewer][imgui]") {
    REQUIRE(ImGui::GetCurrentContext() == nullptr);
    CHECK_THROWS_WITH(apps::ImGuiRenderer(), Catch::Contains("ImGui context"));
    HeadlessImGui imgui(16, 16);
    apps::ImGuiRenderer renderer;
    CHECK_THROWS_WITH(apps::ImGuiRenderer(), Catch::Contains("already has a renderer"));
    raster::Surface surface = target(16, 16, green_background);
    renderer.render(nullptr, surface);
    CHECK(renderer.last_draw_calls() == 0);
    raster::Surface depth(16, 16, raster::Format::D32_FLOAT);
    ImGui::NewFrame();
    ImGui::GetForegroundDrawList()->AddRectFilled(ImVec2(0, 0), ImVec2(4, 4), IM_COL32_WHITE);
    ImGui::Render();
    CHECK_THROWS_WITH(renderer.render(ImGui::GetDrawData(), depth), Catch::Contains("D32_FLOAT"));
}

// ---------------------------------------------------------------------------------------------
// `tessera view` under Xvfb

namespace {

/// The environment for a sanitized `tessera` child: SDL's libdbus keeps a few blocks until exit.
std::string sanitizer_env() {
    return "LSAN_OPTIONS='suppressions=" + std::string(TESSERA_SOURCE_DIR) +
           "/tests/lsan.supp:print_suppressions=0' ";
}

/// Runs a shell command with stderr merged into stdout.
test::CommandResult run_shell(const std::string& command) {
    test::CommandResult r;
    FILE* pipe = popen((command + " 2>&1").c_str(), "r");
    REQUIRE(pipe);
    std::array<char, 4096> buffer;
    while (std::size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) r.output.append(buffer.data(), n);
    const int status = pclose(pipe);
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

const std::string tessera_binary = std::string("'") + TESSERA_BINARY + "'";

/// Runs `tessera ARGS` on a fresh virtual X server. Fails the test when xvfb-run is missing.
test::CommandResult run_under_xvfb(const std::string& args) {
    if (std::system("command -v xvfb-run > /dev/null 2>&1") != 0) {
        FAIL("xvfb-run is not installed: the viewer tests need it (apt-get install xvfb; scripts/setup installs it)");
    }
    const std::string command = "env -u WAYLAND_DISPLAY -u SDL_VIDEODRIVER " + sanitizer_env() +
                                "xvfb-run -a -s '-screen 0 1280x1024x24' " + tessera_binary + " " + args;
    // Two xvfb-run -a started at once (ctest -j) may pick the same display; the loser retries.
    test::CommandResult r;
    for (int attempt = 0; attempt < 3; ++attempt) {
        r = run_shell(command);
        if (r.output.find("Xvfb failed to start") == std::string::npos) break;
    }
    return r;
}

/// Runs `tessera ARGS` with no display at all.
test::CommandResult run_without_display(const std::string& args) {
    return run_shell("env -u DISPLAY -u WAYLAND_DISPLAY -u SDL_VIDEODRIVER " + sanitizer_env() + tessera_binary +
                     " " + args);
}

int differing_pixels(const scene::Image8& a, const scene::Image8& b) {
    REQUIRE(a.width == b.width);
    REQUIRE(a.height == b.height);
    REQUIRE(a.channels == b.channels);
    int n = 0;
    for (std::size_t i = 0; i < a.pixels.size(); i += std::size_t(a.channels)) {
        for (int c = 0; c < a.channels; ++c) {
            if (a.pixels[i + std::size_t(c)] != b.pixels[i + std::size_t(c)]) {
                ++n;
                break;
            }
        }
    }
    return n;
}

/// The last line of `output` that parses as a camera pose.
std::optional<scene::Camera> last_pose(const std::string& output) {
    std::optional<scene::Camera> found;
    std::istringstream lines(output);
    std::string line;
    while (std::getline(lines, line)) {
        try {
            found = scene::camera_from_pose(line);
        } catch (const std::invalid_argument&) {
        }
    }
    return found;
}

const std::string pose = "1.5,4,-8,12,-18";
constexpr int width = 320, height = 180;
const std::string size = "--width " + std::to_string(width) + " --height " + std::to_string(height);

}  // namespace

// A snowfield frame costs seconds in a Debug build with sanitizers, most of it the 2048 x 2048
// shadow map; the viewer renders only when something changed, and the tests below that need no
// full frame turn shadows and depth of field off.

TEST_CASE("tessera view: a screenshot after 30 frames without the GUI is tessera render's frame", "[viewer][xvfb]") {
    const auto dir = test::temp_dir("viewer-frame");
    const auto shot = dir / "view.png", rendered_file = dir / "render.png";
    // docs/scene.md's default camera in both, the snow held at time 0 as `tessera render` draws it.
    const auto r = run_under_xvfb("view --frames 30 --no-gui --freeze-time " + size + " --screenshot '" +
                                  shot.string() + "'");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const auto rendered = test::run_tessera("render " + size + " --out '" + rendered_file.string() + "'");
    INFO(rendered.output);
    REQUIRE(rendered.exit_code == 0);
    const scene::Image8 viewed = scene::load_png(shot, 3);
    REQUIRE(viewed.width == width);
    REQUIRE(viewed.height == height);
    CHECK(differing_pixels(viewed, scene::load_png(rendered_file, 3)) == 0);
}

TEST_CASE("tessera view: the GUI panel is drawn over the frame, and only there", "[viewer][xvfb]") {
    const auto dir = test::temp_dir("viewer-gui");
    const auto plain_shot = dir / "plain.png", gui_shot = dir / "gui.png";
    // Two frames: ImGui lays out an auto-sized window in the first and shows it in the second.
    const std::string common = "view --frames 2 --freeze-time --no-shadows --no-dof " + size;
    const auto plain = run_under_xvfb(common + " --no-gui --screenshot '" + plain_shot.string() + "'");
    INFO(plain.output);
    REQUIRE(plain.exit_code == 0);
    const auto gui = run_under_xvfb(common + " --screenshot '" + gui_shot.string() + "'");
    INFO(gui.output);
    REQUIRE(gui.exit_code == 0);
    const scene::Image8 a = scene::load_png(plain_shot, 3), b = scene::load_png(gui_shot, 3);
    REQUIRE(differing_pixels(a, b) > 0);

    // The pixels the panel changed: their bounding box starts at the panel's corner (10, 10),
    // and the panel (a translucent background) changes almost every pixel in it.
    int left = width, top = height, right = -1, bottom = -1;
    const auto differs = [&](int x, int y) {
        const std::size_t i = (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
        return a.pixels[i] != b.pixels[i] || a.pixels[i + 1] != b.pixels[i + 1] || a.pixels[i + 2] != b.pixels[i + 2];
    };
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            if (!differs(x, y)) continue;
            left = std::min(left, x);
            top = std::min(top, y);
            right = std::max(right, x + 1);
            bottom = std::max(bottom, y + 1);
        }
    }
    CHECK(left == 10);
    CHECK(top == 10);
    CHECK(right - left >= 150);
    CHECK(bottom - top >= 100);
    int inside = 0;
    for (int y = top; y < bottom; ++y) {
        for (int x = left; x < right; ++x) inside += differs(x, y) ? 1 : 0;
    }
    CHECK(inside >= (right - left) * (bottom - top) * 99 / 100);
}

TEST_CASE("tessera view: a scripted key press moves the camera forward", "[viewer][xvfb]") {
    const auto dir = test::temp_dir("viewer-keys");
    const auto shot = dir / "moved.png";
    // 3 frames of 0.25 s: W held for frames 0 and 1 (two camera updates), released for the last.
    const auto r = run_under_xvfb("view --no-gui --freeze-time --no-shadows --no-dof " + size + " --camera " + pose +
                                  " --dt 0.25 --frames 3 --keys w:2 --print-pose --screenshot '" + shot.string() +
                                  "'");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);

    const scene::Camera start = scene::camera_from_pose(pose);
    const auto moved = last_pose(r.output);
    REQUIRE(moved);
    const float distance = scene::camera_move_speed * 0.25f * 2.0f;
    const glm::vec3 expected = start.position() + start.forward() * distance;
    INFO("moved to " << moved->position().x << ", " << moved->position().y << ", " << moved->position().z
                     << "; expected " << expected.x << ", " << expected.y << ", " << expected.z);
    CHECK(glm::length(moved->position() - expected) < 1e-3f);
    CHECK(std::abs(moved->yaw() - start.yaw()) < 1e-6f);
    CHECK(std::abs(moved->pitch() - start.pitch()) < 1e-6f);

    // The window shows the new view, not the start pose's.
    scene::FrameSettings settings;
    settings.width = width;
    settings.height = height;
    settings.camera = start;
    settings.shadows = false;
    settings.depth_of_field = false;
    scene::FrameRenderer frames(1);
    CHECK(differing_pixels(scene::load_png(shot, 3), scene::to_image(frames.render(settings))) > width * height / 20);
}

TEST_CASE("tessera view: while the camera moves, frames are half size and scaled up, and full size once it stops",
          "[viewer][xvfb]") {
    const auto dir = test::temp_dir("viewer-preview");
    const std::string common = "view --no-gui --freeze-time --no-shadows --no-dof " + size + " --camera " + pose +
                               " --dt 0.25 --keys w:2 --stats ";
    // Frames 0 and 1 move (W held), frames 2 and 3 do not: two half-size frames, then one full
    // size, and the fourth shows it again.
    const auto still = dir / "still.png";
    const auto r = run_under_xvfb(common + "--frames 4 --screenshot '" + still.string() + "'");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    CHECK(r.output.find("3 rendered (2 at half resolution while moving)") != std::string::npos);
    // A moving frame: every 2 x 2 block of the window is one texel of the half-size frame.
    const auto moving = dir / "moving.png";
    const auto m = run_under_xvfb(common + "--frames 2 --screenshot '" + moving.string() + "'");
    INFO(m.output);
    REQUIRE(m.exit_code == 0);
    CHECK(m.output.find("2 rendered (2 at half resolution while moving)") != std::string::npos);
    const scene::Image8 blocky = scene::load_png(moving, 3);
    REQUIRE((blocky.width == width && blocky.height == height));
    int uneven = 0, blocks = 0;
    for (int y = 0; y < height; y += 2) {
        for (int x = 0; x < width; x += 2, ++blocks) {
            const auto at = [&](int dx, int dy) {
                return &blocky.pixels[(std::size_t(y + dy) * std::size_t(width) + std::size_t(x + dx)) * 3];
            };
            for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{0, 1}, std::pair{1, 1}}) {
                if (!std::equal(at(0, 0), at(0, 0) + 3, at(dx, dy))) {
                    ++uneven;
                    break;
                }
            }
        }
    }
    CHECK(uneven == 0);
    // The still frame is not blocky: the full-size render.
    const scene::Image8 sharp = scene::load_png(still, 3);
    int sharp_uneven = 0;
    for (int y = 0; y + 1 < height; y += 2) {
        for (int x = 0; x + 1 < width; x += 2) {
            const std::uint8_t* a = &sharp.pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3];
            sharp_uneven += std::equal(a, a + 3, a + 3) ? 0 : 1;
        }
    }
    CHECK(sharp_uneven > blocks / 10);
    // --no-preview: every frame full size.
    const auto full = run_under_xvfb(common + "--frames 2 --no-preview");
    INFO(full.output);
    REQUIRE(full.exit_code == 0);
    CHECK(full.output.find("2 rendered (0 at half resolution while moving)") != std::string::npos);
}

TEST_CASE("tessera view without a display exits non-zero and suggests render or xvfb-run", "[viewer]") {
    const auto check_message = [](const test::CommandResult& r) {
        INFO(r.output);
        CHECK(r.exit_code != 0);
        CHECK(r.output.find("needs a display") != std::string::npos);
        CHECK(r.output.find("tessera render") != std::string::npos);
        CHECK(r.output.find("xvfb-run -a tessera view") != std::string::npos);
    };
    check_message(run_without_display("view --frames 1"));
    // A DISPLAY with no X server behind it: SDL falls back to its offscreen driver.
    check_message(run_shell("env -u WAYLAND_DISPLAY -u SDL_VIDEODRIVER DISPLAY=:987 " + sanitizer_env() +
                            tessera_binary + " view --frames 1"));
}

TEST_CASE("tessera view rejects bad options before it looks for a display", "[viewer]") {
    struct Case {
        std::string args, says;
    };
    for (const Case& c : {Case{"--keys x:3", "unknown key 'x'"}, Case{"--keys w", "no ':FRAMES'"},
                          Case{"--keys w:0", "frame count"}, Case{"--camera 0,0,0,0,nan", "--camera"},
                          Case{"--screenshot x.png", "--frames"}, Case{"--threads 0", "--threads"},
                          Case{"--width 0", "--width"}, Case{"--dt -1", "--dt"},
                          Case{"--frames 1 --screenshot /nonexistent-dir/x.png", "nonexistent-dir"}}) {
        const auto r = run_without_display("view " + c.args);
        INFO("view " << c.args << " -> " << r.output);
        CHECK(r.exit_code != 0);
        CHECK(r.output.find(c.says) != std::string::npos);
        CHECK(r.output.find("needs a display") == std::string::npos);
    }
}

TEST_CASE("tessera view: a scripted click picks a pixel, marks it and opens its history panel", "[viewer][xvfb]") {
    const auto dir = test::temp_dir("viewer-pick");
    const auto picked = dir / "picked.png", plain = dir / "plain.png";
    const std::string common = "view --frames 4 --freeze-time --no-shadows --no-dof --width 640 --height 360 ";
    // Far right of the window, clear of the main panel at the top left.
    const auto r = run_under_xvfb(common + "--click 600,300 --screenshot '" + picked.string() + "'");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const auto p = run_under_xvfb(common + "--screenshot '" + plain.string() + "'");
    INFO(p.output);
    REQUIRE(p.exit_code == 0);
    const scene::Image8 a = scene::load_png(picked, 3), b = scene::load_png(plain, 3);
    const auto rgb = [](const scene::Image8& image, int x, int y) {
        const std::size_t i = (std::size_t(y) * std::size_t(image.width) + std::size_t(x)) * 3;
        return glm::ivec3(image.pixels[i], image.pixels[i + 1], image.pixels[i + 2]);
    };
    // The marker: yellow arms 3 .. 9 pixels from the pixel, the pixel itself untouched.
    for (const glm::ivec2 d : {glm::ivec2(5, 0), glm::ivec2(-5, 0), glm::ivec2(0, 5), glm::ivec2(0, -5)}) {
        CHECK(rgb(a, 600 + d.x, 300 + d.y) == glm::ivec3(255, 220, 0));
    }
    CHECK(rgb(a, 600, 300) == rgb(b, 600, 300));
    // The history panel: a window at the top right that the run without a click does not have.
    int changed = 0;
    for (int y = 20; y < 200; ++y)
        for (int x = 220; x < 620; ++x) changed += rgb(a, x, y) != rgb(b, x, y) ? 1 : 0;
    CHECK(changed > 400 * 180 * 9 / 10);
    // Nothing else moved: the left of the window below the main panel's reach is the same.
    CHECK(rgb(a, 5, 355) == rgb(b, 5, 355));
}
