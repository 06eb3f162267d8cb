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

#include <glm/fwd.hpp>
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
    std::array<raster::Surface*, raster::max_render_targets> color{};  ///< SV_Target0 .. 7; null: not bound
    raster::Surface* depth = nullptr;  ///< a D32_FLOAT surface, or null for no depth buffer
};

/// The fixed-function state of a draw.
struct PipelineState {
    PrimitiveTopology topology{};         ///< IASetPrimitiveTopology: lists, strips or patch lists
    raster::Viewport viewport{};          ///< RSSetViewports (one viewport)
    raster::RasterizerState rasterizer{}; ///< culling, winding, scissor
    raster::DepthState depth{};           ///< depth test and writes
    raster::BlendState blend{};           ///< per-target blending and write masks
};

/// A viewport covering a whole target of width x height.
inline raster::Viewport full_viewport(int width, int height) {
    return {0.0f, 0.0f, float(width), float(height), 0.0f, 1.0f};
}

/// A pixel stage's colours for targets 0 .. N-1 (SV_Target0 ..).
template <int N>
struct PixelOutput {
    std::array<glm::vec4, N> target{};  ///< target[i] goes to render target i (SV_Target0 + i)
};

/// What a pixel stage may ask of the rasterizer besides its input: SV_IsFrontFace,
/// SV_PrimitiveID, and the derivatives of any input member across its 2 x 2 quad (fine
/// derivatives: differences within the lane's own row and column).
template <class PixelIn>
class PixelContext {
public:
    /// The context of lane `lane` (0 top-left, 1 top-right, 2 bottom-left, 3 bottom-right) of a
    /// quad of interpolated inputs; made by the renderer, or by tests that call a pixel stage.
    PixelContext(const std::array<PixelIn, 4>& quad, int lane, bool front_face, std::uint32_t primitive_id)
        : quad_(quad), lane_(lane), front_face_(front_face), primitive_id_(primitive_id) {}

    /// SV_IsFrontFace: whether the primitive faces the viewer (lines and points always do).
    bool is_front_face() const { return front_face_; }
    /// SV_PrimitiveID: the primitive's index in the draw (the patch's, with tessellation).
    std::uint32_t primitive_id() const { return primitive_id_; }
    /// This pixel's lane in its 2 x 2 quad.
    int lane() const { return lane_; }

    /// HLSL's ddx_fine of an input member: its right lane minus its left lane in this row.
    template <class M>
    M ddx(M PixelIn::*member) const {
        const int row = lane_ & 2;
        return quad_[std::size_t(row + 1)].*member - quad_[std::size_t(row)].*member;
    }
    /// HLSL's ddy_fine of an input member: its bottom lane minus its top lane in this column.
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

/// A stage output (and pixel-stage input) as the rasterizer takes it: trivially copyable floats,
/// SV_Position first, at most raster::max_vertex_floats. (A coarse test of the size; draw()
/// checks the members too and says what is wrong.)
template <class T>
concept StageVertex = std::is_trivially_copyable_v<T> && sizeof(T) >= sizeof(glm::vec4) &&
                      sizeof(T) % sizeof(float) == 0 && sizeof(T) / sizeof(float) <= raster::max_vertex_floats;

/// Whether S has a vertex stage `vertex(const V&) const` for vertices of type V.
template <class S, class V>
concept HasVertexStage = requires(const S& s, const V& v) { s.vertex(v); };

/// Whether S has a pixel stage `pixel(const P&, const PixelContext<P>&) const` (derivatives,
/// facing and primitive id).
template <class S, class P>
concept HasPixelStageWithContext = requires(const S& s, const P& p, const PixelContext<P>& c) { s.pixel(p, c); };
/// Whether S has a pixel stage for input P, with or without a PixelContext.
template <class S, class P>
concept HasPixelStage = HasPixelStageWithContext<S, P> || requires(const S& s, const P& p) { s.pixel(p); };

namespace detail {

// Whether a struct is made of floats only, without reflection: aggregate initialisation with
// brace elision walks the leaves of nested structs and arrays in order, so T{f, f, ..., f} with
// k probes that convert only to float leaves is well formed for the first k leaves that are
// floats; one more probe that converts to anything is well formed exactly when a leaf follows
// that is not.

/// The leaves an interpolated struct may have: float and glm's float vectors and matrices.
template <class U>
inline constexpr bool is_float_leaf = std::is_same_v<U, float>;
template <glm::length_t N, glm::qualifier Q>
inline constexpr bool is_float_leaf<glm::vec<N, float, Q>> = true;
template <glm::length_t C, glm::length_t R, glm::qualifier Q>
inline constexpr bool is_float_leaf<glm::mat<C, R, float, Q>> = true;

/// Converts to any float leaf and nothing else (declared only: used unevaluated).
struct float_leaf_probe {
    template <class U>
        requires is_float_leaf<U>
    operator U() const;
};
/// Converts to glm::vec4 only: SV_Position.
struct position_probe {
    template <class U>
        requires std::is_same_v<U, glm::vec4>
    operator U() const;
};
/// Converts to anything.
struct any_probe {
    template <class U>
    operator U() const;
};

/// Whether T{Probe x sizeof...(I), Tail...} is well formed.
template <class T, class Probe, class... Tail, std::size_t... I>
constexpr bool brace_initializable(std::index_sequence<I...>) {
    return requires { T{(void(I), Probe{})..., Tail{}...}; };
}
/// How many of T's leading leaves are floats (stops past raster::max_vertex_floats).
template <class T, std::size_t K = 0>
constexpr std::size_t leading_float_leaves() {
    if constexpr (K > std::size_t(raster::max_vertex_floats)) return K;
    else if constexpr (brace_initializable<T, float_leaf_probe>(std::make_index_sequence<K + 1>{})) {
        return leading_float_leaves<T, K + 1>();
    } else {
        return K;
    }
}
/// Whether every leaf of the aggregate T is a float leaf.
template <class T>
constexpr bool only_float_leaves() {
    constexpr std::size_t k = leading_float_leaves<T>();
    return k > 0 && !brace_initializable<T, float_leaf_probe, any_probe>(std::make_index_sequence<k>{});
}

/// What is wrong with T as the rasterizer's input, which it reads and interpolates as an array
/// of floats with the position first.
enum class RasterInputProblem { none, not_floats, position, size };

template <class T>
constexpr RasterInputProblem raster_input_problem() {
    using P = RasterInputProblem;
    if constexpr (!std::is_object_v<T> || std::is_array_v<T>) return P::not_floats;
    else if constexpr (!std::is_trivially_copyable_v<T> || !std::is_standard_layout_v<T> ||
                       sizeof(T) % sizeof(float) != 0 || alignof(T) != alignof(float)) {
        return P::not_floats;
    } else if constexpr (std::is_aggregate_v<T> && !only_float_leaves<T>()) {
        return P::not_floats;
    } else if constexpr (sizeof(T) < sizeof(glm::vec4) || (std::is_aggregate_v<T> && !requires { T{position_probe{}}; })) {
        return P::position;
    } else if constexpr (sizeof(T) / sizeof(float) > std::size_t(raster::max_vertex_floats)) {
        return P::size;
    } else {
        return P::none;
    }
}

/// The ShaderProblem of `what` as stage output T: one of the three problems starting at
/// `not_floats` (not_floats, position, size in that order), or none.
template <class T>
constexpr ShaderProblem raster_input_problem_as(ShaderProblem not_floats) {
    constexpr RasterInputProblem p = raster_input_problem<T>();
    if constexpr (p == RasterInputProblem::none) return ShaderProblem::none;
    else return ShaderProblem(int(not_floats) + int(p) - int(RasterInputProblem::not_floats));
}

/// What a pixel stage may return.
template <class R>
inline constexpr bool is_pixel_colour = std::is_same_v<R, glm::vec4>;
template <int N>
inline constexpr bool is_pixel_colour<PixelOutput<N>> = N >= 1 && N <= raster::max_render_targets;
template <class R>
inline constexpr bool is_pixel_result = is_pixel_colour<R>;
template <class R>
inline constexpr bool is_pixel_result<std::optional<R>> = is_pixel_colour<R>;

}  // namespace detail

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

/// The first problem of the pixel stage of S for input P, or none (also without a pixel stage).
template <class S, class P>
constexpr ShaderProblem pixel_problem() {
    if constexpr (!declares_pixel<S>) return ShaderProblem::none;
    else if constexpr (!HasPixelStage<S, P>) return ShaderProblem::pixel_signature;
    else if constexpr (!is_pixel_result<std::remove_cvref_t<typename pixel_result<S, P>::type>>) {
        return ShaderProblem::pixel_return;
    } else {
        return ShaderProblem::none;
    }
}

/// The input of the geometry stage: the domain stage's output when tessellating, else the
/// vertex stage's.
template <class S, class VOut, bool tessellates>
struct pre_geometry {
    using type = VOut;
};
template <class S, class VOut>
struct pre_geometry<S, VOut, true> {
    using type = typename TessellationTypes<S, VOut>::DomainOut;
};

/// The first problem of a draw of shader S with vertices V, in the order of the list in
/// pipeline/stages.hpp; none when draw() can go ahead.
template <class S, class V>
constexpr ShaderProblem draw_problem() {
    using P = ShaderProblem;
    if constexpr (!declares_vertex<S>) {
        return P::no_vertex_stage;
    } else if constexpr (!HasVertexStage<S, V>) {
        return P::vertex_signature;
    } else {
        using VOut = std::decay_t<decltype(std::declval<const S&>().vertex(std::declval<const V&>()))>;
        if constexpr (!std::is_object_v<VOut> || !std::is_trivially_copyable_v<VOut>) {
            return P::vertex_output;
        } else if constexpr (constexpr P t = tessellation_problem<S, VOut>(); t != P::none) {
            return t;
        } else {
            constexpr bool tessellates = declares_any_tessellation<S>;
            using Prev = typename pre_geometry<S, VOut, tessellates>::type;
            if constexpr (constexpr P g = geometry_problem<S, Prev>(); g != P::none) {
                return g;
            } else {
                constexpr bool geometry = declares_geometry<S>;
                using Last = typename last_stage<S, VOut>::type;
                constexpr P first = geometry ? P::geometry_output_not_floats
                                    : tessellates ? P::domain_output_not_floats
                                                  : P::vertex_output_not_floats;
                if constexpr (constexpr P r = raster_input_problem_as<Last>(first); r != P::none) return r;
                else return pixel_problem<S, Last>();
            }
        }
    }
}

/// The first problem of a draw_screen_space() of shader S with vertices PixelIn, or none.
template <class S, class PixelIn>
constexpr ShaderProblem screen_space_problem() {
    constexpr ShaderProblem r = raster_input_problem_as<PixelIn>(ShaderProblem::screen_vertex_not_floats);
    if constexpr (r != ShaderProblem::none) return r;
    else return pixel_problem<S, PixelIn>();
}

/// Compiles only when `problem` is none: otherwise one static_assert fails, whose message says
/// what is wrong in words and is the first error the compiler prints. Returns whether `problem`
/// is none, so that the caller instantiates nothing more after a failed check.
template <ShaderProblem problem>
constexpr bool report() {
    using P = ShaderProblem;
    static_assert(problem != P::no_vertex_stage,
                  "Tessera: the shader has no vertex stage; define `Out vertex(const Vertex&) const`, with Out the "
                  "struct the next stage takes");
    static_assert(problem != P::vertex_signature,
                  "Tessera: the shader's vertex stage cannot be called as `vertex(const Vertex&) const` with the "
                  "draw's vertex type; check its parameter type and that it is a const method");
    static_assert(problem != P::vertex_output,
                  "Tessera: the vertex stage must return a trivially copyable struct (not void, no user-defined copy "
                  "or destructor): its outputs are stored between stages");
    static_assert(problem != P::missing_input_control_points,
                  "Tessera: the shader defines some tessellation members but not `static constexpr int "
                  "input_control_points`; a tessellating shader needs input_control_points, output_control_points, "
                  "tessellation_domain, partitioning, output_topology, hull, patch_constants and domain");
    static_assert(problem != P::missing_output_control_points,
                  "Tessera: the shader defines some tessellation members but not `static constexpr int "
                  "output_control_points`; a tessellating shader needs input_control_points, output_control_points, "
                  "tessellation_domain, partitioning, output_topology, hull, patch_constants and domain");
    static_assert(problem != P::missing_tessellation_domain,
                  "Tessera: the shader defines some tessellation members but not `static constexpr Domain "
                  "tessellation_domain`; a tessellating shader needs input_control_points, output_control_points, "
                  "tessellation_domain, partitioning, output_topology, hull, patch_constants and domain");
    static_assert(problem != P::missing_partitioning,
                  "Tessera: the shader defines some tessellation members but not `static constexpr Partitioning "
                  "partitioning`; a tessellating shader needs input_control_points, output_control_points, "
                  "tessellation_domain, partitioning, output_topology, hull, patch_constants and domain");
    static_assert(problem != P::missing_output_topology,
                  "Tessera: the shader defines some tessellation members but not `static constexpr OutputTopology "
                  "output_topology`; a tessellating shader needs input_control_points, output_control_points, "
                  "tessellation_domain, partitioning, output_topology, hull, patch_constants and domain");
    static_assert(problem != P::missing_hull,
                  "Tessera: the shader defines some tessellation members but not the hull stage `HullOut hull(const "
                  "InputPatch<VertexOut, input_control_points>&, int control_point_id) const`; a tessellating shader "
                  "needs input_control_points, output_control_points, tessellation_domain, partitioning, "
                  "output_topology, hull, patch_constants and domain");
    static_assert(problem != P::missing_patch_constants,
                  "Tessera: the shader defines some tessellation members but not the patch-constant stage `Constants "
                  "patch_constants(const InputPatch<VertexOut, input_control_points>&) const`; a tessellating shader "
                  "needs input_control_points, output_control_points, tessellation_domain, partitioning, "
                  "output_topology, hull, patch_constants and domain");
    static_assert(problem != P::missing_domain,
                  "Tessera: the shader defines some tessellation members but not the domain stage `DomainOut "
                  "domain(const Constants&, Location, const OutputPatch<HullOut, output_control_points>&) const`; a "
                  "tessellating shader needs input_control_points, output_control_points, tessellation_domain, "
                  "partitioning, output_topology, hull, patch_constants and domain");
    static_assert(problem != P::control_point_counts,
                  "Tessera: input_control_points and output_control_points must be `static constexpr int` constants "
                  "from 1 to 32 (D3D11's patch sizes)");
    static_assert(problem != P::tessellation_enums,
                  "Tessera: tessellation_domain, partitioning and output_topology must be `static constexpr` constants "
                  "of type pipeline::Domain, pipeline::Partitioning and pipeline::OutputTopology");
    static_assert(problem != P::topology_for_domain,
                  "Tessera: output_topology does not fit tessellation_domain: the quad and tri domains make Point, "
                  "TriangleCW or TriangleCCW, the isoline domain Point or Line");
    static_assert(problem != P::hull_signature,
                  "Tessera: the hull stage cannot be called as `hull(const InputPatch<VertexOut, "
                  "input_control_points>&, int control_point_id) const`, with VertexOut the vertex stage's output type");
    static_assert(problem != P::hull_output,
                  "Tessera: the hull stage must return its output control point (a struct), not void");
    static_assert(problem != P::patch_constants_signature,
                  "Tessera: the patch-constant stage cannot be called as `patch_constants(const InputPatch<VertexOut, "
                  "input_control_points>&) const`, with VertexOut the vertex stage's output type");
    static_assert(problem != P::edges_missing,
                  "Tessera: the patch-constant stage's struct has no `edges` member: it needs `float edges[n]` "
                  "(SV_TessFactor), n = 4 for the quad domain, 3 for tri, 2 for isoline");
    static_assert(problem != P::edges_not_floats,
                  "Tessera: the patch constants' `edges` (SV_TessFactor) must be an array of floats, `float edges[n]` "
                  "or std::array<float, n>");
    static_assert(problem != P::edges_count,
                  "Tessera: the patch constants' `edges` (SV_TessFactor) has the wrong number of factors for "
                  "tessellation_domain: 4 for quad, 3 for tri, 2 for isoline");
    static_assert(problem != P::inside_missing,
                  "Tessera: the patch-constant stage's struct has no `inside` member: the quad and tri domains need "
                  "`float inside[m]` (SV_InsideTessFactor), m = 2 for quad, 1 for tri");
    static_assert(problem != P::inside_not_floats,
                  "Tessera: the patch constants' `inside` (SV_InsideTessFactor) must be an array of floats, `float "
                  "inside[m]` or std::array<float, m>");
    static_assert(problem != P::inside_count,
                  "Tessera: the patch constants' `inside` (SV_InsideTessFactor) has the wrong number of factors for "
                  "tessellation_domain: 2 for quad, 1 for tri, and no `inside` member for isoline");
    static_assert(problem != P::domain_signature,
                  "Tessera: the domain stage cannot be called as `domain(const Constants&, Location, const "
                  "OutputPatch<HullOut, output_control_points>&) const`, with Constants the patch-constant stage's "
                  "struct, HullOut the hull stage's output and Location glm::vec2 (quad, isoline) or glm::vec3 (tri)");
    static_assert(problem != P::domain_output,
                  "Tessera: the domain stage must return a trivially copyable struct (not void): its outputs are "
                  "stored for the primitives that share them");
    static_assert(problem != P::missing_geometry,
                  "Tessera: the shader has max_vertex_count but no geometry stage `void geometry(const "
                  "std::array<In, K>&, TriangleStream<Out>&) const` (or LineStream<Out>, PointStream<Out>)");
    static_assert(problem != P::missing_max_vertex_count,
                  "Tessera: the shader has a geometry stage but no `static constexpr int max_vertex_count` (HLSL's "
                  "maxvertexcount)");
    static_assert(problem != P::max_vertex_count_type,
                  "Tessera: max_vertex_count must be a `static constexpr int` constant (HLSL's maxvertexcount)");
    static_assert(problem != P::geometry_signature,
                  "Tessera: the geometry stage must be one non-template const method `void geometry(const "
                  "std::array<In, K>& primitive, TriangleStream<Out>& stream) const` (or LineStream<Out>, "
                  "PointStream<Out>)");
    static_assert(problem != P::geometry_input_vertices,
                  "Tessera: the geometry stage takes std::array<In, K> with K = 1 (points), 2 (lines) or 3 "
                  "(triangles)");
    static_assert(problem != P::geometry_input_type,
                  "Tessera: the geometry stage's input vertex type In must be the previous stage's output type (the "
                  "domain stage's when tessellating, else the vertex stage's)");
    static_assert(problem != P::vertex_output_not_floats,
                  "Tessera: the vertex stage's output must be a struct of floats (float, glm::vec2/3/4, glm float "
                  "matrices, arrays and structs of these) so that it can be interpolated; found a member that is not "
                  "(or a base class with members, or a virtual function)");
    static_assert(problem != P::vertex_output_position,
                  "Tessera: the vertex stage's output goes to the rasterizer, so its first member must be the "
                  "clip-space position SV_Position as a glm::vec4");
    static_assert(problem != P::vertex_output_size,
                  "Tessera: the vertex stage's output has more floats than the rasterizer carries "
                  "(raster::max_vertex_floats, the position included)");
    static_assert(problem != P::domain_output_not_floats,
                  "Tessera: the domain stage's output must be a struct of floats (float, glm::vec2/3/4, glm float "
                  "matrices, arrays and structs of these) so that it can be interpolated; found a member that is not "
                  "(or a base class with members, or a virtual function)");
    static_assert(problem != P::domain_output_position,
                  "Tessera: the domain stage's output goes to the rasterizer, so its first member must be the "
                  "clip-space position SV_Position as a glm::vec4");
    static_assert(problem != P::domain_output_size,
                  "Tessera: the domain stage's output has more floats than the rasterizer carries "
                  "(raster::max_vertex_floats, the position included)");
    static_assert(problem != P::geometry_output_not_floats,
                  "Tessera: the geometry stage's output vertex (its stream's vertex type) must be a struct of floats "
                  "(float, glm::vec2/3/4, glm float matrices, arrays and structs of these) so that it can be "
                  "interpolated; found a member that is not (or a base class with members, or a virtual function)");
    static_assert(problem != P::geometry_output_position,
                  "Tessera: the geometry stage's output vertex goes to the rasterizer, so its first member must be "
                  "the clip-space position SV_Position as a glm::vec4");
    static_assert(problem != P::geometry_output_size,
                  "Tessera: the geometry stage's output vertex has more floats than the rasterizer carries "
                  "(raster::max_vertex_floats, the position included)");
    static_assert(problem != P::screen_vertex_not_floats,
                  "Tessera: draw_screen_space's vertices must be a struct of floats (float, glm::vec2/3/4, glm float "
                  "matrices, arrays and structs of these) so that they can be interpolated; found a member that is "
                  "not (or a base class with members, or a virtual function)");
    static_assert(problem != P::screen_vertex_position,
                  "Tessera: draw_screen_space's vertices must start with the screen-space position (x, y, z, w) as a "
                  "glm::vec4");
    static_assert(problem != P::screen_vertex_size,
                  "Tessera: draw_screen_space's vertices have more floats than the rasterizer carries "
                  "(raster::max_vertex_floats, the position included)");
    static_assert(problem != P::pixel_signature,
                  "Tessera: the pixel stage cannot be called as `pixel(const In&) const` or `pixel(const In&, const "
                  "PixelContext<In>&) const`, with In the output type of the last stage before the rasterizer "
                  "(geometry, else domain, else vertex)");
    static_assert(problem != P::pixel_return,
                  "Tessera: the pixel stage must return glm::vec4, PixelOutput<N> with N from 1 to 8, or "
                  "std::optional of either (nullopt discards the pixel, as HLSL's clip)");
    return problem == P::none;
}

}  // namespace detail

/// How a Renderer runs: worker threads (0: the hardware's concurrency) and the edge of its
/// square screen tiles in pixels (a multiple of 8, 8 .. 4096).
struct RendererOptions {
    int threads = 0;                                       ///< worker threads; 0: all cores
    int tile_size = raster::TileBins::default_tile_size;  ///< screen tile edge in pixels (a multiple of 8)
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
/// Patches per front-end chunk when tessellating (a patch makes many primitives).
inline constexpr std::size_t patches_per_chunk = 16;
/// Vertices per piece of the parallel vertex stage.
inline constexpr std::size_t vertices_per_chunk = 1024;

// ---------------------------------------------------------------------------------------------

template <class Shader, class Vertex>
DrawStats Renderer::draw(const Shader& shader, std::span<const Vertex> vertices, const IndexBuffer& indices,
                         const DrawArgs& args, const PipelineState& state, const RenderTargets& targets) {
    // The shader's first problem, if any, as one message in words (pipeline/stages.hpp lists the
    // checks); nothing else is instantiated for a shader that has one.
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
        // Counted locally and added once per tile: a counter in shared memory written per pixel
        // would bounce its cache line between the threads.
        std::uint64_t pixels_shaded = 0;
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
        workers_[std::size_t(worker_index)].pixels_shaded += pixels_shaded;
    });
    for (const Worker& w : workers_) stats.pixels_shaded += w.pixels_shaded;
}

}  // namespace tessera::pipeline
