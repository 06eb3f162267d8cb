// A small lit, textured, depth-tested scene that exercises the draw path end to end while the
// snowfield is being built: a ground plane, a cube and a sphere under one directional light.
#pragma once

#include <glm/vec3.hpp>

#include "pipeline/pipeline.hpp"
#include "raster/surface.hpp"

namespace tessera::scene {

struct TestSceneOptions {
    int width = 1280;
    int height = 720;
    bool wireframe = false;
    glm::vec3 eye{0.0f, 4.0f, -8.0f};
    glm::vec3 forward{0.0f, -0.45f, 1.0f};
};

/// Renders the test scene into a new R8G8B8A8_UNORM surface. Throws std::invalid_argument for
/// a size outside 1 .. 16384.
raster::Surface render_test_scene(const TestSceneOptions& options, pipeline::Renderer& renderer,
                                  pipeline::DrawStats* stats = nullptr);

}  // namespace tessera::scene
