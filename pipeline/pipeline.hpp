// The programmable pipeline: a shader is a struct whose stage methods are detected with
// concepts; draw() wires them to the input assembler, the fixed-function front end and the
// tiled back end. A stage the shader leaves out costs nothing.
#pragma once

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

/// Draws with a shader: a struct with `Out vertex(const Vertex&) const` and optionally a pixel
/// stage `R pixel(const Out&) const` or `R pixel(const Out&, const PixelContext<Out>&) const`,
/// where R is glm::vec4, PixelOutput<N>, or either in std::optional (nullopt discards, as HLSL's
/// clip). Without a pixel stage only depth is written. A Renderer keeps its arenas between
/// draws, so that a steady state allocates nothing; each draw is finished when draw() returns.
class Renderer {
public:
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
    template <class Shader, class PixelIn>
    void shade_tiles(const Shader& shader, const PipelineState& state, const RenderTargets& targets, int width,
                     int height, DrawStats& stats);

    Assembly assembly_;
    raster::ClipBuffer clip_scratch_;
    raster::PrimitiveBuffer primitives_;
    raster::TileBins bins_;
};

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
            throw std::invalid_argument(shader_name<Shader>() + " takes patches of " +
                                        std::to_string(Shader::input_control_points) +
                                        " control points; the draw's topology must be that patch list");
        }
    } else if (state.topology.kind == Topology::PatchList) {
        throw std::invalid_argument("a patch-list topology needs a shader with hull and domain stages");
    }
    assemble(state.topology, indices, args, vertices.size(), assembly_);

    DrawStats stats;
    // Vertex stage: once per distinct index.
    std::vector<VOut> shaded(assembly_.shade.size());
    for (std::size_t i = 0; i < assembly_.shade.size(); ++i) shaded[i] = shader.vertex(vertices[assembly_.shade[i]]);
    stats.vertices_shaded = assembly_.shade.size();

    const raster::Rect clip = raster::viewport_rect(state.viewport, width, height);
    constexpr int stride = int(sizeof(Last) / sizeof(float));
    primitives_.reset(stride - 4, clip, state.rasterizer);
    const raster::GuardBand band = raster::guard_band(state.viewport);
    FrontEndCounters counters;

    // The rasterizer's input: clip, divide, viewport, setup.
    const auto rasterize_primitive = [&](const Last* const* corners, int k, std::uint32_t id) {
        const float* floats[3];
        for (int i = 0; i < k; ++i) floats[i] = reinterpret_cast<const float*>(corners[i]);
        clip_and_setup(std::span<const float* const>(floats, std::size_t(k)), stride, id, state.viewport, band,
                       clip_scratch_, primitives_, counters);
    };
    // The geometry stage, where the shader has one.
    [[maybe_unused]] std::vector<Last> emitted;
    const auto geometry_stage = [&]<class T>(const T* const* corners, int k, std::uint32_t id) {
        if constexpr (HasGeometryStage<Shader>) {
            using G = GeometryTypes<Shader>;
            static_assert(std::is_same_v<typename G::Input, T>,
                          "the geometry stage's input must be the previous stage's output type");
            if (k != G::input_vertices) {
                throw std::invalid_argument(shader_name<Shader>() + "'s geometry stage takes primitives of " +
                                            std::to_string(G::input_vertices) + " vertices, the draw makes " +
                                            std::to_string(k));
            }
            std::array<T, std::size_t(G::input_vertices)> primitive;
            for (int i = 0; i < G::input_vertices; ++i) primitive[std::size_t(i)] = *corners[i];
            emitted.clear();
            const std::string name = shader_name<Shader>();
            typename G::Stream stream(emitted, Shader::max_vertex_count, name);
            shader.geometry(primitive, stream);
            constexpr int per = G::Stream::vertices_per_primitive;
            for (std::size_t v = 0; v + per <= emitted.size(); v += per) {
                const Last* out[3] = {&emitted[v], &emitted[v + (per > 1 ? 1 : 0)], &emitted[v + (per > 2 ? 2 : 0)]};
                rasterize_primitive(out, per, id);
                ++stats.geometry_out;
            }
        } else {
            rasterize_primitive(corners, k, id);
        }
    };

    const int per = assembly_.vertices_per_primitive;
    const std::size_t count = assembly_.primitives.size() / std::size_t(per);
    stats.primitives = count;
    if constexpr (tessellates) {
        using TT = TessellationTypes<Shader, VOut>;
        using DOut = typename TT::DomainOut;
        TessellatorOutput tessellated;
        std::vector<DOut> domain_out;
        for (std::size_t p = 0; p < count; ++p) {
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
            tessellate(Shader::tessellation_domain, Shader::partitioning, Shader::output_topology, edges, inside, tessellated);
            if (tessellated.culled) {
                ++stats.patches_culled;
                continue;
            }
            domain_out.clear();
            for (const glm::vec3& point : tessellated.points) {
                typename TT::Location location;
                if constexpr (Shader::tessellation_domain == Domain::Tri) location = point;
                else location = glm::vec2(point);
                domain_out.push_back(shader.domain(constants, location, out));
            }
            stats.domain_points += tessellated.points.size();
            const int k = int(indices_per_primitive(Shader::output_topology));
            for (std::size_t i = 0; i + std::size_t(k) <= tessellated.indices.size(); i += std::size_t(k)) {
                const DOut* corners[3];
                for (int c = 0; c < k; ++c) corners[c] = &domain_out[tessellated.indices[i + std::size_t(c)]];
                geometry_stage(corners, k, std::uint32_t(p));
            }
        }
    } else {
        for (std::size_t p = 0; p < count; ++p) {
            const VOut* corners[3];
            for (int k = 0; k < per; ++k) corners[k] = &shaded[assembly_.primitives[p * std::size_t(per) + std::size_t(k)]];
            geometry_stage(corners, per, std::uint32_t(p));
        }
    }
    stats.non_finite = counters.non_finite;
    stats.clipped_away = counters.clipped_away;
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

    bins_.bin(primitives_, width, height);
    raster::Surface* depth = state.depth.enable ? targets.depth : nullptr;
    const bool depth_writes = depth && state.depth.write;
    const float min_depth = state.viewport.min_depth, max_depth = state.viewport.max_depth;
    const auto primitives = primitives_.primitives();

    for (int tile = 0; tile < bins_.tile_count(); ++tile) {
        const raster::Rect rect = bins_.tile_rect(tile);
        for (const std::uint32_t index : bins_.tile(tile)) {
            const raster::PrimitiveSetup& prim = primitives[index];
            const float* planes = primitives_.planes(prim);
            raster::rasterize(prim, rect, [&](const raster::QuadFragment& q) {
                std::array<float, 4> depths;
                std::array<std::array<float, stride>, 4> lanes;
                for (int lane = 0; lane < 4; ++lane) {
                    const float l1 = q.l1[std::size_t(lane)], l2 = q.l2[std::size_t(lane)];
                    const auto eval = [&](int plane) {
                        const float* p = planes + plane * 3;
                        return p[0] + l1 * p[1] + l2 * p[2];
                    };
                    const float z = eval(0);
                    const float w = 1.0f / eval(1);
                    auto& f = lanes[std::size_t(lane)];
                    f[0] = float(q.x + (lane & 1)) + 0.5f;
                    f[1] = float(q.y + (lane >> 1)) + 0.5f;
                    f[2] = z;
                    f[3] = w;
                    for (int k = 0; k < attribute_count; ++k) f[std::size_t(4 + k)] = eval(2 + k) * w;
                    depths[std::size_t(lane)] = z < min_depth ? min_depth : (z > max_depth ? max_depth : z);
                }
                const auto pixel_of = [&](int lane) { return std::pair{q.x + (lane & 1), q.y + (lane >> 1)}; };
                const auto depth_passes = [&](int lane) {
                    const auto [x, y] = pixel_of(lane);
                    if (!raster::compare(state.depth.func, depths[std::size_t(lane)], depth->load_depth(x, y))) {
                        return false;
                    }
                    if (depth_writes) depth->store_depth(x, y, depths[std::size_t(lane)]);
                    return true;
                };
                unsigned mask = q.mask;
                // Early depth: without discard the order cannot be observed.
                if (depth && !may_discard) {
                    for (int lane = 0; lane < 4; ++lane) {
                        if ((mask & (1u << lane)) && !depth_passes(lane)) mask &= ~(1u << lane);
                    }
                }
                if (mask == 0) return;
                if constexpr (has_pixel) {
                    std::array<PixelIn, 4> quad;
                    for (int lane = 0; lane < 4; ++lane) {
                        std::memcpy(&quad[std::size_t(lane)], lanes[std::size_t(lane)].data(), sizeof(PixelIn));
                    }
                    for (int lane = 0; lane < 4; ++lane) {
                        if (!(mask & (1u << lane))) continue;
                        ++stats.pixels_shaded;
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
                        const auto [x, y] = pixel_of(lane);
                        for (int t = 0; t < detail::target_count<Out>::value; ++t) {
                            raster::Surface* target = targets.color[std::size_t(t)];
                            if (!target) continue;
                            raster::merge_pixel(*target, x, y, state.blend.target(t), detail::target_colour(out, t),
                                                state.blend.factor);
                        }
                    }
                } else {
                    stats.pixels_shaded += unsigned(__builtin_popcount(mask));
                }
            });
        }
    }
}

}  // namespace tessera::pipeline
