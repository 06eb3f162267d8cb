#include "scene/frame.hpp"

#include <chrono>

#include "scene/test_scene.hpp"

namespace tessera::scene {

double FrameStats::total_milliseconds() const {
    double ms = 0.0;
    for (const auto& p : passes) ms += p.milliseconds;
    return ms;
}

pipeline::DrawStats FrameStats::total() const {
    pipeline::DrawStats t;
    for (const auto& p : passes) t += p.draws;
    return t;
}

FrameRenderer::FrameRenderer(int threads) : renderer_({threads}) {}

const raster::Surface& FrameRenderer::render(const FrameSettings& settings, FrameStats* stats) {
    // Until the snowfield's passes exist: the test scene, seen from the settings' camera.
    const auto start = std::chrono::steady_clock::now();
    TestSceneOptions options{settings.width, settings.height, settings.wireframe, settings.camera.position(),
                             settings.camera.forward()};
    pipeline::DrawStats draws;
    back_buffer_ = render_test_scene(options, renderer_, &draws);
    if (stats) {
        const std::chrono::duration<double, std::milli> ms = std::chrono::steady_clock::now() - start;
        stats->passes = {{"scene", ms.count(), draws}};
    }
    return back_buffer_;
}

}  // namespace tessera::scene
