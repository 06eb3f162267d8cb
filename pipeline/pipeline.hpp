// The programmable pipeline: a shader is a struct whose stage methods are detected with
// concepts (pipeline/stages.hpp, checked in pipeline/shader_checks.hpp); a draw runs the input
// assembler, the front end (pipeline/front_end.hpp: vertex, hull, tessellator, domain,
// geometry, clip and setup), binning (raster/tile_bins.hpp) and the back end per screen tile
// (pipeline/back_end.hpp: coverage, early depth, interpolation, pixel stage, output merger).
// A stage the shader leaves out costs nothing.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "pipeline/back_end.hpp"
#include "pipeline/capture.hpp"
#include "pipeline/draw_state.hpp"
#include "pipeline/front_end.hpp"
#include "pipeline/input_assembler.hpp"
#include "pipeline/shader_checks.hpp"
#include "pipeline/stages.hpp"
#include "raster/clipper.hpp"
#include "raster/setup_buffer.hpp"
#include "raster/state.hpp"
#include "raster/surface.hpp"
#include "raster/thread_pool.hpp"
#include "raster/tile_bins.hpp"

namespace tessera::pipeline {

/// Counts of a draw, for --stats and tests.
struct DrawStats {
    std::uint64_t vertices_shaded = 0;  ///< vertex-stage invocations (once per distinct index)
    std::uint64_t primitives = 0;     ///< assembled (patches, with tessellation)
    std::uint64_t patches_culled = 0; ///< by the tessellator: an outer factor <= 0 or NaN
    std::uint64_t domain_points = 0;  ///< domain-stage invocations
    std::uint64_t geometry_out = 0;   ///< primitives the geometry stage emitted
    std::uint64_t non_finite = 0;     ///< dropped for a NaN or infinite position
    std::uint64_t clipped_away = 0;   ///< wholly outside the clip volume
    std::uint64_t culled = 0;         ///< by facing or zero area
    std::uint64_t rasterized = 0;     ///< triangles, lines and points set up
    std::uint64_t pixels_shaded = 0;  ///< pixel-stage invocations for covered pixels

    /// Adds another draw's counts, for the totals of a pass or a frame.
    DrawStats& operator+=(const DrawStats& o);
};

/// Checks the bound targets before any work: at least one, all the same size, colour formats
/// for colour slots and D32_FLOAT for depth, clear values only for bound targets. Returns the
/// common size.
std::pair<int, int> validate_targets(const RenderTargets& targets);


/// How a Renderer runs: worker threads (0: the hardware's concurrency) and the edge of its
/// square screen tiles in pixels (a multiple of 8, 8 .. 4096).
struct RendererOptions {
    int threads = 0;                                       ///< worker threads; 0: all cores
    int tile_size = raster::TileBins::default_tile_size;  ///< screen tile edge in pixels (a multiple of 8)
    /// Lanes of the vertex, hull, domain, geometry and pixel stages: 0 the CPU's native width
    /// (native_lane_width()), 1 the one-lane stages, or 4, 8, 16. Stages without a lane form run on one lane. Every width
    /// gives the same bits.
    int lanes = 0;
};

/// Draws with a shader: a struct with `Out vertex(const Vertex&) const` and optionally a pixel
/// stage `R pixel(const Out&) const` or `R pixel(const Out&, const PixelContext<Out>&) const`,
/// where R is glm::vec4, PixelOutput<N>, or either in std::optional (nullopt discards, as HLSL's
/// clip). Without a pixel stage only depth is written. Hull/domain and geometry stages are
/// optional too (pipeline/stages.hpp).
///
/// A Renderer owns its worker pool and keeps its arenas between draws, so that a steady state
/// allocates nothing. The front end runs in chunks of primitives of a fixed size and the back
/// end in screen tiles, each tile by one thread with its primitives in submission order: the
/// output is the same for any thread count. Each draw is finished when draw() returns, so a
/// target written by one draw can be sampled by the next.
class Renderer {
public:
    /// Starts the worker pool; throws std::invalid_argument for a tile size that is not a multiple
    /// of 8 from 8 to 4096.
    explicit Renderer(RendererOptions options = {});

    /// The number of threads that run a draw.
    int threads() const { return pool_.size(); }
    /// The edge of the screen tiles in pixels.
    int tile_size() const { return options_.tile_size; }
    /// The vertex, hull, domain, geometry and pixel stages' lanes (RendererOptions::lanes, 0 resolved to the native width).
    LaneWidth lanes() const { return lanes_; }

    /// Pixel history: while `capture` is set (and enabled), each draw appends a DrawRecord to
    /// it with every fragment at its pixel; the tile that holds the pixel runs on one lane with
    /// the recording hooks, every other tile as without capture. Null stops capturing.
    void set_capture(PixelCapture* capture) { capture_ = capture; }

    /// ClearRenderTargetView / ClearDepthStencilView: `value` into every texel of `target`
    /// (Surface::clear's bytes), bands of rows in parallel on the renderer's threads.
    void clear(raster::Surface& target, const glm::vec4& value);

    /// DrawIndexed (or Draw, with an empty IndexBuffer): assembles `args` of `indices` into
    /// `vertices` with the state's topology, runs the shader's stages and writes `targets`.
    /// Returns the draw's counts. A shader that does not fit the pipeline is rejected at compile
    /// time with a message naming the problem (pipeline/stages.hpp lists the checks); bad state
    /// or targets throw std::invalid_argument before any work.
    template <class Shader, class Vertex>
    DrawStats draw(const Shader& shader, std::span<const Vertex> vertices, const IndexBuffer& indices,
                   const DrawArgs& args, const PipelineState& state, const RenderTargets& targets);

    /// A non-indexed draw of every vertex.
    template <class Shader, class Vertex>
    DrawStats draw(const Shader& shader, std::span<const Vertex> vertices, const PipelineState& state,
                   const RenderTargets& targets) {
        return draw(shader, vertices, IndexBuffer{}, DrawArgs{std::uint32_t(vertices.size()), 0, 0}, state, targets);
    }

    /// Rasterizes primitives already in screen space (pixels, post-viewport z, 1/w), skipping
    /// clipping and the viewport transform: the back end alone, for the fragment dump.
    /// Each primitive is `per` vertices of PixelIn, whose position holds (x, y, z, w).
    template <class Shader, class PixelIn>
    DrawStats draw_screen_space(const Shader& shader, std::span<const PixelIn> vertices, int per,
                                const PipelineState& state, const RenderTargets& targets);

private:
    /// draw() and draw_screen_space() once the shader has passed their compile-time checks.
    template <class Shader, class Vertex>
    DrawStats draw_checked(const Shader& shader, std::span<const Vertex> vertices, const IndexBuffer& indices,
                           const DrawArgs& args, const PipelineState& state, const RenderTargets& targets);
    template <class Shader, class PixelIn>
    DrawStats draw_screen_space_checked(const Shader& shader, std::span<const PixelIn> vertices, int per,
                                        const PipelineState& state, const RenderTargets& targets);

    /// What one thread reuses from draw to draw.
    struct Worker {
        FrontEndScratch front_end;
        std::uint64_t pixels_shaded = 0;
    };

    void prepare_chunks(std::size_t count, int attribute_count, const raster::Rect& clip,
                        const raster::RasterizerState& state);
    /// Adds up the chunks' counts and lists their set-up primitives, in chunk order, for binning.
    void merge_chunks(std::size_t count, DrawStats& stats);

    template <class Shader, class PixelIn>
    void shade_tiles(const Shader& shader, const PipelineState& state, const RenderTargets& targets, int width,
                     int height, DrawStats& stats);

    RendererOptions options_;
    LaneWidth lanes_;
    PixelCapture* capture_ = nullptr;
    raster::ThreadPool pool_;
    Assembly assembly_;
    std::vector<std::byte> shaded_;
    std::vector<FrontEndChunk> chunks_;
    std::vector<Worker> workers_;
    TessellationCache patterns_;  ///< the tessellator's patterns, kept from draw to draw
    raster::SetupBuffer primitives_;  ///< a screen-space draw's set-up primitives
    std::vector<const raster::SetupBuffer*> setup_parts_;  ///< what the draw bins: chunks_' or primitives_
    raster::TileBins bins_;
};

// ---------------------------------------------------------------------------------------------

template <class Shader, class Vertex>
DrawStats Renderer::draw(const Shader& shader, std::span<const Vertex> vertices, const IndexBuffer& indices,
                         const DrawArgs& args, const PipelineState& state, const RenderTargets& targets) {
    // The shader's first problem, if any, as one message in words (pipeline/shader_checks.hpp
    // lists the checks); nothing else is instantiated for a shader that has one.
    if constexpr (detail::report<detail::draw_problem<Shader, Vertex>()>()) {
        return draw_checked(shader, vertices, indices, args, state, targets);
    } else {
        return DrawStats{};
    }
}

template <class Shader, class Vertex>
DrawStats Renderer::draw_checked(const Shader& shader, std::span<const Vertex> vertices, const IndexBuffer& indices,
                                 const DrawArgs& args, const PipelineState& state, const RenderTargets& targets) {
    using VOut = std::decay_t<decltype(shader.vertex(std::declval<const Vertex&>()))>;
    using Last = typename detail::last_stage<Shader, VOut>::type;
    static_assert(StageVertex<Last>);
    constexpr bool tessellates = HasTessellation<Shader, VOut>;

    const auto [width, height] = validate_targets(targets);
    raster::validate(state.viewport);
    if constexpr (tessellates) {
        if (state.topology.kind != Topology::PatchList || state.topology.control_points != Shader::input_control_points) {
            throw std::invalid_argument(std::string(shader_name<Shader>()) + " takes patches of " +
                                        std::to_string(Shader::input_control_points) +
                                        " control points; the draw's topology must be that patch list");
        }
    } else if (state.topology.kind == Topology::PatchList) {
        throw std::invalid_argument("a patch-list topology needs a shader with hull and domain stages");
    }
    DrawStats stats;
    // Input assembler.
    assemble(state.topology, indices, args, vertices.size(), assembly_);
    // Vertex stage: once per distinct index.
    VOut* shaded = scratch_array<VOut>(shaded_, assembly_.shade.size());
    run_vertex_stage(lanes_, pool_, shader, vertices, std::span<const std::uint32_t>(assembly_.shade), shaded);
    stats.vertices_shaded = assembly_.shade.size();

    // Hull, tessellator, domain, geometry, clip and setup, in chunks of a fixed size.
    const std::size_t count = assembly_.primitives.size() / std::size_t(assembly_.vertices_per_primitive);
    stats.primitives = count;
    const std::size_t chunk_size = tessellates ? patches_per_chunk : primitives_per_chunk;
    const std::size_t chunk_count = (count + chunk_size - 1) / chunk_size;
    prepare_chunks(chunk_count, int(sizeof(Last) / sizeof(float)) - 4,
                   raster::viewport_rect(state.viewport, width, height), state.rasterizer);
    const raster::GuardBand band = raster::guard_band(state.viewport);
    pool_.parallel_for(chunk_count, [&](std::size_t c, int worker) {
        const std::size_t first = c * chunk_size;
        run_front_end_chunk<Shader, VOut, Last>(lanes_, shader, shaded, assembly_, first,
                                                std::min(count, first + chunk_size), state.viewport, band,
                                                patterns_, workers_[std::size_t(worker)].front_end, chunks_[c]);
    });
    merge_chunks(chunk_count, stats);

    // Binning, then the back end tile by tile.
    shade_tiles<Shader, Last>(shader, state, targets, width, height, stats);
    return stats;
}

template <class Shader, class PixelIn>
DrawStats Renderer::draw_screen_space(const Shader& shader, std::span<const PixelIn> vertices, int per,
                                      const PipelineState& state, const RenderTargets& targets) {
    // As draw(): the first problem, if any, as one message in words.
    if constexpr (detail::report<detail::screen_space_problem<Shader, PixelIn>()>()) {
        return draw_screen_space_checked(shader, vertices, per, state, targets);
    } else {
        return DrawStats{};
    }
}

template <class Shader, class PixelIn>
DrawStats Renderer::draw_screen_space_checked(const Shader& shader, std::span<const PixelIn> vertices, int per,
                                              const PipelineState& state, const RenderTargets& targets) {
    static_assert(StageVertex<PixelIn>);
    constexpr int stride = int(sizeof(PixelIn) / sizeof(float));
    if (per < 1 || per > 3) throw std::invalid_argument("screen-space primitives have 1 to 3 vertices");
    const auto [width, height] = validate_targets(targets);
    primitives_.reset(stride - 4, raster::Rect{0, 0, width, height}, state.rasterizer);
    setup_parts_.assign(1, &primitives_);
    DrawStats stats;
    const std::size_t count = vertices.size() / std::size_t(per);
    for (std::size_t p = 0; p < count; ++p) {
        raster::ScreenVertex screen[3];
        const float* attributes[3];
        bool finite = true;
        for (int k = 0; k < per; ++k) {
            const float* f = reinterpret_cast<const float*>(&vertices[p * std::size_t(per) + std::size_t(k)]);
            finite = finite && !raster::has_non_finite_position(f) && f[3] != 0.0f;
            screen[k] = {f[0], f[1], f[2], 1.0f / f[3]};
            attributes[k] = f + 4;
        }
        if (!finite) {
            ++stats.non_finite;
            continue;
        }
        if (per == 3) {
            primitives_.add_triangle({screen[0], screen[1], screen[2]}, {attributes[0], attributes[1], attributes[2]},
                                     std::uint32_t(p));
        } else if (per == 2) {
            primitives_.add_line({screen[0], screen[1]}, {attributes[0], attributes[1]}, std::uint32_t(p));
        } else {
            primitives_.add_point(screen[0], attributes[0], std::uint32_t(p));
        }
    }
    stats.primitives = count;
    shade_tiles<Shader, PixelIn>(shader, state, targets, width, height, stats);
    return stats;
}

template <class Shader, class PixelIn>
void Renderer::shade_tiles(const Shader& shader, const PipelineState& state, const RenderTargets& targets,
                           int width, int height, DrawStats& stats) {
    for (const raster::SetupBuffer* part : setup_parts_) {
        const raster::SetupStats& setup = part->stats();
        stats.culled += setup.culled;
        stats.rasterized += setup.triangles + setup.lines + setup.points;
    }
    bins_.bin(setup_parts_, width, height, options_.tile_size, &pool_);
    for (Worker& w : workers_) w.pixels_shaded = 0;
    PixelCapture* capture = capture_ && capture_->enabled ? capture_ : nullptr;
    if (capture) capture->draws.push_back({std::string(shader_name<Shader>()), targets, {}});
    const bool clears = targets.clears();
    pool_.parallel_for(std::size_t(bins_.tile_count()), [&](std::size_t tile, int worker) {
        const raster::Rect rect = bins_.tile_rect(int(tile));  // inside width x height
        if (clears) clear_tile(targets, rect);
        // One branch per tile: only the tile of the captured pixel takes the recording path.
        if (capture && capture->x >= rect.left && capture->x < rect.right && capture->y >= rect.top &&
            capture->y < rect.bottom) {
            workers_[std::size_t(worker)].pixels_shaded += shade_tile<Shader, PixelIn, RecordingCapture>(
                shader, state, targets, bins_.tile(int(tile)), rect, RecordingCapture{capture});
            return;
        }
        workers_[std::size_t(worker)].pixels_shaded +=
            shade_tile_at<Shader, PixelIn>(lanes_, shader, state, targets, bins_.tile(int(tile)), rect);
    });
    for (const Worker& w : workers_) stats.pixels_shaded += w.pixels_shaded;
}

}  // namespace tessera::pipeline
