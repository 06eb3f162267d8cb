#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>

#include "apps/commands.hpp"
#include "raster/surface.hpp"
#include "scene/png_io.hpp"
#include "scene/surface_image.hpp"
#include "scene/frame.hpp"

namespace tessera::apps {

void add_render_command(CLI::App& app) {
    struct Options {
        int width = 1280, height = 720;
        std::string out = "frame.png";
        int threads = 0;
        bool wireframe = false, stats = false;
    };
    auto options = std::make_shared<Options>();
    CLI::App* render = app.add_subcommand("render", "Render one frame to a PNG file");
    const auto size = CLI::Range(1, raster::max_surface_dimension);
    render->add_option("--width", options->width, "Frame width in pixels")->check(size)->capture_default_str();
    render->add_option("--height", options->height, "Frame height in pixels")->check(size)->capture_default_str();
    render->add_option("--out", options->out, "Output PNG file")->capture_default_str();
    render->add_option("--threads", options->threads, "Worker threads (default: all cores)")
        ->check(CLI::Range(1, 256));
    render->add_flag("--wireframe", options->wireframe, "Draw triangles as lines");
    render->add_flag("--stats", options->stats, "Print draw statistics to stderr");
    render->callback([options] {
        scene::FrameSettings settings;
        settings.width = options->width;
        settings.height = options->height;
        settings.wireframe = options->wireframe;
        scene::FrameRenderer renderer(options->threads);
        scene::FrameStats frame_stats;
        const raster::Surface& frame = renderer.render(settings, &frame_stats);
        scene::save_png(options->out, scene::to_image(frame));
        if (options->stats) {
            const pipeline::DrawStats stats = frame_stats.total();
            std::cerr << "vertices shaded " << stats.vertices_shaded << ", primitives " << stats.primitives
                      << ", clipped away " << stats.clipped_away << ", culled " << stats.culled << ", rasterized "
                      << stats.rasterized << ", pixels shaded " << stats.pixels_shaded << "\n";
        }
    });
}

}  // namespace tessera::apps
