// The programmable pipeline: a shader is a struct whose stage methods are detected with
// concepts; draw() wires them to the input assembler, the fixed-function front end and the
// tiled back end. A stage the shader leaves out costs nothing.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <glm/vec4.hpp>

#include "pipeline/front_end.hpp"
#include "pipeline/input_assembler.hpp"
#include "pipeline/stages.hpp"
#include "raster/clipper.hpp"
#include "raster/output_merger.hpp"
#include "raster/primitive_buffer.hpp"
#include "raster/rasterize.hpp"
#include "raster/state.hpp"
#include "raster/surface.hpp"
#include "raster/thread_pool.hpp"

namespace tessera::pipeline {

/// What OMSetRenderTargets binds: up to 8 colour targets and a depth buffer.
struct RenderTargets {
    std::array<raster::Surface*, raster::max_render_targets> color{};
    raster::Surface* depth = nullptr;
};

/// The fixed-function state of a draw.
struct PipelineState {
    PrimitiveTopology topology{};
    raster::Viewport viewport{};
    raster::RasterizerState rasterizer{};
    raster::DepthState depth{};
    raster::BlendState blend{};
};

/// A viewport covering a whole target of width x height.
inline raster::Viewport full_viewport(int width, int height) {
    return {0.0f, 0.0f, float(width), float(height), 0.0f, 1.0f};
}

/// A pixel stage's colours for targets 0 .. N-1 (SV_Target0 ..).
template <int N>
struct PixelOutput {
    std::array<glm::vec4, N> target{};
};

/// What a pixel stage may ask of the rasterizer besides its input: SV_IsFrontFace,
/// SV_PrimitiveID, and the derivatives of any input member across its 2 x 2 quad (fine
/// derivatives: differences within the lane's own row and column).
template <class PixelIn>
class PixelContext {
public:
    PixelContext(const std::array<PixelIn, 4>& quad, int lane, bool front_face, std::uint32_t primitive_id)
        : quad_(quad), lane_(lane), front_face_(front_face), primitive_id_(primitive_id) {}

    bool is_front_face() const { return front_face_; }
    std::uint32_t primitive_id() const { return primitive_id_; }
    int lane() const { return lane_; }

    template <class M>
    M ddx(M PixelIn::*member) const {
        const int row = lane_ & 2;
        return quad_[std::size_t(row + 1)].*member - quad_[std::size_t(row)].*member;
    }
    template <class M>
    M ddy(M PixelIn::*member) const {
        const int column = lane_ & 1;
        return quad_[std::size_t(column + 2)].*member - quad_[std::size_t(column)].*member;
    }

private:
    const std::array<PixelIn, 4>& quad_;
    int lane_;
    bool front_face_;
    std::uint32_t primitive_id_;
};

/// Counts of a draw, for --stats and tests.
struct DrawStats {
    std::uint64_t vertices_shaded = 0;
    std::uint64_t primitives = 0;     ///< assembled (patches, with tessellation)
    std::uint64_t patches_culled = 0; ///< by the tessellator: an outer factor <= 0 or NaN
    std::uint64_t domain_points = 0;  ///< domain-stage invocations
    std::uint64_t geometry_out = 0;   ///< primitives the geometry stage emitted
    std::uint64_t non_finite = 0;     ///< dropped for a NaN or infinite position
    std::uint64_t clipped_away = 0;
    std::uint64_t culled = 0;         ///< by facing or zero area
    std::uint64_t rasterized = 0;     ///< triangles, lines and points set up
    std::uint64_t pixels_shaded = 0;  ///< pixel-stage invocations for covered pixels

    DrawStats& operator+=(const DrawStats& o);
};

/// Checks the bound targets before any work: at least one, all the same size, colour formats
/// for colour slots and D32_FLOAT for depth. Returns the common size.
std::pair<int, int> validate_targets(const RenderTargets& targets);

namespace detail {

template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {};

template <class T>
struct target_count : std::integral_constant<int, 1> {};
template <int N>
struct target_count<PixelOutput<N>> : std::integral_constant<int, N> {};

template <class T>
const glm::vec4& target_colour(const T& out, int i) {
    if constexpr (std::is_same_v<T, glm::vec4>) {
        (void)i;
        return out;
    } else {
        return out.target[std::size_t(i)];
    }
}

}  // namespace detail

/// A stage output (and pixel-stage input): trivially copyable floats, SV_Position first.
template <class T>
concept StageVertex = std::is_trivially_copyable_v<T> && sizeof(T) >= sizeof(glm::vec4) &&
                      sizeof(T) % sizeof(float) == 0 && sizeof(T) / sizeof(float) <= raster::max_vertex_floats;

template <class S, class V>
concept HasVertexStage = requires(const S& s, const V& v) { s.vertex(v); };

template <class S, class P>
concept HasPixelStageWithContext = requires(const S& s, const P& p, const PixelContext<P>& c) { s.pixel(p, c); };
template <class S, class P>
concept HasPixelStage = HasPixelStageWithContext<S, P> || requires(const S& s, const P& p) { s.pixel(p); };

namespace detail {
template <class S, class P>
struct pixel_result {
    using type = void;
};
template <class S, class P>
    requires HasPixelStageWithContext<S, P>
struct pixel_result<S, P> {
    using type = decltype(std::declval<const S&>().pixel(std::declval<const P&>(),
                                                         std::declval<const PixelContext<P>&>()));
};
template <class S, class P>
    requires(!HasPixelStageWithContext<S, P> && HasPixelStage<S, P>)
struct pixel_result<S, P> {
    using type = decltype(std::declval<const S&>().pixel(std::declval<const P&>()));
};
/// The output type of the last stage before the rasterizer: geometry, else domain, else vertex.
template <class S, class VOut>
struct last_stage {
    using type = VOut;
};
template <class S, class VOut>
    requires(HasGeometryStage<S>)
struct last_stage<S, VOut> {
    using type = typename GeometryTypes<S>::Out;
};
template <class S, class VOut>
    requires(!HasGeometryStage<S> && HasTessellation<S, VOut>)
struct last_stage<S, VOut> {
    using type = typename TessellationTypes<S, VOut>::DomainOut;
};
}  // namespace detail

/// How a Renderer runs: worker threads (0: the hardware's concurrency) and the edge of its
/// square screen tiles in pixels (even).
struct RendererOptions {
    int threads = 0;
    int tile_size = raster::TileBins::default_tile_size;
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
    explicit Renderer(RendererOptions options = {});

    int threads() const { return pool_.size(); }
    int tile_size() const { return options_.tile_size; }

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
    /// Front-end work of one chunk: its own primitives, merged in chunk order.
    struct Chunk {
        raster::PrimitiveBuffer primitives;
        FrontEndCounters counters;
        std::uint64_t patches_culled = 0, domain_points = 0, geometry_out = 0;
    };
    /// What one thread reuses from draw to draw.
    struct Worker {
        raster::ClipBuffer clip;
        TessellatorOutput tessellated;
        std::vector<std::byte> domain_out, emitted;
        std::uint64_t pixels_shaded = 0;
    };

    /// n objects of a trivially copyable T in reused bytes (implicitly created, C++20).
    template <class T>
    static T* scratch(std::vector<std::byte>& bytes, std::size_t n) {
        if (bytes.size() < n * sizeof(T)) bytes.resize(n * sizeof(T));
        return reinterpret_cast<T*>(bytes.data());
    }

    void prepare_chunks(std::size_t count, int attribute_count, const raster::Rect& clip,
                        const raster::RasterizerState& state);
    void merge_chunks(std::size_t count, DrawStats& stats);

    template <class Shader, class PixelIn>
    void shade_tiles(const Shader& shader, const PipelineState& state, const RenderTargets& targets, int width,
                     int height, DrawStats& stats);

    RendererOptions options_;
    raster::ThreadPool pool_;
    Assembly assembly_;
    std::vector<std::byte> shaded_;
    std::vector<Chunk> chunks_;
    std::vector<Worker> workers_;
    raster::PrimitiveBuffer primitives_;
    raster::TileBins bins_;
};

/// Primitives per front-end chunk: fixed, so that the work split never depends on the threads.
inline constexpr std::size_t primitives_per_chunk = 512;
inline constexpr std::size_t patches_per_chunk = 16;
inline constexpr std::size_t vertices_per_chunk = 1024;

// ---------------------------------------------------------------------------------------------

template <class Shader, class Vertex>
DrawStats Renderer::draw(const Shader& shader, std::span<const Vertex> vertices, const IndexBuffer& indices,
                         const DrawArgs& args, const PipelineState& state, const RenderTargets& targets) {
    static_assert(HasVertexStage<Shader, Vertex>,
                  "the shader has no `vertex(const Vertex&) const` stage taking this vertex type");
    using VOut = std::decay_t<decltype(shader.vertex(std::declval<const Vertex&>()))>;
    static_assert(std::is_trivially_copyable_v<VOut>, "a vertex stage's output must be trivially copyable");
    using Last = typename detail::last_stage<Shader, VOut>::type;
    static_assert(StageVertex<Last>,
                  "the last stage before the rasterizer must output trivially copyable floats with SV_Position "
                  "(glm::vec4) first");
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
    assemble(state.topology, indices, args, vertices.size(), assembly_);

    DrawStats stats;
    // Vertex stage: once per distinct index, in parallel pieces.
    const std::size_t distinct = assembly_.shade.size();
    VOut* shaded = scratch<VOut>(shaded_, distinct);
    pool_.parallel_for((distinct + vertices_per_chunk - 1) / vertices_per_chunk, [&](std::size_t piece, int) {
        const std::size_t end = std::min(distinct, (piece + 1) * vertices_per_chunk);
        for (std::size_t i = piece * vertices_per_chunk; i < end; ++i) shaded[i] = shader.vertex(vertices[assembly_.shade[i]]);
    });
    stats.vertices_shaded = distinct;

    const raster::Rect clip = raster::viewport_rect(state.viewport, width, height);
    constexpr int stride = int(sizeof(Last) / sizeof(float));
    const raster::GuardBand band = raster::guard_band(state.viewport);
    const int per = assembly_.vertices_per_primitive;
    const std::size_t count = assembly_.primitives.size() / std::size_t(per);
    stats.primitives = count;
    const std::size_t chunk_size = tessellates ? patches_per_chunk : primitives_per_chunk;
    const std::size_t chunk_count = (count + chunk_size - 1) / chunk_size;
    prepare_chunks(chunk_count, stride - 4, clip, state.rasterizer);
    const std::string_view name = shader_name<Shader>();

    pool_.parallel_for(chunk_count, [&](std::size_t c, int worker_index) {
        Chunk& chunk = chunks_[c];
        Worker& worker = workers_[std::size_t(worker_index)];
        // The rasterizer's input: clip, divide, viewport, setup.
        const auto rasterize_primitive = [&](const Last* const* corners, int k, std::uint32_t id) {
            const float* floats[3];
            for (int i = 0; i < k; ++i) floats[i] = reinterpret_cast<const float*>(corners[i]);
            clip_and_setup(std::span<const float* const>(floats, std::size_t(k)), stride, id, state.viewport, band,
                           worker.clip, chunk.primitives, chunk.counters);
        };
        // The geometry stage, where the shader has one.
        const auto geometry_stage = [&]<class T>(const T* const* corners, int k, std::uint32_t id) {
            if constexpr (HasGeometryStage<Shader>) {
                using G = GeometryTypes<Shader>;
                static_assert(std::is_same_v<typename G::Input, T>,
                              "the geometry stage's input must be the previous stage's output type");
                if (k != G::input_vertices) {
                    throw std::invalid_argument(std::string(name) + "'s geometry stage takes primitives of " +
                                                std::to_string(G::input_vertices) + " vertices, the draw makes " +
                                                std::to_string(k));
                }
                std::array<T, std::size_t(G::input_vertices)> primitive;
                for (int i = 0; i < G::input_vertices; ++i) primitive[std::size_t(i)] = *corners[i];
                Last* emitted = scratch<Last>(worker.emitted, G::Stream::capacity_for(Shader::max_vertex_count));
                typename G::Stream stream(emitted, Shader::max_vertex_count, name);
                shader.geometry(primitive, stream);
                constexpr int out_per = G::Stream::vertices_per_primitive;
                for (std::size_t v = 0; v + out_per <= stream.size(); v += out_per) {
                    const Last* out[3] = {&emitted[v], &emitted[v + (out_per > 1 ? 1 : 0)],
                                          &emitted[v + (out_per > 2 ? 2 : 0)]};
                    rasterize_primitive(out, out_per, id);
                    ++chunk.geometry_out;
                }
            } else {
                rasterize_primitive(corners, k, id);
            }
        };

        const std::size_t first = c * chunk_size, last = std::min(count, first + chunk_size);
        if constexpr (tessellates) {
            using TT = TessellationTypes<Shader, VOut>;
            using DOut = typename TT::DomainOut;
            for (std::size_t p = first; p < last; ++p) {
                typename TT::Input in;
                for (int i = 0; i < Shader::input_control_points; ++i) {
                    in[std::size_t(i)] = shaded[assembly_.primitives[p * std::size_t(per) + std::size_t(i)]];
                }
                typename TT::Output out;
                for (int i = 0; i < Shader::output_control_points; ++i) out[std::size_t(i)] = shader.hull(in, i);
                const auto constants = shader.patch_constants(in);
                const std::span<const float> edges(constants.edges);
                std::span<const float> inside;
                if constexpr (requires { constants.inside; }) inside = std::span<const float>(constants.inside);
                tessellate(Shader::tessellation_domain, Shader::partitioning, Shader::output_topology, edges, inside,
                           worker.tessellated);
                if (worker.tessellated.culled) {
                    ++chunk.patches_culled;
                    continue;
                }
                const auto& points = worker.tessellated.points;
                DOut* domain_out = scratch<DOut>(worker.domain_out, points.size());
                for (std::size_t i = 0; i < points.size(); ++i) {
                    typename TT::Location location;
                    if constexpr (Shader::tessellation_domain == Domain::Tri) location = points[i];
                    else location = glm::vec2(points[i]);
                    domain_out[i] = shader.domain(constants, location, out);
                }
                chunk.domain_points += points.size();
                const auto& indices = worker.tessellated.indices;
                const int k = int(indices_per_primitive(Shader::output_topology));
                for (std::size_t i = 0; i + std::size_t(k) <= indices.size(); i += std::size_t(k)) {
                    const DOut* corners[3];
                    for (int j = 0; j < k; ++j) corners[j] = &domain_out[indices[i + std::size_t(j)]];
                    geometry_stage(corners, k, std::uint32_t(p));
                }
            }
        } else {
            for (std::size_t p = first; p < last; ++p) {
                const VOut* corners[3];
                for (int k = 0; k < per; ++k) corners[k] = &shaded[assembly_.primitives[p * std::size_t(per) + std::size_t(k)]];
                geometry_stage(corners, per, std::uint32_t(p));
            }
        }
    });
    merge_chunks(chunk_count, stats);
    shade_tiles<Shader, Last>(shader, state, targets, width, height, stats);
    return stats;
}

template <class Shader, class PixelIn>
DrawStats Renderer::draw_screen_space(const Shader& shader, std::span<const PixelIn> vertices, int per,
                                      const PipelineState& state, const RenderTargets& targets) {
    static_assert(StageVertex<PixelIn>, "pixel-stage input must be trivially copyable floats, SV_Position first");
    constexpr int stride = int(sizeof(PixelIn) / sizeof(float));
    if (per < 1 || per > 3) throw std::invalid_argument("screen-space primitives have 1 to 3 vertices");
    const auto [width, height] = validate_targets(targets);
    primitives_.reset(stride - 4, raster::Rect{0, 0, width, height}, state.rasterizer);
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
    constexpr int stride = int(sizeof(PixelIn) / sizeof(float));
    constexpr int attribute_count = stride - 4;
    constexpr bool has_pixel = HasPixelStage<Shader, PixelIn>;
    using Result = typename detail::pixel_result<Shader, PixelIn>::type;
    constexpr bool may_discard = detail::is_optional<Result>::value;

    stats.culled += primitives_.stats().culled;
    const raster::SetupStats& setup = primitives_.stats();
    stats.rasterized += setup.triangles + setup.lines + setup.points;

    bins_.bin(primitives_, width, height, options_.tile_size);
    for (Worker& w : workers_) w.pixels_shaded = 0;
    raster::Surface* depth = state.depth.enable ? targets.depth : nullptr;
    const bool depth_writes = depth && state.depth.write;
    const float min_depth = state.viewport.min_depth, max_depth = state.viewport.max_depth;
    const auto primitives = primitives_.primitives();

    pool_.parallel_for(std::size_t(bins_.tile_count()), [&](std::size_t tile, int worker_index) {
        std::uint64_t& pixels_shaded = workers_[std::size_t(worker_index)].pixels_shaded;
        const raster::Rect rect = bins_.tile_rect(int(tile));
        for (const std::uint32_t index : bins_.tile(int(tile))) {
            const raster::PrimitiveSetup& prim = primitives[index];
            const float* planes = primitives_.planes(prim);
            raster::rasterize(prim, rect, [&](const raster::QuadFragment& q) {
                // Lane by lane across the quad, so that the compiler can vectorise each plane.
                const auto eval = [&](int plane, int lane) {
                    const float* p = planes + plane * 3;
                    return p[0] + q.l1[std::size_t(lane)] * p[1] + q.l2[std::size_t(lane)] * p[2];
                };
                std::array<float, 4> z, depths;
                for (int lane = 0; lane < 4; ++lane) {
                    z[std::size_t(lane)] = eval(0, lane);
                    const float d = z[std::size_t(lane)];
                    depths[std::size_t(lane)] = d < min_depth ? min_depth : (d > max_depth ? max_depth : d);
                }
                const auto depth_passes = [&](int lane) {
                    const int x = q.x + (lane & 1), y = q.y + (lane >> 1);
                    if (!raster::compare(state.depth.func, depths[std::size_t(lane)], depth->load_depth(x, y))) {
                        return false;
                    }
                    if (depth_writes) depth->store_depth(x, y, depths[std::size_t(lane)]);
                    return true;
                };
                unsigned mask = q.mask;
                // Early depth, before any interpolation: without discard the order cannot be observed.
                if (depth && !may_discard) {
                    for (int lane = 0; lane < 4; ++lane) {
                        if ((mask & (1u << lane)) && !depth_passes(lane)) mask &= ~(1u << lane);
                    }
                }
                if (mask == 0) return;
                // Planes across the four lanes (vectorisable), then gathered into each lane's input.
                std::array<float, 4> w;
                for (int lane = 0; lane < 4; ++lane) w[std::size_t(lane)] = 1.0f / eval(1, lane);
                std::array<std::array<float, 4>, stride> across;
                for (int lane = 0; lane < 4; ++lane) {
                    across[0][std::size_t(lane)] = float(q.x + (lane & 1)) + 0.5f;
                    across[1][std::size_t(lane)] = float(q.y + (lane >> 1)) + 0.5f;
                    across[2][std::size_t(lane)] = z[std::size_t(lane)];
                    across[3][std::size_t(lane)] = w[std::size_t(lane)];
                }
                for (int k = 0; k < attribute_count; ++k) {
                    for (int lane = 0; lane < 4; ++lane) {
                        across[std::size_t(4 + k)][std::size_t(lane)] = eval(2 + k, lane) * w[std::size_t(lane)];
                    }
                }
                std::array<std::array<float, stride>, 4> lanes;
                for (int k = 0; k < stride; ++k) {
                    for (int lane = 0; lane < 4; ++lane) lanes[std::size_t(lane)][std::size_t(k)] = across[std::size_t(k)][std::size_t(lane)];
                }
                if constexpr (has_pixel) {
                    std::array<PixelIn, 4> quad;
                    for (int lane = 0; lane < 4; ++lane) {
                        std::memcpy(&quad[std::size_t(lane)], lanes[std::size_t(lane)].data(), sizeof(PixelIn));
                    }
                    for (int lane = 0; lane < 4; ++lane) {
                        if (!(mask & (1u << lane))) continue;
                        ++pixels_shaded;
                        const auto result = [&] {
                            if constexpr (HasPixelStageWithContext<Shader, PixelIn>) {
                                const PixelContext<PixelIn> context(quad, lane, prim.front_face, prim.primitive_id);
                                return shader.pixel(quad[std::size_t(lane)], context);
                            } else {
                                return shader.pixel(quad[std::size_t(lane)]);
                            }
                        }();
                        if constexpr (may_discard) {
                            if (!result) continue;
                            if (depth && !depth_passes(lane)) continue;
                        }
                        const auto& out = [&]() -> const auto& {
                            if constexpr (may_discard) return *result;
                            else return result;
                        }();
                        using Out = std::decay_t<decltype(out)>;
                        const int x = q.x + (lane & 1), y = q.y + (lane >> 1);
                        for (int t = 0; t < detail::target_count<Out>::value; ++t) {
                            raster::Surface* target = targets.color[std::size_t(t)];
                            if (!target) continue;
                            raster::merge_pixel(*target, x, y, state.blend.target(t), detail::target_colour(out, t),
                                                state.blend.factor);
                        }
                    }
                } else {
                    pixels_shaded += unsigned(__builtin_popcount(mask));
                }
            });
        }
    });
    for (const Worker& w : workers_) stats.pixels_shaded += w.pixels_shaded;
}

}  // namespace tessera::pipeline
