// `tessera render`: the snowfield's frame (scene/frame.hpp) to PNG, one frame or a camera path.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/commands.hpp"
#include "apps/camera_path_file.hpp"
#include "apps/frame_options.hpp"
#include "apps/interrupt.hpp"
#include "apps/validators.hpp"
#include "raster/surface.hpp"
#include "scene/buffer_views.hpp"
#include "scene/camera_path.hpp"
#include "scene/frame.hpp"
#include "scene/png_io.hpp"
#include "scene/surface_image.hpp"

namespace tessera::apps {

namespace {

using Clock = std::chrono::steady_clock;

/// frame.png -> frame_0007.png; the number has at least 4 digits.
std::filesystem::path numbered(const std::filesystem::path& out, int index, int count) {
    const int digits = std::max(4, int(std::to_string(std::max(count - 1, 0)).size()));
    std::string number = std::to_string(index);
    number.insert(0, std::size_t(std::max(0, digits - int(number.size()))), '0');
    const std::string extension = out.has_extension() ? out.extension().string() : std::string(".png");
    std::filesystem::path result = out;
    result.replace_filename(out.stem().string() + "_" + number + extension);
    return result;
}

/// Fails before any rendering when the output names a folder or its folder does not exist.
void check_output(const std::filesystem::path& out) {
    const std::filesystem::path dir = out.parent_path();
    std::error_code error;
    if (!out.has_filename() || std::filesystem::is_directory(out, error))
        throw std::runtime_error("--out " + out.string() + " names a folder; give a file, such as " +
                                 (out / "frame.png").lexically_normal().string());
    if (!dir.empty() && !std::filesystem::is_directory(dir, error))
        throw std::runtime_error("cannot write " + out.string() + ": the folder " + dir.string() + " does not exist");
}

/// The per-pass table of --stats.
void print_stats(std::ostream& os, const scene::FrameStats& stats, int frames) {
    char line[256];
    std::snprintf(line, sizeof line, "%-16s %10s %9s %9s %12s %14s\n", "pass", "ms", "patches", "culled",
                  "primitives", "pixels shaded");
    os << line;
    for (const scene::PassStats& p : stats.passes) {
        std::snprintf(line, sizeof line, "%-16s %10.2f %9llu %9llu %12llu %14llu\n", p.name.c_str(), p.milliseconds,
                      (unsigned long long)p.patches_drawn(), (unsigned long long)p.draws.patches_culled,
                      (unsigned long long)p.draws.rasterized, (unsigned long long)p.draws.pixels_shaded);
        os << line;
    }
    const pipeline::DrawStats t = stats.total();
    std::uint64_t patches = 0;
    for (const scene::PassStats& p : stats.passes) patches += p.patches_drawn();
    std::snprintf(line, sizeof line, "%-16s %10.2f %9llu %9llu %12llu %14llu\n", "total", stats.total_milliseconds(),
                  (unsigned long long)patches, (unsigned long long)t.patches_culled, (unsigned long long)t.rasterized,
                  (unsigned long long)t.pixels_shaded);
    os << line;
    if (frames > 1) os << "(ms: mean over " << frames << " frames; counts: the last frame)\n";
    os << "patches: terrain patches drawn / culled by the frustum test; primitives: triangles, lines and "
          "points rasterized; ms per pass, wall clock\n";
}

void progress(int done, int total, double elapsed_s) {
    constexpr int bar = 30;
    const int filled = total > 0 ? done * bar / total : bar;
    const double left = done > 0 ? elapsed_s / done * (total - done) : 0.0;
    std::string text = "\r[" + std::string(std::size_t(filled), '#') + std::string(std::size_t(bar - filled), '.') + "] ";
    char tail[96];
    std::snprintf(tail, sizeof tail, "%d/%d frames, %.1f s elapsed, %.1f s left", done, total, elapsed_s, left);
    std::cerr << text << tail << (done == total ? "\n" : "") << std::flush;
}

}  // namespace

void add_render_command(CLI::App& app) {
    struct Options {
        FrameOptions frame;
        bool stats = false;
        std::string assets;
        std::string out = "frame.png";
        int frames = 1;
        std::string path;
        std::string view = "frame";
    };
    auto options = std::make_shared<Options>();
    CLI::App* render = app.add_subcommand(
        "render", "Render the snowfield (the canonical frame by default) to a PNG file, or a camera path to "
                  "numbered PNG files");
    add_frame_options(*render, options->frame);
    render->add_option("--assets", options->assets,
                       "Folder with heightmap.png, normalmap.png, terrain.png, snowflake.png (default: the source "
                       "tree's assets/)");
    render->add_option("--out", options->out, "Output PNG file; with --frames, numbered: NAME_0000.png ...")
        ->capture_default_str();
    render->add_flag("--stats", options->stats, "Print per-pass time, patches, primitives and pixels to stdout");
    CLI::Option* frames = render->add_option("--frames", options->frames, "Frames along the camera path (1..1000000)")
                              ->check(whole_number_in(1, 1000000));
    CLI::Option* path = render->add_option(
        "--path", options->path,
        "Camera path JSON: {\"poses\": [{\"t\": 0, \"camera\": [x,y,z,yaw,pitch]}, ...]}, t in seconds, strictly "
        "increasing; frame i of N is at t_i = t_first + (t_last - t_first) i / (N - 1), its pose interpolated "
        "linearly, its snow at --time + t_i");
    std::string view_names;
    for (const std::string_view name : scene::buffer_view_names()) view_names += (view_names.empty() ? "" : ", ") + std::string(name);
    render
        ->add_option("--view", options->view,
                     "Write a buffer view in place of the frame: " + view_names +
                         " (targets of the passes, terrain diagnostics; README: buffer views)")
        ->check(CLI::IsMember(std::vector<std::string>(scene::buffer_view_names().begin(), scene::buffer_view_names().end())))
        ->capture_default_str();
    frames->needs(path);
    path->needs(frames);

    render->callback([options] {
        scene::FrameSettings settings = options->frame.settings();
        const std::filesystem::path out = options->out;
        check_output(out);
        std::optional<scene::CameraPath> camera_path;
        if (!options->path.empty()) camera_path = load_camera_path(options->path);
        if (!options->assets.empty()) {
            std::error_code error;
            if (!std::filesystem::is_directory(options->assets, error))
                throw std::runtime_error("--assets " + options->assets + ": not a readable folder");
        }

        // Every frame's pose, time and matrices are checked before the first is written.
        const float aspect = float(settings.width) / float(settings.height);
        if (camera_path) camera_path->check_frames(options->frames, options->frame.time, aspect);
        else scene::check_matrices(settings.camera, aspect);

        scene::FrameRenderer renderer(options->frame.threads, options->assets, options->frame.lane_count());
        scene::FrameStats frame_stats, sums;
        const scene::BufferView view = *scene::parse_buffer_view(options->view);
        // The frame (with its stats), or a buffer view of it.
        const auto image = [&] {
            if (view != scene::BufferView::Frame) return scene::render_view(renderer, settings, view);
            return scene::to_image(renderer.render(settings, &frame_stats));
        };
        if (!camera_path) {
            scene::save_png(out, image());
            if (options->stats) print_stats(std::cout, frame_stats, 1);
            return;
        }
        const int count = options->frames;
        const Clock::time_point start = Clock::now();
        // Ctrl-C lets the frame being written finish (each is written atomically), then stops.
        const InterruptGuard interrupt;
        progress(0, count, 0.0);
        for (int i = 0; i < count; ++i) {
            try {
                const float t = camera_path->frame_time(i, count);
                settings.camera = camera_path->at(t);
                settings.time = options->frame.time + t;
                scene::save_png(numbered(out, i, count), image());
            } catch (...) {
                std::cerr << "\n";  // the error goes on a line of its own, not after the progress bar
                throw;
            }
            if (i == 0) sums = frame_stats;
            else
                for (std::size_t p = 0; p < sums.passes.size() && p < frame_stats.passes.size(); ++p)
                    sums.passes[p].milliseconds += frame_stats.passes[p].milliseconds;
            progress(i + 1, count, std::chrono::duration<double>(Clock::now() - start).count());
            if (interrupt.requested() && i + 1 < count) {
                std::cerr << "\ninterrupted: " << i + 1 << " of " << count << " frames complete ("
                          << numbered(out, 0, count).string() << " .. " << numbered(out, i, count).string() << ")\n";
                throw Interrupted();
            }
        }
        if (options->stats) {
            for (std::size_t p = 0; p < sums.passes.size() && p < frame_stats.passes.size(); ++p)
                frame_stats.passes[p].milliseconds = sums.passes[p].milliseconds / count;
            print_stats(std::cout, frame_stats, count);
        }
        std::cerr << "wrote " << numbered(out, 0, count).string() << " .. " << numbered(out, count - 1, count).string()
                  << "\n";
    });
}

}  // namespace tessera::apps
