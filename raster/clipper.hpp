// Clipping in homogeneous space: against 0 <= z <= w always, against x and y only beyond the
// guard band, so that snapped coordinates stay inside the fixed-point range.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "raster/state.hpp"

namespace tessera::raster {

/// A vertex is a position (x, y, z, w) followed by its attributes: at most D3D11's 32 vec4
/// output registers.
inline constexpr int max_vertex_floats = 128;
/// A triangle clipped by 7 planes has at most 3 + 7 vertices.
inline constexpr int max_clipped_vertices = 10;

/// Where x and y get clipped, as multiples of w: beyond these the snapped screen coordinates
/// would leave the fixed-point range.
struct GuardBand {
    /// Clip-space bounds of x / w and y / w; the defaults are the viewport itself.
    ///@{
    float x_min = -1.0f, x_max = 1.0f, y_min = -1.0f, y_max = 1.0f;
    ///@}
};
/// The guard band of a viewport: x / w and y / w at which a vertex lands guard_band_pixels from
/// the render target's origin.
GuardBand guard_band(const Viewport& viewport);

/// Room for one clipped polygon, reused across primitives so that clipping never allocates.
struct ClipBuffer {
    /// max_clipped_vertices vertices of max_vertex_floats floats each.
    std::array<float, max_clipped_vertices * max_vertex_floats> floats;
    /// The floats of vertex i.
    ///@{
    float* vertex(int i) { return floats.data() + std::size_t(i) * max_vertex_floats; }
    const float* vertex(int i) const { return floats.data() + std::size_t(i) * max_vertex_floats; }
    ///@}
};

/// True when any of a vertex's position components is NaN or infinite.
bool has_non_finite_position(const float* vertex);

/// True where no plane of clip_primitive (the guard band's, near, far, the minimum w) has the
/// vertex (position first) outside it: a primitive of such vertices needs no clipping.
bool inside_clip_volume(const float* vertex, const GuardBand& band);

/// Clips a point (1), line (2) or triangle (3) whose vertices are `stride` floats each (position
/// first) and returns the vertex count of what is left (0 when nothing is), with `result`
/// pointing at its vertices: the input itself when no plane cuts it (the common case, which
/// copies nothing), else the clipped polygon (or segment) in out. Every attribute is
/// interpolated with the position. A new vertex on a clipped edge is computed from the edge's
/// inside end towards its outside end, so that the two triangles sharing an edge get the same
/// vertex and no crack.
int clip_primitive(std::span<const float* const> vertices, int stride, const GuardBand& band, ClipBuffer& out,
                   const float* (&result)[max_clipped_vertices]);

}  // namespace tessera::raster
