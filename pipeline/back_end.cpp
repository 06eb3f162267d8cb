#include "pipeline/back_end.hpp"

namespace tessera::pipeline {

// Built for AVX2 (popcnt, wider compares and selects) and the baseline, chosen at load time;
// flatten, so that the rasterizer inlined into it is built for each as well.
TESSERA_AVX2_CLONES [[gnu::flatten]] std::uint64_t depth_only_tile(const PipelineState& state, const RenderTargets& targets,
                                                  const raster::SetupBuffer& setup,
                                                  std::span<const std::uint32_t> indices, const raster::Rect& rect) {
    const detail::TileDepth depth(state, targets);
    const auto primitives = setup.primitives();
    std::uint64_t passed = 0;
    if (!indices.empty()) depth.prefetch(rect);
    for (const std::uint32_t index : indices) {
        const raster::PrimitiveSetup& prim = primitives[index];
        const float* planes = setup.planes(prim);
        raster::rasterize(prim, rect, [&](const raster::QuadFragment& q) {
            const unsigned mask = depth ? depth.test_quad(q.x, q.y, detail::eval_plane_quad(planes, 0, q), q.mask) : q.mask;
            passed += unsigned(__builtin_popcount(mask));
        });
    }
    return passed;
}

}  // namespace tessera::pipeline
