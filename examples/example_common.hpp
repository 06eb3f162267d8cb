// What the three examples share: the command line (one argument, the PNG to write), error
// reporting, a colour and depth target pair, a camera, and writing the colour target as a PNG.
// Nothing here is specific to a shader: the shaders are in cube.cpp, tessellation.cpp, fur.cpp.
#pragma once

#include <cstdio>
#include <exception>
#include <filesystem>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "pipeline/pipeline.hpp"
#include "raster/surface.hpp"
#include "scene/png_io.hpp"
#include "scene/surface_image.hpp"

namespace examples {

using namespace tessera;

inline constexpr int width = 256, height = 256;

/// What OMSetRenderTargets binds here: an RGBA8 colour target (what the PNG gets) and a 32-bit
/// float depth buffer, cleared to `background` and to the far plane.
struct Targets {
    raster::Surface colour{width, height, raster::Format::R8G8B8A8_UNORM};
    raster::Surface depth{width, height, raster::Format::D32_FLOAT};

    explicit Targets(glm::vec4 background) {
        colour.clear(background);
        depth.clear(glm::vec4(1.0f));
    }
    pipeline::RenderTargets bind() {
        pipeline::RenderTargets targets;
        targets.color[0] = &colour;
        targets.depth = &depth;
        return targets;
    }
};

/// D3D11's defaults over the whole target: solid triangle lists, back faces (counter-clockwise
/// on screen) culled, depth test Less with writes, no blending.
inline pipeline::PipelineState default_state() {
    pipeline::PipelineState state;
    state.viewport = pipeline::full_viewport(width, height);
    return state;
}

/// A camera at `eye` looking at `target`: D3D's left-handed view and a 45-degree projection with
/// clip z in [0, w]. (Tessera's GLM_FORCE_* definitions make plain glm::lookAt and glm::perspective
/// mean the same; the LH_ZO names say it.)
inline glm::mat4 view_projection(glm::vec3 eye, glm::vec3 target) {
    const glm::mat4 view = glm::lookAtLH(eye, target, glm::vec3(0.0f, 1.0f, 0.0f));
    const glm::mat4 projection = glm::perspectiveLH_ZO(glm::radians(45.0f), float(width) / float(height), 0.1f, 100.0f);
    return projection * view;
}

/// The main() of an example: `program OUT.png`. Calls render(targets), then writes the colour
/// target to OUT.png. Returns 0, or 1 with a message on stderr for a bad command line or any
/// exception (an invalid draw, an unwritable file).
template <class Render>
int run(int argc, char** argv, glm::vec4 background, Render render) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: %s OUT.png\n", argc > 0 ? argv[0] : "example");
        return 1;
    }
    try {
        Targets targets(background);
        render(targets);
        scene::save_png(std::filesystem::path(argv[1]), scene::to_image(targets.colour));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", argv[0], e.what());
        return 1;
    }
    return 0;
}

}  // namespace examples
