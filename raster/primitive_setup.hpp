// Setup: a primitive in screen space becomes fixed-point edge functions and a pixel bound,
// computed once per primitive, read by every tile it touches.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include "raster/state.hpp"

namespace tessera::raster {

/// A vertex after the divide by w and the viewport transform.
struct ScreenVertex {
    float x = 0.0f;      ///< pixels, right
    float y = 0.0f;      ///< pixels, down
    float z = 0.0f;      ///< depth after the viewport's MinDepth/MaxDepth mapping
    float inv_w = 1.0f;  ///< 1 / clip-space w, for perspective-correct interpolation
};

/// Which coverage rule a set-up primitive follows.
enum class PrimitiveKind : std::uint8_t { Triangle, Line, Point };

/// What the rasterizer needs of one primitive. Triangles: edge i is opposite vertex i,
/// E_i(p) = a_i * px + b_i * py + c_i at a 16.8 fixed-point sample position, oriented so that
/// the inside is positive; a sample is covered when E_i > threshold_i for all three, where the
/// threshold (-1 or 0) applies the top-left rule. Lines keep their snapped end points.
///
/// 104 bytes, what coverage reads first: the shadow pass writes and reads some 180,000 a frame,
/// so the size is memory traffic. A snapped coordinate fits in 25 bits (raster/fixed_point.hpp),
/// so a, b and the end points fit in 32; c, a sum of products, needs 64.
struct PrimitiveSetup {
    Rect bounds{};                      ///< pixels that may be covered (right, bottom exclusive)
    /// Triangles: the edge functions' coefficients and thresholds, per edge (see above).
    ///@{
    std::array<std::int32_t, 3> a{}, b{};
    std::array<std::int64_t, 3> c{};
    std::array<std::int8_t, 3> threshold{};
    ///@}
    PrimitiveKind kind = PrimitiveKind::Triangle;  ///< which rule rasterizes it
    bool front_face = true;             ///< SV_IsFrontFace (lines and points: true)
    bool x_major = true;                ///< lines: |dx| >= |dy|
    /// The three w are equal: the attribute planes are not divided by w (SetupBuffer).
    bool affine = false;
    float inv_area2 = 0.0f;             ///< triangles: 1 / (2 * area) in fixed-point units
    float inv_length2 = 0.0f;           ///< lines: 1 / |end - start|^2 in fixed-point units
    std::uint32_t attributes = 0;       ///< offset of this primitive's interpolation planes
    std::uint32_t primitive_id = 0;     ///< SV_PrimitiveID
    /// Lines and points: the snapped end points in 16.8 fixed point.
    ///@{
    std::int32_t x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    ///@}
};
static_assert(sizeof(PrimitiveSetup) == 104, "PrimitiveSetup's layout is memory traffic: keep it compact");

/// A vertex snapped to 16.8 fixed point (snap_to_fixed).
struct FixedPoint {
    std::int64_t x = 0;  ///< right, in 1/256 pixel
    std::int64_t y = 0;  ///< down, in 1/256 pixel
};

/// A triangle's vertices snapped to 16.8 fixed point, with twice its signed area in those units
/// (positive when clockwise on screen): what facing culling and setup both read, snapped once.
struct SnappedTriangle {
    std::array<FixedPoint, 3> p{};  ///< the vertices, in order
    std::int64_t area2 = 0;         ///< (p1 - p0) x (p2 - p0)
};

/// A vertex on screen with its position snapped (snap_to_fixed): what setup reads of a vertex
/// that several triangles share (a patch's domain points), snapped once.
struct SnappedVertex {
    ScreenVertex screen;   ///< as projected
    std::int32_t x = 0;    ///< screen.x snapped, in 1/256 pixel (25 bits: fixed_point.hpp)
    std::int32_t y = 0;    ///< screen.y snapped
};

/// Snaps a vertex (snap_to_fixed of x and y).
SnappedVertex snap_vertex(const ScreenVertex& v);

/// Snaps a triangle's vertices (snap_to_fixed) and computes its area.
SnappedTriangle snap_triangle(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2);

/// Twice the signed area of a snapped triangle in 16.8 units: positive when clockwise on screen.
std::int64_t snapped_area2(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2);

/// Sets up a triangle; nullopt when it has zero area after snapping or covers no pixel of clip.
/// The caller has culled by facing already; front_face is recorded for SV_IsFrontFace.
std::optional<PrimitiveSetup> setup_triangle(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2,
                                             const Rect& clip, bool front_face);
/// setup_triangle of a triangle snapped already.
std::optional<PrimitiveSetup> setup_triangle(const SnappedTriangle& t, const Rect& clip, bool front_face);

/// Sets up an aliased line (D3D11's diamond-exit rule); nullopt when it covers nothing of clip.
std::optional<PrimitiveSetup> setup_line(const ScreenVertex& v0, const ScreenVertex& v1, const Rect& clip);

/// Sets up a point: a one-pixel square centred on the vertex, rasterized by the triangle rules.
std::optional<PrimitiveSetup> setup_point(const ScreenVertex& v, const Rect& clip);

}  // namespace tessera::raster
