// The fixed-function steps between the last geometry stage and setup, on vertices as floats:
// clipping, the divide by w, the viewport transform, and handing primitives to setup.
#pragma once

#include <cstdint>
#include <span>

#include "raster/clipper.hpp"
#include "raster/primitive_buffer.hpp"
#include "raster/state.hpp"

namespace tessera::pipeline {

/// Divide by w and viewport transform (D3D11: y flips, pixel (0, 0) at the top-left corner).
raster::ScreenVertex project(const float* clip_position, const raster::Viewport& viewport);

/// What clip_and_setup dropped before setup, added up over a draw for DrawStats.
struct FrontEndCounters {
    std::uint64_t non_finite = 0;    ///< primitives dropped for a NaN or infinite position
    std::uint64_t clipped_away = 0;  ///< primitives wholly outside the clip volume
};

/// Clips one point, line or triangle (vertices of `stride` floats, position first) and hands
/// what is left to setup: a clipped triangle becomes a fan.
void clip_and_setup(std::span<const float* const> vertices, int stride, std::uint32_t primitive_id,
                    const raster::Viewport& viewport, const raster::GuardBand& band, raster::ClipBuffer& scratch,
                    raster::PrimitiveBuffer& out, FrontEndCounters& counters);

}  // namespace tessera::pipeline
