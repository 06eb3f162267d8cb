#include "raster/clipper.hpp"

#include <cmath>
#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "raster/fixed_point.hpp"

namespace tessera::raster {

namespace {

// A w this small has no meaningful 1/w; the plane w >= min_w keeps the divide finite.
constexpr float min_w = 1e-6f;

enum Plane { Near, Far, Left, Right, Bottom, Top, MinW, PlaneCount };

float distance(Plane plane, const float* v, const GuardBand& b) {
    const float x = v[0], y = v[1], z = v[2], w = v[3];
    switch (plane) {
    case Near: return z;
    case Far: return w - z;
    case Left: return x - b.x_min * w;
    case Right: return b.x_max * w - x;
    case Bottom: return y - b.y_min * w;
    case Top: return b.y_max * w - y;
    case MinW: return w - min_w;
    case PlaneCount: break;
    }
    return 0.0f;
}

/// Puts a new vertex exactly on its plane, which rounding in the interpolation may miss.
void place_on_plane(Plane plane, float* v, const GuardBand& b) {
    switch (plane) {
    case Near: v[2] = 0.0f; break;
    case Far: v[2] = v[3]; break;
    case Left: v[0] = b.x_min * v[3]; break;
    case Right: v[0] = b.x_max * v[3]; break;
    case Bottom: v[1] = b.y_min * v[3]; break;
    case Top: v[1] = b.y_max * v[3]; break;
    case MinW: v[3] = std::max(v[3], min_w); break;
    case PlaneCount: break;
    }
}

}  // namespace

GuardBand guard_band(const Viewport& v) {
    const float hw = v.width * 0.5f, hh = v.height * 0.5f;
    const float cx = v.top_left_x + hw, cy = v.top_left_y + hh;
    // Screen x = cx + hw * ndc_x must stay within +-guard_band_pixels; y is flipped, symmetric.
    return {(-guard_band_pixels - cx) / hw, (guard_band_pixels - cx) / hw, (cy - guard_band_pixels) / hh,
            (cy + guard_band_pixels) / hh};
}

bool has_non_finite_position(const float* v) {
    return !(std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]) && std::isfinite(v[3]));
}

namespace {
/// Bit p set where the vertex lies outside plane p.
unsigned outcode(const float* v, const GuardBand& b) {
    const float x = v[0], y = v[1], z = v[2], w = v[3];
    return unsigned(z < 0.0f) << Near | unsigned(w - z < 0.0f) << Far | unsigned(x - b.x_min * w < 0.0f) << Left |
           unsigned(b.x_max * w - x < 0.0f) << Right | unsigned(y - b.y_min * w < 0.0f) << Bottom |
           unsigned(b.y_max * w - y < 0.0f) << Top | unsigned(w - min_w < 0.0f) << MinW;
}
}  // namespace

bool inside_clip_volume(const float* v, const GuardBand& band) { return outcode(v, band) == 0; }

int clip_primitive(std::span<const float* const> in, int stride, const GuardBand& band, ClipBuffer& out,
                   const float* (&result)[max_clipped_vertices]) {
    if (stride < 4 || stride > max_vertex_floats) {
        throw std::invalid_argument("vertex of " + std::to_string(stride) + " floats: must be 4 .. " +
                                    std::to_string(max_vertex_floats));
    }
    const int count = int(in.size());
    unsigned all_outside = ~0u, any_outside = 0;
    for (const float* v : in) {
        const unsigned code = outcode(v, band);
        all_outside &= code;
        any_outside |= code;
    }
    if (all_outside) return 0;  // wholly outside one plane
    if (any_outside == 0) {
        for (int i = 0; i < count; ++i) result[i] = in[std::size_t(i)];
        return count;
    }
    if (count == 1) return 0;
    const std::size_t bytes = std::size_t(stride) * sizeof(float);

    // Sutherland-Hodgman, ping-ponging between out and a scratch polygon.
    ClipBuffer scratch;
    ClipBuffer* src = &scratch;
    ClipBuffer* dst = &out;
    for (int i = 0; i < count; ++i) std::memcpy(src->vertex(i), in[std::size_t(i)], bytes);
    int n = count;
    for (int p = 0; p < PlaneCount; ++p) {
        if (!(any_outside & (1u << p))) continue;
        int m = 0;
        // A segment is an open polygon: its closing edge would duplicate it.
        const int edges = n == 2 ? 1 : n;
        for (int i = 0; i < edges; ++i) {
            const float* a = src->vertex(i);
            const float* b = src->vertex((i + 1) % n);
            const float da = distance(Plane(p), a, band), db = distance(Plane(p), b, band);
            const bool a_in = da >= 0.0f, b_in = db >= 0.0f;
            if (a_in) std::memcpy(dst->vertex(m++), a, bytes);
            if (a_in != b_in) {
                const float* from = a_in ? a : b;
                const float* to = a_in ? b : a;
                const float d_from = a_in ? da : db, d_to = a_in ? db : da;
                const float t = d_from / (d_from - d_to);
                float* v = dst->vertex(m++);
                for (int k = 0; k < stride; ++k) v[k] = from[k] + t * (to[k] - from[k]);
                place_on_plane(Plane(p), v, band);
            }
            if (n == 2 && b_in) std::memcpy(dst->vertex(m++), b, bytes);
        }
        n = m;
        if (n < (count == 2 ? 2 : 3)) return 0;
        std::swap(src, dst);
    }
    if (src != &out) {
        for (int i = 0; i < n; ++i) std::memcpy(out.vertex(i), src->vertex(i), bytes);
    }
    for (int i = 0; i < n; ++i) result[i] = out.vertex(i);
    return n;
}

}  // namespace tessera::raster
