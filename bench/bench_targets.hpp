// A colour target, a depth buffer, a renderer and its state for benchmarks, in one place.
#pragma once

#include "pipeline/pipeline.hpp"

namespace tessera::bench {

struct BenchTargets {
    raster::Surface colour;
    raster::Surface depth;
    pipeline::RenderTargets targets;
    pipeline::PipelineState state;
    pipeline::Renderer renderer;

    /// lanes: the pixel stage's (pipeline::RendererOptions::lanes; 0 the native width).
    BenchTargets(int width, int height, raster::Format colour_format, int threads, int lanes = 0)
        : colour(width, height, colour_format),
          depth(width, height, raster::Format::D32_FLOAT),
          renderer({threads, raster::TileBins::default_tile_size, lanes}) {
        targets.color[0] = &colour;
        targets.depth = &depth;
        state.viewport = pipeline::full_viewport(width, height);
        state.rasterizer.cull = raster::CullMode::None;
    }
};

}  // namespace tessera::bench
