#include "pipeline/front_end.hpp"

#include <cmath>

namespace tessera::pipeline {

raster::ScreenVertex project(const float* p, const raster::Viewport& vp) {
    const float inv_w = 1.0f / p[3];
    const float nx = p[0] * inv_w, ny = p[1] * inv_w, nz = p[2] * inv_w;
    return {vp.top_left_x + (nx + 1.0f) * 0.5f * vp.width, vp.top_left_y + (1.0f - ny) * 0.5f * vp.height,
            vp.min_depth + nz * (vp.max_depth - vp.min_depth), inv_w};
}

namespace {
/// project, where the result is not NaN: float overflow in the clipper (w near FLT_MAX times
/// the guard band) can make a clipped vertex NaN, and D3D11 discards such a primitive
/// (functional spec 15.16.1).
bool project_defined(const float* clip_position, const raster::Viewport& viewport, raster::ScreenVertex& screen) {
    screen = project(clip_position, viewport);
    return !(std::isnan(screen.x) || std::isnan(screen.y) || std::isnan(screen.z));
}

/// The edges a triangle that no plane cut has in the wireframe outline: all three.
constexpr unsigned whole_outline = 7u;
}  // namespace

PreparedVertex prepare_vertex(const float* clip_position, const raster::Viewport& viewport,
                              const raster::GuardBand& band) {
    PreparedVertex prepared;
    prepared.accepted = !raster::has_non_finite_position(clip_position) &&
                        raster::inside_clip_volume(clip_position, band) &&
                        project_defined(clip_position, viewport, prepared.screen);
    return prepared;
}

void clip_and_setup_prepared(const float* const (&vertices)[3], const PreparedVertex* const (&prepared)[3], int stride,
                             std::uint32_t primitive_id, const raster::Viewport& viewport,
                             const raster::GuardBand& band, raster::ClipBuffer& scratch, raster::SetupBuffer& out,
                             FrontEndCounters& counters) {
    // (A stride clip_primitive refuses goes there for its error.)
    if (prepared[0]->accepted && prepared[1]->accepted && prepared[2]->accepted && stride >= 4 &&
        stride <= raster::max_vertex_floats) {
        // clip_and_setup's path for a triangle no plane cuts, its vertices' work done already.
        const raster::ScreenVertex v[3] = {prepared[0]->screen, prepared[1]->screen, prepared[2]->screen};
        const float* const a[3] = {vertices[0] + 4, vertices[1] + 4, vertices[2] + 4};
        out.add_triangle(v, a, primitive_id, whole_outline);
        return;
    }
    clip_and_setup(std::span<const float* const>(vertices), stride, primitive_id, viewport, band, scratch, out, counters);
}

void set_up_prepared_triangles(std::span<const std::uint32_t> indices, const float* vertices, int stride,
                               const PreparedVertex* prepared, std::span<const raster::SnappedVertex> snapped,
                               std::uint32_t primitive_id, const raster::Viewport& viewport,
                               const raster::GuardBand& band, raster::ClipBuffer& scratch, raster::SetupBuffer& out,
                               FrontEndCounters& counters) {
    const std::size_t floats = std::size_t(stride);
    std::size_t run = 0;  // the first index of the run of unclipped triangles
    const auto set_up_run = [&](std::size_t end) {
        out.add_triangles(snapped, indices.subspan(run, end - run), vertices + 4, floats, primitive_id);
    };
    for (std::size_t i = 0; i + 3 <= indices.size(); i += 3) {
        const PreparedVertex* const ready[3] = {&prepared[indices[i]], &prepared[indices[i + 1]],
                                                &prepared[indices[i + 2]]};
        if (ready[0]->accepted && ready[1]->accepted && ready[2]->accepted) continue;
        set_up_run(i);
        const float* const corners[3] = {vertices + floats * indices[i], vertices + floats * indices[i + 1],
                                         vertices + floats * indices[i + 2]};
        clip_and_setup_prepared(corners, ready, stride, primitive_id, viewport, band, scratch, out, counters);
        run = i + 3;
    }
    set_up_run(indices.size() - indices.size() % 3);
}

void clip_and_setup_triangle(const float* const (&vertices)[3], int stride, std::uint32_t primitive_id,
                             const raster::Viewport& viewport, const raster::GuardBand& band,
                             raster::ClipBuffer& scratch, raster::SetupBuffer& out, FrontEndCounters& counters) {
    const PreparedVertex prepared[3] = {prepare_vertex(vertices[0], viewport, band),
                                        prepare_vertex(vertices[1], viewport, band),
                                        prepare_vertex(vertices[2], viewport, band)};
    const PreparedVertex* const ready[3] = {&prepared[0], &prepared[1], &prepared[2]};
    clip_and_setup_prepared(vertices, ready, stride, primitive_id, viewport, band, scratch, out, counters);
}

void clip_and_setup(std::span<const float* const> vertices, int stride, std::uint32_t primitive_id,
                    const raster::Viewport& viewport, const raster::GuardBand& band, raster::ClipBuffer& scratch,
                    raster::SetupBuffer& out, FrontEndCounters& counters) {
    for (const float* v : vertices) {
        if (raster::has_non_finite_position(v)) {
            ++counters.non_finite;
            return;
        }
    }
    const float* clipped[raster::max_clipped_vertices];
    const int n = raster::clip_primitive(vertices, stride, band, scratch, clipped);
    if (n == 0) {
        ++counters.clipped_away;
        return;
    }
    raster::ScreenVertex screen[raster::max_clipped_vertices];
    for (int i = 0; i < n; ++i) {
        if (!project_defined(clipped[i], viewport, screen[i])) {
            ++counters.non_finite;
            return;
        }
    }
    const auto attributes = [&](int i) { return clipped[i] + 4; };
    if (vertices.size() == 1) {
        out.add_point(screen[0], attributes(0), primitive_id);
    } else if (vertices.size() == 2) {
        const raster::ScreenVertex v[2] = {screen[0], screen[1]};
        const float* const a[2] = {attributes(0), attributes(1)};
        out.add_line(v, a, primitive_id);
    } else {
        for (int i = 1; i + 1 < n; ++i) {
            const raster::ScreenVertex v[3] = {screen[0], screen[i], screen[i + 1]};
            const float* const a[3] = {attributes(0), attributes(i), attributes(i + 1)};
            const unsigned outline = n == 3 ? whole_outline : (i == 1 ? 1u : 0u) | 2u | (i + 2 == n ? 4u : 0u);
            out.add_triangle(v, a, primitive_id, outline);
        }
    }
}

}  // namespace tessera::pipeline
