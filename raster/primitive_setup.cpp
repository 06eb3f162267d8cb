#include "raster/primitive_setup.hpp"

#include <algorithm>
#include <cstdlib>

#include "raster/fixed_point.hpp"

namespace tessera::raster {

namespace {

FixedPoint snap(const ScreenVertex& v) { return {snap_to_fixed(v.x), snap_to_fixed(v.y)}; }

/// Pixels whose centres lie in [lo, hi] (fixed point), as a half-open index range.
void centre_range(std::int64_t lo, std::int64_t hi, int& first, int& end) {
    // centre(i) = i*one + half >= lo  <=>  i >= ceil((lo - half) / one)
    first = int(-floor_div(-(lo - subpixel_half), subpixel_one));
    end = int(floor_div(hi - subpixel_half, subpixel_one)) + 1;
}

Rect clip_bounds(Rect bounds, const Rect& clip) { return intersect(bounds, clip); }

}  // namespace

SnappedVertex snap_vertex(const ScreenVertex& v) {
    const FixedPoint p = snap(v);
    return {v, std::int32_t(p.x), std::int32_t(p.y)};
}

SnappedTriangle snap_triangle(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2) {
    SnappedTriangle t{{snap(v0), snap(v1), snap(v2)}, 0};
    const std::array<FixedPoint, 3>& p = t.p;
    t.area2 = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[1].y - p[0].y) * (p[2].x - p[0].x);
    return t;
}

std::int64_t snapped_area2(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2) {
    return snap_triangle(v0, v1, v2).area2;
}

std::optional<PrimitiveSetup> setup_triangle(const ScreenVertex& v0, const ScreenVertex& v1, const ScreenVertex& v2,
                                             const Rect& clip, bool front_face) {
    return setup_triangle(snap_triangle(v0, v1, v2), clip, front_face);
}

std::optional<PrimitiveSetup> setup_triangle(const SnappedTriangle& t, const Rect& clip, bool front_face) {
    const std::array<FixedPoint, 3>& p = t.p;
    const std::int64_t area2 = t.area2;
    if (area2 == 0) return std::nullopt;

    PrimitiveSetup s;
    s.kind = PrimitiveKind::Triangle;
    s.front_face = front_face;
    const std::int64_t sign = area2 > 0 ? 1 : -1;
    for (int i = 0; i < 3; ++i) {
        const FixedPoint& from = p[(i + 1) % 3];
        const FixedPoint& to = p[(i + 2) % 3];
        // E(p) = (to - from) x (p - from), negated for counter-clockwise triangles so that the
        // inside is positive whatever the winding.
        const std::int64_t a = -(to.y - from.y) * sign;
        const std::int64_t b = (to.x - from.x) * sign;
        s.a[i] = std::int32_t(a);  // 26 bits: the difference of two snapped coordinates
        s.b[i] = std::int32_t(b);
        s.c[i] = -(a * from.x + b * from.y);
        // With the inside on the right of the edge's direction (dx, dy) = (b, -a) in y-down
        // screen space: a left edge runs upwards (dy < 0), a top edge runs rightwards (dy = 0, dx > 0).
        const bool top_left = a > 0 || (a == 0 && b > 0);
        s.threshold[i] = top_left ? -1 : 0;
    }
    s.inv_area2 = float(1.0 / double(area2 * sign));

    int x_first, x_end, y_first, y_end;
    centre_range(std::min({p[0].x, p[1].x, p[2].x}), std::max({p[0].x, p[1].x, p[2].x}), x_first, x_end);
    centre_range(std::min({p[0].y, p[1].y, p[2].y}), std::max({p[0].y, p[1].y, p[2].y}), y_first, y_end);
    s.bounds = clip_bounds(Rect{x_first, y_first, x_end, y_end}, clip);
    if (s.bounds.empty()) return std::nullopt;
    return s;
}

std::optional<PrimitiveSetup> setup_line(const ScreenVertex& v0, const ScreenVertex& v1, const Rect& clip) {
    const FixedPoint a = snap(v0), b = snap(v1);
    if (a.x == b.x && a.y == b.y) return std::nullopt;  // a zero-length line exits no diamond
    PrimitiveSetup s;
    s.kind = PrimitiveKind::Line;
    s.x0 = std::int32_t(a.x);  // snapped: 25 bits
    s.y0 = std::int32_t(a.y);
    s.x1 = std::int32_t(b.x);
    s.y1 = std::int32_t(b.y);
    const std::int64_t dx = b.x - a.x, dy = b.y - a.y;
    s.x_major = std::llabs(dx) >= std::llabs(dy);
    s.inv_length2 = float(1.0 / double(dx * dx + dy * dy));
    // A pixel's diamond reaches half a pixel from its centre.
    int x_first, x_end, y_first, y_end;
    centre_range(std::min(a.x, b.x) - subpixel_half, std::max(a.x, b.x) + subpixel_half, x_first, x_end);
    centre_range(std::min(a.y, b.y) - subpixel_half, std::max(a.y, b.y) + subpixel_half, y_first, y_end);
    s.bounds = clip_bounds(Rect{x_first, y_first, x_end, y_end}, clip);
    if (s.bounds.empty()) return std::nullopt;
    return s;
}

std::optional<PrimitiveSetup> setup_point(const ScreenVertex& v, const Rect& clip) {
    const FixedPoint p = snap(v);
    PrimitiveSetup s;
    s.kind = PrimitiveKind::Point;
    s.x0 = std::int32_t(p.x);
    s.y0 = std::int32_t(p.y);
    // The square [x - 1/2, x + 1/2) x [y - 1/2, y + 1/2): its left and top edges own their
    // pixel centres, so exactly one centre lies inside.
    const int px = int(floor_div(p.x - 1, subpixel_one));
    const int py = int(floor_div(p.y - 1, subpixel_one));
    s.bounds = clip_bounds(Rect{px, py, px + 1, py + 1}, clip);
    if (s.bounds.empty()) return std::nullopt;
    return s;
}

}  // namespace tessera::raster
