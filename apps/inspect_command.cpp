// `tessera inspect --pixel X,Y`: the frame rendered once more with capture at one pixel, and its
// history pass by pass (scene/pixel_history.hpp), as text or JSON.
#include <charconv>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>

#include "apps/commands.hpp"
#include "apps/frame_options.hpp"
#include "apps/history_format.hpp"
#include "scene/frame.hpp"
#include "scene/pixel_history.hpp"

namespace tessera::apps {

namespace {

/// "X,Y" in decimal digits.
std::pair<int, int> parse_pixel(const std::string& text) {
    const auto comma = text.find(',');
    int v[2] = {0, 0};
    const std::string parts[2] = {text.substr(0, comma), comma == std::string::npos ? "" : text.substr(comma + 1)};
    for (int i = 0; i < 2; ++i) {
        const std::string& p = parts[i];
        const auto [ptr, error] = std::from_chars(p.data(), p.data() + p.size(), v[i]);
        if (comma == std::string::npos || p.empty() || ptr != p.data() + p.size() || error != std::errc())
            throw std::invalid_argument("--pixel '" + text + "' is not X,Y in whole numbers");
    }
    return {v[0], v[1]};
}

}  // namespace

void add_inspect_command(CLI::App& app) {
    struct Options {
        FrameOptions frame;
        std::string pixel;
        std::string format = "text";
        std::string assets;
    };
    auto options = std::make_shared<Options>();
    CLI::App* inspect = app.add_subcommand(
        "inspect", "Pixel history: render the frame with capture at one pixel and print, pass by pass, every fragment "
                   "that reached it");
    add_frame_options(*inspect, options->frame);
    inspect->add_option("--pixel", options->pixel, "The pixel X,Y (0,0 top left)")->required();
    inspect->add_option("--format", options->format, "text or json")
        ->check(CLI::IsMember({"text", "json"}))
        ->capture_default_str();
    inspect->add_option("--assets", options->assets, "Folder with the four asset PNGs (as for render)");
    inspect->callback([options] {
        const scene::FrameSettings settings = options->frame.settings();
        const auto [x, y] = parse_pixel(options->pixel);
        if (!options->assets.empty()) {
            std::error_code error;
            if (!std::filesystem::is_directory(options->assets, error))
                throw std::runtime_error("--assets " + options->assets + ": not a readable folder");
        }
        scene::FrameRenderer renderer(options->frame.threads, options->assets, options->frame.lane_count());
        scene::PixelHistory history;
        try {
            history = scene::inspect_pixel(renderer, settings, x, y);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(std::string("--pixel: ") + e.what());
        }
        if (options->format == "json") std::cout << history_json(history).dump(2) << "\n";
        else std::cout << history_text(history);
    });
}

}  // namespace tessera::apps
