// The frame: the ordered passes of SCENE.md, each named and timed. What `tessera render` and
// `tessera view` draw.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pipeline/pipeline.hpp"
#include "raster/surface.hpp"
#include "scene/camera.hpp"

namespace tessera::scene {

/// Everything a frame depends on besides the assets; the defaults are SCENE.md's canonical frame.
struct FrameSettings {
    int width = 1280;
    int height = 720;
    Camera camera{};
    float time = 0.0f;            ///< seconds; the snow falls with it
    bool depth_of_field = true;   ///< passes 2, 4 and 5
    bool wireframe = false;       ///< the terrain's triangles as lines
    bool shadows = true;
    bool pcf = false;             ///< 2 x 2 percentage-closer filtering of the shadow map
    float tessellation_distance = 10.0f;
    float near_factor = 16.0f;    ///< tessellation factor closer than the distance
    float far_factor = 2.0f;
};

struct PassStats {
    std::string name;
    double milliseconds = 0.0;
    pipeline::DrawStats draws;
};

struct FrameStats {
    std::vector<PassStats> passes;
    double total_milliseconds() const;
    pipeline::DrawStats total() const;
};

/// Renders frames; keeps its render targets and the renderer's arenas between frames.
class FrameRenderer {
public:
    /// threads: the renderer's worker count (0: the hardware's concurrency).
    explicit FrameRenderer(int threads = 0);

    /// Renders one frame and returns the back buffer (R8G8B8A8_UNORM, width x height). Throws
    /// std::invalid_argument naming a bad setting before any work starts.
    const raster::Surface& render(const FrameSettings& settings, FrameStats* stats = nullptr);

    pipeline::Renderer& renderer() { return renderer_; }

private:
    pipeline::Renderer renderer_;
    raster::Surface back_buffer_;
};

}  // namespace tessera::scene
