// Compile-time checks of a shader. Renderer::draw() and draw_screen_space() check the shader
// before they instantiate anything else and stop at the first problem with one static_assert
// whose message starts with "Tessera:" and says what is wrong, in this order:
//   1. a `vertex` member exists and is callable as `vertex(const Vertex&) const` with the draw's
//      vertex type, and returns a trivially copyable struct;
//   2. tessellation is all or nothing: a shader that defines some of input_control_points,
//      output_control_points, tessellation_domain, partitioning, output_topology, hull,
//      patch_constants and domain is told the first one it lacks; then the control-point counts
//      (1 .. 32), the enum constants, the output topology for the domain (as the tessellator
//      would throw at run time), the hull, patch-constant and domain signatures, and the patch
//      constants' `edges` (4 quad, 3 tri, 2 isoline) and `inside` (2 quad, 1 tri, none isoline)
//      arrays of floats;
//   3. a geometry stage has both `geometry` and `max_vertex_count`, the signature of pipeline/stages.hpp with
//      1 to 3 input vertices, and takes the previous stage's output type;
//   4. the output of the last stage before the rasterizer (geometry, else domain, else vertex) is
//      a struct of floats (float, glm vectors and matrices of float, arrays and structs of them)
//      with the clip-space position SV_Position first as a glm::vec4 and at most
//      raster::max_vertex_floats floats: the rasterizer interpolates it as an array of floats;
//   5. a `pixel` member, if there is one, is callable with that struct (with or without a
//      PixelContext) and returns glm::vec4, PixelOutput<N> (N 1 .. 8) or std::optional of either.
// tests/compile_fail/ holds one deliberately wrong shader per check and expects its message.
#pragma once

#include <cstddef>
#include <optional>
#include <type_traits>
#include <utility>

#include <glm/fwd.hpp>
#include <glm/vec4.hpp>

#include "pipeline/stages.hpp"
#include "raster/state.hpp"

namespace tessera::pipeline {


namespace detail {

/// The first thing wrong with a shader, for draw()'s static_asserts; `none` when it is fine.
enum class ShaderProblem {
    none,
    // The vertex stage.
    no_vertex_stage,
    vertex_signature,
    vertex_output,
    // Tessellation: a member missing from a shader that defines some of them.
    missing_input_control_points,
    missing_output_control_points,
    missing_tessellation_domain,
    missing_partitioning,
    missing_output_topology,
    missing_hull,
    missing_patch_constants,
    missing_domain,
    // Tessellation: a member of the wrong kind.
    control_point_counts,
    tessellation_enums,
    topology_for_domain,
    hull_signature,
    hull_output,
    patch_constants_signature,
    edges_missing,
    edges_not_floats,
    edges_count,
    inside_missing,
    inside_not_floats,
    inside_count,
    domain_signature,
    domain_output,
    // Geometry.
    missing_geometry,
    missing_max_vertex_count,
    max_vertex_count_type,
    geometry_signature,
    geometry_input_vertices,
    geometry_input_type,
    // The rasterizer's input: the last pre-raster stage's output.
    vertex_output_not_floats,
    vertex_output_position,
    vertex_output_size,
    domain_output_not_floats,
    domain_output_position,
    domain_output_size,
    geometry_output_not_floats,
    geometry_output_position,
    geometry_output_size,
    screen_vertex_not_floats,
    screen_vertex_position,
    screen_vertex_size,
    // The pixel stage.
    pixel_signature,
    pixel_return,
};

/// One member of every name a stage is detected by. Deriving from both S and this makes a name
/// ambiguous exactly when S declares it too, whatever S's member is (overloaded, a template,
/// static or not), which `&S::name` alone cannot tell for overloads and templates.
struct stage_names {
    int vertex, hull, patch_constants, domain, geometry, pixel;
    int input_control_points, output_control_points, tessellation_domain, partitioning, output_topology;
    int max_vertex_count;
};
template <class S>
struct with_stage_names : S, stage_names {};
template <class S>
concept derivable = std::is_class_v<S> && !std::is_final_v<S>;

// Whether S declares a member of each name (for a final S only what `&S::name` can see).
template <class S>
concept declares_vertex = requires { &S::vertex; } || (derivable<S> && !requires { &with_stage_names<S>::vertex; });
template <class S>
concept declares_hull = requires { &S::hull; } || (derivable<S> && !requires { &with_stage_names<S>::hull; });
template <class S>
concept declares_patch_constants =
    requires { &S::patch_constants; } || (derivable<S> && !requires { &with_stage_names<S>::patch_constants; });
template <class S>
concept declares_domain = requires { &S::domain; } || (derivable<S> && !requires { &with_stage_names<S>::domain; });
template <class S>
concept declares_geometry = requires { &S::geometry; } || (derivable<S> && !requires { &with_stage_names<S>::geometry; });
template <class S>
concept declares_pixel = requires { &S::pixel; } || (derivable<S> && !requires { &with_stage_names<S>::pixel; });
template <class S>
concept declares_input_control_points =
    requires { S::input_control_points; } || (derivable<S> && !requires { &with_stage_names<S>::input_control_points; });
template <class S>
concept declares_output_control_points =
    requires { S::output_control_points; } || (derivable<S> && !requires { &with_stage_names<S>::output_control_points; });
template <class S>
concept declares_tessellation_domain =
    requires { S::tessellation_domain; } || (derivable<S> && !requires { &with_stage_names<S>::tessellation_domain; });
template <class S>
concept declares_partitioning =
    requires { S::partitioning; } || (derivable<S> && !requires { &with_stage_names<S>::partitioning; });
template <class S>
concept declares_output_topology =
    requires { S::output_topology; } || (derivable<S> && !requires { &with_stage_names<S>::output_topology; });
template <class S>
concept declares_max_vertex_count =
    requires { S::max_vertex_count; } || (derivable<S> && !requires { &with_stage_names<S>::max_vertex_count; });

/// Whether S declares any of the eight tessellation members.
template <class S>
concept declares_any_tessellation = declares_input_control_points<S> || declares_output_control_points<S> ||
                                    declares_tessellation_domain<S> || declares_partitioning<S> ||
                                    declares_output_topology<S> || declares_hull<S> ||
                                    declares_patch_constants<S> || declares_domain<S>;

template <int>
struct int_constant {};
template <Domain>
struct domain_constant {};
template <Partitioning>
struct partitioning_constant {};
template <OutputTopology>
struct topology_constant {};

/// The number of floats in a patch-constant factor array M: N for float[N] and
/// std::array<float, N>, std::dynamic_extent for anything else std::span<const float> takes
/// (checked at run time by the tessellator), -1 for what is not floats at all.
template <class M>
constexpr std::ptrdiff_t factor_count() {
    using T = std::remove_cvref_t<M>;
    if constexpr (std::is_array_v<T>) {
        if constexpr (std::is_same_v<std::remove_cv_t<std::remove_all_extents_t<T>>, float> && std::rank_v<T> == 1) {
            return std::ptrdiff_t(std::extent_v<T>);
        } else {
            return -1;
        }
    } else if constexpr (requires { typename std::tuple_size<T>::type; typename T::value_type; } &&
                         std::is_constructible_v<std::span<const float>, const T&>) {
        return std::ptrdiff_t(std::tuple_size_v<T>);
    } else if constexpr (std::is_constructible_v<std::span<const float>, const T&>) {
        return std::ptrdiff_t(std::dynamic_extent);
    } else {
        return -1;
    }
}

/// Whether `have` floats (from factor_count) can be `want` factors.
constexpr bool factor_count_fits(std::ptrdiff_t have, std::size_t want) {
    return have == std::ptrdiff_t(std::dynamic_extent) || have == std::ptrdiff_t(want);
}

/// The first tessellation member S lacks when it declares some of them, else none.
template <class S>
constexpr ShaderProblem missing_tessellation_member() {
    using P = ShaderProblem;
    if constexpr (!declares_any_tessellation<S>) return P::none;
    else if constexpr (!declares_input_control_points<S>) return P::missing_input_control_points;
    else if constexpr (!declares_output_control_points<S>) return P::missing_output_control_points;
    else if constexpr (!declares_tessellation_domain<S>) return P::missing_tessellation_domain;
    else if constexpr (!declares_partitioning<S>) return P::missing_partitioning;
    else if constexpr (!declares_output_topology<S>) return P::missing_output_topology;
    else if constexpr (!declares_hull<S>) return P::missing_hull;
    else if constexpr (!declares_patch_constants<S>) return P::missing_patch_constants;
    else if constexpr (!declares_domain<S>) return P::missing_domain;
    else return P::none;
}

/// The patch constants' problem, for a tessellating shader whose patch-constant stage returns C.
template <class C, Domain D>
constexpr ShaderProblem patch_constants_problem() {
    using P = ShaderProblem;
    if constexpr (!requires(const C& c) { c.edges; }) {
        return P::edges_missing;
    } else {
        constexpr std::ptrdiff_t edges = factor_count<decltype(std::declval<const C&>().edges)>();
        if constexpr (edges < 0) return P::edges_not_floats;
        else if constexpr (!factor_count_fits(edges, outer_factor_count(D))) return P::edges_count;
        else if constexpr (!requires(const C& c) { c.inside; }) {
            return inner_factor_count(D) == 0 ? P::none : P::inside_missing;
        } else {
            constexpr std::ptrdiff_t inside = factor_count<decltype(std::declval<const C&>().inside)>();
            if constexpr (inside < 0) return P::inside_not_floats;
            else if constexpr (!factor_count_fits(inside, inner_factor_count(D))) return P::inside_count;
            else return P::none;
        }
    }
}

/// The first problem of a shader S that declares tessellation members, for vertex-stage output
/// VOut; none for a shader that declares none of them or all of them right.
template <class S, class VOut>
constexpr ShaderProblem tessellation_problem() {
    using P = ShaderProblem;
    if constexpr (!declares_any_tessellation<S>) {
        return P::none;
    } else if constexpr (constexpr P missing = missing_tessellation_member<S>(); missing != P::none) {
        return missing;
    } else if constexpr (!requires {
                             typename int_constant<S::input_control_points>;
                             typename int_constant<S::output_control_points>;
                         }) {
        return P::control_point_counts;
    } else if constexpr (!(S::input_control_points >= 1 && S::input_control_points <= 32 &&
                           S::output_control_points >= 1 && S::output_control_points <= 32)) {
        return P::control_point_counts;
    } else if constexpr (!requires {
                             typename domain_constant<S::tessellation_domain>;
                             typename partitioning_constant<S::partitioning>;
                             typename topology_constant<S::output_topology>;
                         }) {
        return P::tessellation_enums;
    } else if constexpr (!topology_valid_for_domain(S::tessellation_domain, S::output_topology)) {
        return P::topology_for_domain;
    } else {
        using Input = InputPatch<VOut, S::input_control_points>;
        if constexpr (!requires(const S& s, const Input& in) { s.hull(in, 0); }) {
            return P::hull_signature;
        } else if constexpr (!std::is_object_v<std::decay_t<decltype(std::declval<const S&>().hull(
                                 std::declval<const Input&>(), 0))>>) {
            return P::hull_output;
        } else if constexpr (!requires(const S& s, const Input& in) { s.patch_constants(in); }) {
            return P::patch_constants_signature;
        } else {
            using C = std::decay_t<decltype(std::declval<const S&>().patch_constants(std::declval<const Input&>()))>;
            if constexpr (constexpr P p = patch_constants_problem<C, S::tessellation_domain>(); p != P::none) {
                return p;
            } else {
                using HullOut = std::decay_t<decltype(std::declval<const S&>().hull(std::declval<const Input&>(), 0))>;
                using Output = OutputPatch<HullOut, S::output_control_points>;
                using Location = DomainLocation<S::tessellation_domain>;
                if constexpr (!requires(const S& s, const C& c, const Location& l, const Output& o) {
                                  s.domain(c, l, o);
                              }) {
                    return P::domain_signature;
                } else {
                    using DOut = std::decay_t<decltype(std::declval<const S&>().domain(
                        std::declval<const C&>(), std::declval<const Location&>(), std::declval<const Output&>()))>;
                    if constexpr (!std::is_trivially_copyable_v<DOut> || !std::is_object_v<DOut>) return P::domain_output;
                    else return P::none;
                }
            }
        }
    }
}

/// The first problem of S's geometry stage, whose input comes from a stage with output Prev;
/// none for a shader without a geometry stage.
template <class S, class Prev>
constexpr ShaderProblem geometry_problem() {
    using P = ShaderProblem;
    if constexpr (!declares_geometry<S> && !declares_max_vertex_count<S>) return P::none;
    else if constexpr (!declares_geometry<S>) return P::missing_geometry;
    else if constexpr (!declares_max_vertex_count<S>) return P::missing_max_vertex_count;
    else if constexpr (!requires { typename int_constant<S::max_vertex_count>; }) return P::max_vertex_count_type;
    else if constexpr (!requires { typename detail::geometry_signature<detail::OneLaneGeometry<S>>::Stream; }) {
        return P::geometry_signature;
    } else {
        using G = detail::geometry_signature<detail::OneLaneGeometry<S>>;
        if constexpr (G::input_vertices < 1 || G::input_vertices > 3) return P::geometry_input_vertices;
        else if constexpr (!std::is_same_v<typename G::Input, Prev>) return P::geometry_input_type;
        else return P::none;
    }
}

}  // namespace detail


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

// The list every message about a missing tessellation member ends with (a macro: static_assert
// takes only string literals, which concatenate).
#define TESSERA_TESSELLATION_MEMBERS                                                                   \
    "; a tessellating shader needs input_control_points, output_control_points, tessellation_domain, " \
    "partitioning, output_topology, hull, patch_constants and domain"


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
                  "input_control_points`" TESSERA_TESSELLATION_MEMBERS);
    static_assert(problem != P::missing_output_control_points,
                  "Tessera: the shader defines some tessellation members but not `static constexpr int "
                  "output_control_points`" TESSERA_TESSELLATION_MEMBERS);
    static_assert(problem != P::missing_tessellation_domain,
                  "Tessera: the shader defines some tessellation members but not `static constexpr Domain "
                  "tessellation_domain`" TESSERA_TESSELLATION_MEMBERS);
    static_assert(problem != P::missing_partitioning,
                  "Tessera: the shader defines some tessellation members but not `static constexpr Partitioning "
                  "partitioning`" TESSERA_TESSELLATION_MEMBERS);
    static_assert(problem != P::missing_output_topology,
                  "Tessera: the shader defines some tessellation members but not `static constexpr OutputTopology "
                  "output_topology`" TESSERA_TESSELLATION_MEMBERS);
    static_assert(problem != P::missing_hull,
                  "Tessera: the shader defines some tessellation members but not the hull stage `HullOut hull(const "
                  "InputPatch<VertexOut, input_control_points>&, int control_point_id) const`" TESSERA_TESSELLATION_MEMBERS);
    static_assert(problem != P::missing_patch_constants,
                  "Tessera: the shader defines some tessellation members but not the patch-constant stage `Constants "
                  "patch_constants(const InputPatch<VertexOut, input_control_points>&) const`" TESSERA_TESSELLATION_MEMBERS);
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

}  // namespace tessera::pipeline
