#include "apps/view_command.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>
#include <SDL.h>
#include <imgui.h>
#include <imgui_impl_sdl.h>

#include "apps/frame_options.hpp"
#include "apps/history_panel.hpp"
#include "apps/imgui_renderer.hpp"
#include "apps/validators.hpp"
#include "raster/surface.hpp"
#include "scene/buffer_views.hpp"
#include "scene/camera.hpp"
#include "scene/frame.hpp"
#include "scene/pixel_history.hpp"
#include "scene/png_io.hpp"

namespace tessera::apps {

namespace {

// ---------------------------------------------------------------------------------------------
// Options and the scripted input

struct ViewOptions {
    FrameOptions frame;         ///< the first frame's settings and the thread count
    bool no_gui = false;
    bool freeze_time = false;   ///< the snow does not fall
    double dt = 0.0;            ///< > 0: a fixed time step instead of the measured frame time
    int frames = 0;             ///< 0: until the window is closed
    std::string screenshot;     ///< PNG of the window's content after the last frame
    std::string keys;           ///< the key script
    bool print_pose = false;
    bool stats = false;         ///< mean timings on stderr at exit
    std::string click;          ///< "X,Y": a scripted left click in the window after the first frame
    bool no_preview = false;    ///< full resolution while the camera moves too
};

/// --click's "X,Y" (window pixels).
std::pair<int, int> parse_click(const std::string& text) {
    int x = -1, y = -1;
    char tail = 0;
    if (std::sscanf(text.c_str(), "%d,%d%c", &x, &y, &tail) != 2 || x < 0 || y < 0)
        throw std::invalid_argument("--click '" + text + "' is not X,Y in window pixels (whole numbers >= 0)");
    return {x, y};
}

/// One step of a --keys script: these keys held for `frames` frames.
struct KeyStep {
    std::vector<SDL_Scancode> keys;
    int frames = 0;
};

struct KeyName {
    const char* name;
    SDL_Scancode code;
};
constexpr std::array<KeyName, 11> key_names{{{"w", SDL_SCANCODE_W},
                                             {"a", SDL_SCANCODE_A},
                                             {"s", SDL_SCANCODE_S},
                                             {"d", SDL_SCANCODE_D},
                                             {"q", SDL_SCANCODE_Q},
                                             {"e", SDL_SCANCODE_E},
                                             {"up", SDL_SCANCODE_UP},
                                             {"down", SDL_SCANCODE_DOWN},
                                             {"left", SDL_SCANCODE_LEFT},
                                             {"right", SDL_SCANCODE_RIGHT},
                                             {"space", SDL_SCANCODE_SPACE}}};

std::string trim_lower(std::string s) {
    const auto blank = [](unsigned char c) { return std::isspace(c) != 0; };
    while (!s.empty() && blank((unsigned char)s.back())) s.pop_back();
    std::size_t b = 0;
    while (b < s.size() && blank((unsigned char)s[b])) ++b;
    s.erase(0, b);
    for (char& c : s) c = char(std::tolower((unsigned char)c));
    return s;
}

/// Parses "KEYS:FRAMES[,KEYS:FRAMES...]": KEYS is key names joined by '+' (w, a, s, d, q, e, up,
/// down, left, right, space) or '-' for none; FRAMES a positive count. Throws
/// std::invalid_argument naming the bad step.
std::vector<KeyStep> parse_key_script(const std::string& script) {
    std::vector<KeyStep> steps;
    std::stringstream in(script);
    std::string step;
    int index = 0;
    while (std::getline(in, step, ',')) {
        ++index;
        const auto fail = [&](const std::string& why) {
            throw std::invalid_argument("--keys: step " + std::to_string(index) + " '" + step + "': " + why +
                                        " (expected KEYS:FRAMES, KEYS one of w, a, s, d, q, e, up, down, left, "
                                        "right, space joined by '+', or '-' for none; e.g. \"w:10,-:5,w+left:3\")");
        };
        const std::size_t colon = step.rfind(':');
        if (colon == std::string::npos) fail("no ':FRAMES'");
        KeyStep parsed;
        const std::string count = trim_lower(step.substr(colon + 1));
        std::size_t used = 0;
        long frames = 0;
        try {
            frames = std::stol(count, &used);
        } catch (const std::exception&) {
            fail("'" + count + "' is not a frame count");
        }
        if (used != count.size() || frames < 1 || frames > 1000000) fail("frame count '" + count + "' is not 1 .. 1000000");
        parsed.frames = int(frames);
        const std::string keys = trim_lower(step.substr(0, colon));
        if (keys != "-") {
            std::stringstream names(keys);
            std::string name;
            while (std::getline(names, name, '+')) {
                name = trim_lower(name);
                const auto it = std::find_if(key_names.begin(), key_names.end(),
                                             [&](const KeyName& k) { return name == k.name; });
                if (it == key_names.end()) fail("unknown key '" + name + "'");
                parsed.keys.push_back(it->code);
            }
            if (parsed.keys.empty() || keys.back() == '+') fail("no key named");
        }
        steps.push_back(std::move(parsed));
    }
    if (steps.empty()) throw std::invalid_argument("--keys: the script is empty (expected e.g. \"w:10\")");
    return steps;
}

/// Plays a key script by pushing SDL key events, so that it takes the same path as a user's
/// keys (ImGui's backend and the viewer's event loop).
class KeyScript {
public:
    KeyScript(std::vector<KeyStep> steps, Uint32 window_id) : steps_(std::move(steps)), window_(window_id) {}

    /// Called at the start of each frame, before the events are polled.
    void before_frame(int frame) {
        if (step_ >= steps_.size()) return;
        if (frame == next_change_) {
            if (started_) release(steps_[step_++]);
            if (step_ < steps_.size()) {
                press(steps_[step_]);
                started_ = true;
                next_change_ = frame + steps_[step_].frames;
            }
        }
    }

private:
    void send(SDL_Scancode code, bool down) const {
        SDL_Event e{};
        e.type = down ? SDL_KEYDOWN : SDL_KEYUP;
        e.key.windowID = window_;
        e.key.state = down ? SDL_PRESSED : SDL_RELEASED;
        e.key.repeat = 0;
        e.key.keysym.scancode = code;
        e.key.keysym.sym = SDL_GetKeyFromScancode(code);
        if (SDL_PushEvent(&e) < 0) throw std::runtime_error(std::string("--keys: SDL_PushEvent failed: ") + SDL_GetError());
    }
    void press(const KeyStep& s) const {
        for (SDL_Scancode c : s.keys) send(c, true);
    }
    void release(const KeyStep& s) const {
        for (SDL_Scancode c : s.keys) send(c, false);
    }

    std::vector<KeyStep> steps_;
    Uint32 window_;
    std::size_t step_ = 0;
    int next_change_ = 0;
    bool started_ = false;
};

// ---------------------------------------------------------------------------------------------
// SDL and ImGui, owned

constexpr const char* suggestions =
    "\n  To render without a window: tessera render --out frame.png"
    "\n  To run the viewer on a virtual X server: xvfb-run -a tessera view ...";

[[noreturn]] void no_display(const std::string& what) {
    throw std::runtime_error("tessera view needs a display, and " + what + ": " + SDL_GetError() + "." + suggestions);
}

struct SdlVideo {
    SdlVideo() {
        const auto set = [](const char* name) {
            const char* v = std::getenv(name);
            return v && *v;
        };
        // SDL would probe its drivers and settle on the offscreen one (below); say so at once.
        if (!set("DISPLAY") && !set("WAYLAND_DISPLAY") && !set("SDL_VIDEODRIVER")) {
            throw std::runtime_error(
                "tessera view needs a display, and there is none: DISPLAY and WAYLAND_DISPLAY are unset "
                "(SDL_VIDEODRIVER can name another SDL video driver)." + std::string(suggestions));
        }
        if (SDL_Init(SDL_INIT_VIDEO) != 0) no_display("SDL could not start its video subsystem");
        // Without a display SDL 2.26 falls back to its offscreen driver, whose windows nobody
        // sees; that counts as no display unless asked for (SDL_VIDEODRIVER=offscreen).
        const char* driver = SDL_GetCurrentVideoDriver();
        const char* wanted = SDL_GetHint(SDL_HINT_VIDEODRIVER);
        const std::string name = driver ? driver : "";
        if ((name == "offscreen" || name == "dummy") && !(wanted && name == wanted)) {
            SDL_Quit();
            throw std::runtime_error(
                "tessera view needs a display, and SDL found none (no X11 or Wayland server; DISPLAY is " +
                std::string(std::getenv("DISPLAY") ? "'" + std::string(std::getenv("DISPLAY")) + "'" : "unset") +
                ", SDL fell back to its '" + name + "' driver)." + suggestions);
        }
    }
    ~SdlVideo() { SDL_Quit(); }
    SdlVideo(const SdlVideo&) = delete;
    SdlVideo& operator=(const SdlVideo&) = delete;
};

struct SdlDeleter {
    void operator()(SDL_Window* w) const { SDL_DestroyWindow(w); }
    void operator()(SDL_Renderer* r) const { SDL_DestroyRenderer(r); }
    void operator()(SDL_Texture* t) const { SDL_DestroyTexture(t); }
};

struct ImGuiContextOwner {
    ImGuiContextOwner() : context(ImGui::CreateContext()) {
        ImGuiIO& io = ImGui::GetIO();
        io.IniFilename = nullptr;  // no imgui.ini in the working directory
        ImGui::StyleColorsDark();
    }
    ~ImGuiContextOwner() { ImGui::DestroyContext(context); }
    ImGuiContextOwner(const ImGuiContextOwner&) = delete;
    ImGuiContextOwner& operator=(const ImGuiContextOwner&) = delete;
    ImGuiContext* context;
};

struct ImGuiSdlPlatform {
    explicit ImGuiSdlPlatform(SDL_Window* window) {
        if (!ImGui_ImplSDL2_InitForSDLRenderer(window)) throw std::runtime_error("ImGui's SDL backend failed to start");
    }
    ~ImGuiSdlPlatform() { ImGui_ImplSDL2_Shutdown(); }
    ImGuiSdlPlatform(const ImGuiSdlPlatform&) = delete;
    ImGuiSdlPlatform& operator=(const ImGuiSdlPlatform&) = delete;
};

// ---------------------------------------------------------------------------------------------
// The viewer

constexpr int history_length = 120;
constexpr float degrees_per_radian = 180.0f / std::numbers::pi_v<float>;

std::string pose_string(const scene::Camera& camera) {
    const glm::vec3 p = camera.position();
    // camera_from_pose accepts at most +-89 degrees; the clamp in radians may print a hair over.
    const double pitch = std::clamp(double(camera.pitch()) * double(degrees_per_radian), -89.0, 89.0);
    std::ostringstream s;
    s << std::setprecision(9) << p.x << "," << p.y << "," << p.z << "," << double(camera.yaw()) * double(degrees_per_radian)
      << "," << pitch;
    return s.str();
}

class Viewer {
public:
    explicit Viewer(const ViewOptions& options);
    /// Runs until the window closes, Escape, or options.frames frames.
    void run();

private:
    void handle(const SDL_Event& e);
    scene::CameraInput camera_input();
    void resize_to_output();
    void build_panel();
    void save_screenshot(const std::string& file);
    /// Picks the frame's pixel under window position (wx, wy): its history for the panel.
    void pick(int wx, int wy);
    /// Pushes a left click at window position (x, y), as a user's click arrives.
    void push_click(int x, int y) const;
    /// The frame (or the buffer view) into composed_, with the marker of the picked pixel.
    void compose(const raster::Surface& back_buffer);

    ViewOptions options_;
    int threads_ = 1;
    int wanted_threads_ = 1;  ///< the GUI's choice
    int lanes_ = 0;           ///< the pixel stage's lanes (pipeline::RendererOptions::lanes)
    bool one_lane_ = false;   ///< the GUI's choice: the one-lane stage instead of the native lanes
    int max_threads_ = 1;
    scene::FrameSettings settings_;
    std::unique_ptr<scene::FrameRenderer> frame_renderer_;

    SdlVideo video_;
    std::unique_ptr<SDL_Window, SdlDeleter> window_;
    std::unique_ptr<SDL_Renderer, SdlDeleter> sdl_renderer_;
    std::unique_ptr<SDL_Texture, SdlDeleter> texture_;
    ImGuiContextOwner imgui_;
    ImGuiSdlPlatform platform_;
    ImGuiRenderer gui_renderer_;
    std::string sdl_renderer_name_;

    scene::FrameStats stats_;      ///< of the last frame rendered, reused
    const raster::Surface* frame_ = nullptr;  ///< the FrameRenderer's back buffer, as last rendered
    scene::FrameSettings rendered_;            ///< what frame_ shows
    bool render_every_frame_ = false;          ///< also when nothing changed
    /// While the camera moves, frames are rendered at half the window's width and height and
    /// shown scaled up (the passes that scale with pixels take a quarter of the time); the
    /// first frame after it stops is full size again.
    bool preview_while_moving_ = true;
    bool previewed_ = false;                   ///< frame_ is such a half-size frame
    bool reused_ = false;                      ///< this frame showed frame_ again
    raster::Surface composed_;     ///< the frame plus the GUI, as uploaded
    std::vector<std::uint8_t> readback_;

    std::optional<scene::PixelHistory> history_;  ///< of the pixel picked last
    std::string pick_error_;                       ///< why the last pick or view failed
    int view_ = 0, rendered_view_ = 0;             ///< the buffer view (scene::BufferView), shown / rendered
    scene::Image8 view_image_;                     ///< the buffer view, as last rendered

    std::array<bool, SDL_NUM_SCANCODES> held_{};
    bool mouse_rotation_ = false;
    float mouse_dx_ = 0.0f, mouse_dy_ = 0.0f;
    bool show_gui_ = true;
    bool quit_ = false;
    bool time_runs_ = true;

    std::array<float, history_length> frame_ms_{};
    int history_next_ = 0, history_count_ = 0;
    double last_gui_ms_ = 0.0;

    // Sums for --stats.
    int frames_run_ = 0, gui_frames_ = 0, frames_rendered_ = 0, frames_previewed_ = 0;
    double sum_frame_ms_ = 0.0, sum_render_ms_ = 0.0, sum_gui_ms_ = 0.0;
};

SDL_Window* open_window(const ViewOptions& options) {
    SDL_Window* window = SDL_CreateWindow("Tessera", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, options.frame.width,
                                          options.frame.height, SDL_WINDOW_SHOWN | SDL_WINDOW_RESIZABLE);
    if (!window) no_display("SDL could not open a " + std::to_string(options.frame.width) + " x " +
                            std::to_string(options.frame.height) + " window");
    return window;
}

/// SDL's software renderer: the frame is already in memory and presenting it is one copy to
/// the window (SDL_RENDER_DRIVER, e.g. opengl, picks another); else whatever SDL has.
SDL_Renderer* open_renderer(SDL_Window* window) {
    // The software renderer draws into the window's own framebuffer (MIT-SHM on X11), not
    // through an OpenGL texture that SDL would otherwise probe for (SDL_FRAMEBUFFER_ACCELERATION
    // in the environment still decides).
    SDL_SetHintWithPriority(SDL_HINT_FRAMEBUFFER_ACCELERATION, "0", SDL_HINT_DEFAULT);
    SDL_Renderer* renderer = SDL_CreateRenderer(window, -1, SDL_RENDERER_SOFTWARE);
    if (!renderer) renderer = SDL_CreateRenderer(window, -1, 0);
    if (!renderer) no_display("SDL could not create a renderer for the window");
    return renderer;
}

int initial_threads(const ViewOptions& options) {
    return options.frame.threads > 0 ? options.frame.threads : int(std::max(1u, std::thread::hardware_concurrency()));
}

Viewer::Viewer(const ViewOptions& options)
    : options_(options),
      window_(open_window(options)),
      sdl_renderer_(open_renderer(window_.get())),
      platform_(window_.get()),
      gui_renderer_(initial_threads(options)) {
    const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
    max_threads_ = int(std::max(hardware, 8u));
    threads_ = initial_threads(options);
    max_threads_ = std::max(max_threads_, threads_);
    wanted_threads_ = threads_;
    settings_ = options.frame.settings();
    time_runs_ = !options.freeze_time;
    show_gui_ = !options.no_gui;
    preview_while_moving_ = !options.no_preview;
    lanes_ = options.frame.lane_count();
    one_lane_ = lanes_ == 1;
    frame_renderer_ = std::make_unique<scene::FrameRenderer>(threads_, std::filesystem::path(), lanes_);
}

void Viewer::handle(const SDL_Event& e) {
    const ImGuiIO& io = ImGui::GetIO();  // WantCapture* as of the last frame
    switch (e.type) {
        case SDL_QUIT:
            quit_ = true;
            break;
        case SDL_WINDOWEVENT:
            if (e.window.event == SDL_WINDOWEVENT_CLOSE) quit_ = true;
            if (e.window.event == SDL_WINDOWEVENT_FOCUS_LOST) held_.fill(false);
            break;
        case SDL_KEYDOWN:
        case SDL_KEYUP: {
            const SDL_Scancode code = e.key.keysym.scancode;
            if (code < 0 || code >= SDL_NUM_SCANCODES) break;
            const bool down = e.type == SDL_KEYDOWN;
            const bool gui_has_keys = show_gui_ && io.WantCaptureKeyboard;
            // A key released is always released; a key pressed for a GUI text field is not ours.
            if (!down || !gui_has_keys) held_[std::size_t(code)] = down;
            if (!down || e.key.repeat || gui_has_keys) break;
            if (code == SDL_SCANCODE_SPACE) {
                mouse_rotation_ = !mouse_rotation_;
                // Relative mode keeps the cursor in the window; it may be unavailable (then the
                // plain motion deltas still turn the camera).
                SDL_SetRelativeMouseMode(mouse_rotation_ ? SDL_TRUE : SDL_FALSE);
                mouse_dx_ = mouse_dy_ = 0.0f;
                // While the mouse turns the camera the panel does not take it.
                ImGuiIO& gui = ImGui::GetIO();
                if (mouse_rotation_) gui.ConfigFlags |= ImGuiConfigFlags_NoMouse;
                else gui.ConfigFlags &= ~ImGuiConfigFlags_NoMouse;
            } else if (code == SDL_SCANCODE_ESCAPE) {
                quit_ = true;
            } else if (code == SDL_SCANCODE_F1) {
                show_gui_ = !show_gui_;
            } else if (code == SDL_SCANCODE_P) {  // pick the pixel under the mouse
                int mx = 0, my = 0;
                SDL_GetMouseState(&mx, &my);
                pick(mx, my);
            }
            break;
        }
        case SDL_MOUSEBUTTONDOWN:
            // A click on the frame (not on a panel, not while the mouse turns the camera) picks.
            if (e.button.button == SDL_BUTTON_LEFT && !mouse_rotation_ && !(show_gui_ && io.WantCaptureMouse)) {
                pick(e.button.x, e.button.y);
            }
            break;
        case SDL_MOUSEMOTION:
            if (mouse_rotation_) {
                mouse_dx_ += float(e.motion.xrel);
                mouse_dy_ += float(e.motion.yrel);
            }
            break;
        default:
            break;
    }
}

scene::CameraInput Viewer::camera_input() {
    const auto held = [&](SDL_Scancode c) { return held_[std::size_t(c)]; };
    scene::CameraInput in;
    in.forward = held(SDL_SCANCODE_W);
    in.back = held(SDL_SCANCODE_S);
    in.left = held(SDL_SCANCODE_A);
    in.right = held(SDL_SCANCODE_D);
    in.down = held(SDL_SCANCODE_Q);
    in.up = held(SDL_SCANCODE_E);
    if (!mouse_rotation_) {
        in.rot_up = held(SDL_SCANCODE_UP);
        in.rot_down = held(SDL_SCANCODE_DOWN);
        in.rot_left = held(SDL_SCANCODE_LEFT);
        in.rot_right = held(SDL_SCANCODE_RIGHT);
    } else {
        in.mouse_dx = mouse_dx_;
        in.mouse_dy = mouse_dy_;
    }
    mouse_dx_ = mouse_dy_ = 0.0f;
    return in;
}

void Viewer::resize_to_output() {
    int w = 0, h = 0;
    if (SDL_GetRendererOutputSize(sdl_renderer_.get(), &w, &h) != 0 || w < 1 || h < 1) {
        w = settings_.width;  // minimised: keep the size
        h = settings_.height;
    }
    w = std::min(w, raster::max_surface_dimension);
    h = std::min(h, raster::max_surface_dimension);
    if (texture_ && w == settings_.width && h == settings_.height) return;
    settings_.width = w;
    settings_.height = h;
    texture_.reset(SDL_CreateTexture(sdl_renderer_.get(), SDL_PIXELFORMAT_RGBA32, SDL_TEXTUREACCESS_STREAMING, w, h));
    if (!texture_) throw std::runtime_error(std::string("SDL_CreateTexture failed: ") + SDL_GetError());
    SDL_SetTextureBlendMode(texture_.get(), SDL_BLENDMODE_NONE);
    composed_ = raster::Surface(w, h, raster::Format::R8G8B8A8_UNORM);
}

void Viewer::build_panel() {
    const scene::FrameStats& stats = stats_;
    ImGui::SetNextWindowPos(ImVec2(10.0f, 10.0f), ImGuiCond_FirstUseEver);
    // Auto-sized, but never taller than the window: it scrolls instead.
    ImGui::SetNextWindowSizeConstraints(ImVec2(0.0f, 0.0f),
                                        ImVec2(FLT_MAX, std::max(100.0f, ImGui::GetIO().DisplaySize.y - 20.0f)));
    ImGui::SetNextWindowBgAlpha(0.8f);
    ImGui::Begin("Tessera", nullptr, ImGuiWindowFlags_AlwaysAutoResize);

    const float last = history_count_ > 0 ? frame_ms_[std::size_t((history_next_ + history_length - 1) % history_length)] : 0.0f;
    ImGui::Text("%.1f ms per frame (%.1f fps), %d x %d", double(last), last > 0.0f ? 1000.0 / double(last) : 0.0,
                settings_.width, settings_.height);
    if (previewed_) {
        ImGui::Text("moving: rendered at %d x %d, shown scaled up", rendered_.width, rendered_.height);
    }
    std::array<char, 32> overlay{};
    std::snprintf(overlay.data(), overlay.size(), "last %d frames", history_count_);
    ImGui::PlotLines("frame ms", frame_ms_.data(), history_count_ < history_length ? history_count_ : history_length,
                     history_count_ < history_length ? 0 : history_next_, overlay.data(), 0.0f, FLT_MAX,
                     ImVec2(240.0f, 60.0f));

    if (ImGui::CollapsingHeader("Scene", ImGuiTreeNodeFlags_DefaultOpen)) {
        ImGui::Checkbox("Wireframe", &settings_.wireframe);
        ImGui::Checkbox("Depth of field", &settings_.depth_of_field);
        ImGui::Checkbox("Shadows", &settings_.shadows);
        ImGui::SameLine();
        ImGui::Checkbox("PCF 2x2", &settings_.pcf);
        // The normal map's frame: the plane's, or the seed's (its faceted lighting).
        int rule = settings_.tangent_rule == shaders::TangentRule::Plane ? 0 : 1;
        ImGui::TextUnformatted("Tangent frame");
        ImGui::SameLine();
        ImGui::RadioButton("plane", &rule, 0);
        ImGui::SameLine();
        ImGui::RadioButton("seed", &rule, 1);
        settings_.tangent_rule = rule == 0 ? shaders::TangentRule::Plane : shaders::TangentRule::Seed;
        bool point_light = settings_.terrain_light == scene::TerrainLight::Point;
        ImGui::Checkbox("Terrain lit by the point light", &point_light);
        settings_.terrain_light = point_light ? scene::TerrainLight::Point : scene::TerrainLight::Directional;
        ImGui::SliderFloat("Tess. distance", &settings_.tessellation_distance, 0.0f, 100.0f, "%.1f");
        ImGui::SliderFloat("Near factor", &settings_.near_factor, 1.0f, 64.0f, "%.0f");
        ImGui::SliderFloat("Far factor", &settings_.far_factor, 1.0f, 64.0f, "%.0f");
        ImGui::Checkbox("Snow falls", &time_runs_);
        ImGui::SameLine();
        ImGui::Text("t = %.2f s", double(settings_.time));
        // A new thread count takes a new FrameRenderer, made before the next frame.
        ImGui::SliderInt("Threads", &wanted_threads_, 1, max_threads_);
        // The same frame either way; the one-lane stage is what a debugger steps through.
        ImGui::Checkbox("One SIMD lane", &one_lane_);
        ImGui::SameLine();
        ImGui::Text("(%d lanes)", int(frame_renderer_->renderer().lanes()));
        // Buffer views: a target of the passes or a terrain diagnostic in place of the frame.
        static const std::string view_items = [] {
            std::string items;
            for (const std::string_view name : scene::buffer_view_names()) (items += name) += '\0';
            return items;
        }();
        ImGui::Combo("View", &view_, view_items.c_str());
        ImGui::TextUnformatted("Click the frame (or P under the mouse) for a pixel's history");
        if (!pick_error_.empty()) ImGui::TextWrapped("%s", pick_error_.c_str());
    }
    if (ImGui::CollapsingHeader("Passes", ImGuiTreeNodeFlags_DefaultOpen)) {
        if (ImGui::BeginTable("passes", 4, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
            ImGui::TableSetupColumn("pass");
            ImGui::TableSetupColumn("ms");
            ImGui::TableSetupColumn("triangles");
            ImGui::TableSetupColumn("pixels");
            ImGui::TableHeadersRow();
            const auto row = [](const char* name, double ms, const pipeline::DrawStats& d) {
                ImGui::TableNextRow();
                ImGui::TableNextColumn();
                ImGui::TextUnformatted(name);
                ImGui::TableNextColumn();
                ImGui::Text("%.2f", ms);
                ImGui::TableNextColumn();
                ImGui::Text("%llu", (unsigned long long)d.rasterized);
                ImGui::TableNextColumn();
                ImGui::Text("%llu", (unsigned long long)d.pixels_shaded);
            };
            for (const scene::PassStats& p : stats.passes) row(p.name.c_str(), p.milliseconds, p.draws);
            row("total", stats.total_milliseconds(), stats.total());
            row("GUI (last)", last_gui_ms_, gui_renderer_.last_stats());
            ImGui::EndTable();
        }
        ImGui::TextUnformatted(reused_ ? "nothing changed: last frame shown again" : "rendered this frame");
        ImGui::Checkbox("Render every frame", &render_every_frame_);
        ImGui::Checkbox("Half resolution while moving", &preview_while_moving_);
    }
    if (ImGui::CollapsingHeader("Camera", ImGuiTreeNodeFlags_DefaultOpen)) {
        const glm::vec3 p = settings_.camera.position();
        ImGui::Text("position %.2f, %.2f, %.2f", double(p.x), double(p.y), double(p.z));
        ImGui::Text("yaw %.1f, pitch %.1f degrees", double(settings_.camera.yaw() * degrees_per_radian),
                    double(settings_.camera.pitch() * degrees_per_radian));
        ImGui::TextUnformatted(mouse_rotation_ ? "rotation: mouse (Space: arrow keys)" : "rotation: arrow keys (Space: mouse)");
        ImGui::TextUnformatted("W/S A/D Q/E move, F1 hides this panel, Esc quits");
        ImGui::Text("presenting with SDL's %s renderer", sdl_renderer_name_.c_str());
    }
    ImGui::End();
}

void Viewer::pick(int wx, int wy) {
    int ww = 0, wh = 0;
    SDL_GetWindowSize(window_.get(), &ww, &wh);
    // Into the frame shown, which is half size while the camera moves.
    const int x = ww > 0 ? int(std::floor(double(wx) * rendered_.width / ww)) : wx;
    const int y = wh > 0 ? int(std::floor(double(wy) * rendered_.height / wh)) : wy;
    try {
        history_ = scene::inspect_pixel(*frame_renderer_, rendered_, x, y);
        pick_error_.clear();
    } catch (const std::invalid_argument& e) {
        pick_error_ = e.what();
    }
}

void Viewer::push_click(int x, int y) const {
    for (const bool down : {true, false}) {
        SDL_Event e{};
        e.type = down ? SDL_MOUSEBUTTONDOWN : SDL_MOUSEBUTTONUP;
        e.button.windowID = SDL_GetWindowID(window_.get());
        e.button.button = SDL_BUTTON_LEFT;
        e.button.state = down ? SDL_PRESSED : SDL_RELEASED;
        e.button.clicks = 1;
        e.button.x = x;
        e.button.y = y;
        if (SDL_PushEvent(&e) < 0) throw std::runtime_error(std::string("--click: SDL_PushEvent failed: ") + SDL_GetError());
    }
}

/// An RGBA8 image of width x height (rows of `pitch` bytes) scaled to `out` (nearest texel).
void scale_into(const std::uint8_t* pixels, int width, int height, std::size_t pitch, raster::Surface& out) {
    for (int y = 0; y < out.height(); ++y) {
        const int sy = int(std::int64_t(y) * height / out.height());
        for (int x = 0; x < out.width(); ++x) {
            const int sx = int(std::int64_t(x) * width / out.width());
            const std::uint8_t* src = pixels + std::size_t(sy) * pitch + std::size_t(sx) * 4;
            std::byte* dst = out.texel_address(x, y);
            for (int c = 0; c < 4; ++c) dst[c] = std::byte(src[c]);
        }
    }
}

void Viewer::compose(const raster::Surface& back_buffer) {
    if (view_ != 0 && view_image_.width >= 1) {  // the view, scaled to the window
        const scene::Image8& v = view_image_;
        scale_into(v.pixels.data(), v.width, v.height, std::size_t(v.width) * 4, composed_);
    } else if (back_buffer.width() == composed_.width() && back_buffer.height() == composed_.height()) {
        std::copy(back_buffer.bytes().begin(), back_buffer.bytes().end(), composed_.bytes().begin());
    } else {  // a half-size frame while moving
        scale_into(reinterpret_cast<const std::uint8_t*>(back_buffer.bytes().data()), back_buffer.width(),
                   back_buffer.height(), std::size_t(back_buffer.width()) * 4, composed_);
    }
    if (history_ && history_->width == composed_.width() && history_->height == composed_.height()) {
        draw_marker(composed_, history_->x, history_->y);
    }
}

void Viewer::save_screenshot(const std::string& file) {
    int w = 0, h = 0;
    if (SDL_GetRendererOutputSize(sdl_renderer_.get(), &w, &h) != 0) {
        throw std::runtime_error(std::string("--screenshot: SDL_GetRendererOutputSize failed: ") + SDL_GetError());
    }
    readback_.resize(std::size_t(w) * std::size_t(h) * 4);
    if (SDL_RenderReadPixels(sdl_renderer_.get(), nullptr, SDL_PIXELFORMAT_RGBA32, readback_.data(), w * 4) != 0) {
        throw std::runtime_error(std::string("--screenshot: reading the window back failed: ") + SDL_GetError());
    }
    scene::Image8 image{w, h, 3, {}};
    image.pixels.resize(std::size_t(w) * std::size_t(h) * 3);
    for (std::size_t i = 0, n = std::size_t(w) * std::size_t(h); i < n; ++i) {
        image.pixels[i * 3 + 0] = readback_[i * 4 + 0];
        image.pixels[i * 3 + 1] = readback_[i * 4 + 1];
        image.pixels[i * 3 + 2] = readback_[i * 4 + 2];
    }
    scene::save_png(file, image);
}

void Viewer::run() {
    std::unique_ptr<KeyScript> script;
    if (!options_.keys.empty()) {
        script = std::make_unique<KeyScript>(parse_key_script(options_.keys), SDL_GetWindowID(window_.get()));
    }
    SDL_RendererInfo info{};
    if (SDL_GetRendererInfo(sdl_renderer_.get(), &info) == 0 && info.name) sdl_renderer_name_ = info.name;

    using clock = std::chrono::steady_clock;
    auto previous = clock::now();
    for (int frame = 0; options_.frames == 0 || frame < options_.frames; ++frame) {
        if (script) script->before_frame(frame);
        if (frame == 1 && !options_.click.empty()) {
            const auto [x, y] = parse_click(options_.click);
            push_click(x, y);
        }
        SDL_Event event;
        while (SDL_PollEvent(&event)) {
            ImGui_ImplSDL2_ProcessEvent(&event);
            handle(event);
        }
        if (quit_) break;

        // Frame-rate independence: the camera and the snow advance by the measured frame time
        // (or --dt); the first frame has none behind it.
        const auto now = clock::now();
        const double measured = frame == 0 ? 0.0 : std::chrono::duration<double>(now - previous).count();
        previous = now;
        if (frame > 0) {
            frame_ms_[std::size_t(history_next_)] = float(measured * 1000.0);
            sum_frame_ms_ += measured * 1000.0;
            history_next_ = (history_next_ + 1) % history_length;
            history_count_ = std::min(history_count_ + 1, history_length);
        }
        const float dt = float(options_.dt > 0.0 ? options_.dt : measured);
        const scene::Camera before = settings_.camera;
        settings_.camera.update(camera_input(), dt);
        const bool moving = !(settings_.camera == before);
        if (time_runs_) settings_.time += dt;

        const int wanted_lanes = one_lane_ ? 1 : (lanes_ == 1 ? 0 : lanes_);
        if (wanted_threads_ != threads_ || wanted_lanes != lanes_) {
            threads_ = wanted_threads_;
            lanes_ = wanted_lanes;
            frame_ = nullptr;
            frame_renderer_ = std::make_unique<scene::FrameRenderer>(threads_, std::filesystem::path(), lanes_);
        }
        resize_to_output();
        // A frame is rendered when anything it depends on changed; a still camera with the snow
        // frozen shows the last one again (the GUI is still drawn anew over it).
        // What this frame shows: the window's size, or half of it while the camera moves.
        scene::FrameSettings wanted = settings_;
        if (moving && preview_while_moving_ && view_ == 0) {
            wanted.width = std::max(1, settings_.width / 2);
            wanted.height = std::max(1, settings_.height / 2);
        }
        reused_ = frame_ && !render_every_frame_ && rendered_ == wanted && rendered_view_ == view_;
        if (!reused_ && view_ != 0) {
            try {
                view_image_ = scene::render_view(*frame_renderer_, settings_, scene::BufferView(view_));
            } catch (const std::invalid_argument& e) {
                pick_error_ = e.what();
                view_ = 0;
            }
        }
        rendered_view_ = view_;
        if (!reused_) {
            frame_ = &frame_renderer_->render(wanted, &stats_);
            rendered_ = wanted;
            previewed_ = !(wanted.width == settings_.width && wanted.height == settings_.height);
            ++frames_rendered_;
            frames_previewed_ += previewed_ ? 1 : 0;
            sum_render_ms_ += stats_.total_milliseconds();
        }
        const raster::Surface& back_buffer = *frame_;
        if (back_buffer.width() != rendered_.width || back_buffer.height() != rendered_.height ||
            back_buffer.format() != composed_.format()) {
            throw std::logic_error("the frame renderer returned a " + std::to_string(back_buffer.width()) + " x " +
                                   std::to_string(back_buffer.height()) + " " +
                                   std::string(raster::format_name(back_buffer.format())) + " back buffer for a " +
                                   std::to_string(rendered_.width) + " x " + std::to_string(rendered_.height) +
                                   " R8G8B8A8_UNORM frame");
        }
        compose(back_buffer);

        ImGui_ImplSDL2_NewFrame();
        ImGui::NewFrame();
        if (show_gui_) build_panel();
        if (show_gui_ && history_) history_panel(*history_);
        ImGui::Render();
        if (show_gui_) {
            const auto gui_start = clock::now();
            gui_renderer_.render(ImGui::GetDrawData(), composed_);
            last_gui_ms_ = std::chrono::duration<double, std::milli>(clock::now() - gui_start).count();
            sum_gui_ms_ += last_gui_ms_;
            ++gui_frames_;
        }
        ++frames_run_;

        if (SDL_UpdateTexture(texture_.get(), nullptr, composed_.bytes().data(), composed_.width() * 4) != 0) {
            throw std::runtime_error(std::string("SDL_UpdateTexture failed: ") + SDL_GetError());
        }
        SDL_RenderClear(sdl_renderer_.get());
        SDL_RenderCopy(sdl_renderer_.get(), texture_.get(), nullptr, nullptr);
        const bool last_frame = options_.frames > 0 && frame + 1 == options_.frames;
        if (last_frame && !options_.screenshot.empty()) save_screenshot(options_.screenshot);
        SDL_RenderPresent(sdl_renderer_.get());
        // Nothing rendered: do not spin; about 60 presented frames a second (not with --dt,
        // whose runs are scripted).
        if (reused_ && options_.dt <= 0.0) {
            const double spent = std::chrono::duration<double, std::milli>(clock::now() - now).count();
            if (spent < 16.0) SDL_Delay(Uint32(16.0 - spent));
        }
    }
    if (options_.print_pose) std::cout << pose_string(settings_.camera) << std::endl;
    if (options_.stats && frames_run_ > 0) {
        std::cerr << std::fixed << std::setprecision(2) << "tessera view: " << frames_run_ << " frames at "
                  << settings_.width << " x " << settings_.height << ", mean frame "
                  << (frames_run_ > 1 ? sum_frame_ms_ / double(frames_run_ - 1) : 0.0) << " ms, "
                  << frames_rendered_ << " rendered (" << frames_previewed_
                  << " at half resolution while moving) in a mean "
                  << (frames_rendered_ > 0 ? sum_render_ms_ / double(frames_rendered_) : 0.0) << " ms, GUI "
                  << (gui_frames_ > 0 ? sum_gui_ms_ / double(gui_frames_) : 0.0) << " ms ("
                  << gui_renderer_.last_stats().pixels_shaded << " GUI pixels in the last frame)\n";
    }
}

/// Opens the window (with a message naming the missing display when it cannot), then runs.
void run_viewer(const ViewOptions& options) {
    // Refuse bad values before a window opens.
    if (!options.keys.empty()) (void)parse_key_script(options.keys);
    if (!options.click.empty()) (void)parse_click(options.click);
    (void)options.frame.settings();
    if (!options.screenshot.empty()) {
        const std::filesystem::path dir = std::filesystem::path(options.screenshot).parent_path();
        if (!dir.empty() && !std::filesystem::is_directory(dir)) {
            throw std::invalid_argument("--screenshot " + options.screenshot + ": the directory '" + dir.string() +
                                        "' does not exist");
        }
    }
    Viewer viewer(options);
    viewer.run();
}

}  // namespace

void add_view_command(CLI::App& app) {
    auto options = std::make_shared<ViewOptions>();
    CLI::App* view = app.add_subcommand(
        "view", "Show the frame in a window with the seed's controls and a GUI panel (needs a display)");
    view->footer(
        "Controls: W/S forward/back, A/D left/right, Q/E down/up, arrows rotate, Space toggles arrow-key\n"
        "and mouse rotation, F1 hides the panel, Esc quits. Without a display use `tessera render`, or\n"
        "run the viewer under Xvfb: xvfb-run -a tessera view");
    add_frame_options(*view, options->frame);
    view->add_flag("--no-gui", options->no_gui, "Hide the GUI panel (F1 toggles it)");
    view->add_flag("--freeze-time", options->freeze_time, "The snow does not fall (time stays at --time)");
    view->add_option("--dt", options->dt,
                     "Advance by this many seconds per frame instead of the measured frame time (reproducible runs)")
        ->check(number_in(1.0e-6, 10.0));
    CLI::Option* frames =
        view->add_option("--frames", options->frames, "Run this many frames, then exit (default: until closed)")
            ->check(CLI::Range(1, 100000000));
    view->add_option("--screenshot", options->screenshot, "After the last frame save the window's content as PNG")
        ->needs(frames);
    view->add_option("--keys", options->keys,
                     "Scripted keys, KEYS:FRAMES steps, e.g. \"w:10,-:5,w+left:3\" (w a s d q e up down left right "
                     "space, '+' joins, '-' none)")
        ->check(non_empty("the --keys script"));
    view->add_option("--click", options->click,
                     "A scripted left click at window pixel X,Y after the first frame (picks that pixel's history)");
    view->add_flag("--print-pose", options->print_pose, "Print the final camera pose x,y,z,yaw,pitch to stdout");
    view->add_flag("--stats", options->stats, "Print mean frame, render and GUI times to stderr at exit");
    view->add_flag("--no-preview", options->no_preview,
                   "Render at full resolution while the camera moves too (default: half the window's width and "
                   "height while it moves, full size once it stops)");
    view->callback([options] { run_viewer(*options); });
}

}  // namespace tessera::apps
