// The optional programmable stages between the vertex stage and the rasterizer: hull and patch
// constants, domain, and geometry with its output streams. A shader opts into them by defining
// the methods and constants below; draw() detects them with these concepts.
//
// Compile-time checks. Renderer::draw() and draw_screen_space() check the shader before they
// instantiate anything else and stop at the first problem with one static_assert whose message
// starts with "Tessera:" and says what is wrong, in this order:
//   1. a `vertex` member exists and is callable as `vertex(const Vertex&) const` with the draw's
//      vertex type, and returns a trivially copyable struct;
//   2. tessellation is all or nothing: a shader that defines some of input_control_points,
//      output_control_points, tessellation_domain, partitioning, output_topology, hull,
//      patch_constants and domain is told the first one it lacks; then the control-point counts
//      (1 .. 32), the enum constants, the output topology for the domain (as the tessellator
//      would throw at run time), the hull, patch-constant and domain signatures, and the patch
//      constants' `edges` (4 quad, 3 tri, 2 isoline) and `inside` (2 quad, 1 tri, none isoline)
//      arrays of floats;
//   3. a geometry stage has both `geometry` and `max_vertex_count`, the exact signature below with
//      1 to 3 input vertices, and takes the previous stage's output type;
//   4. the output of the last stage before the rasterizer (geometry, else domain, else vertex) is
//      a struct of floats (float, glm vectors and matrices of float, arrays and structs of them)
//      with the clip-space position SV_Position first as a glm::vec4 and at most
//      raster::max_vertex_floats floats: the rasterizer interpolates it as an array of floats;
//   5. a `pixel` member, if there is one, is callable with that struct (with or without a
//      PixelContext) and returns glm::vec4, PixelOutput<N> (N 1 .. 8) or std::optional of either.
// tests/compile_fail/ holds one deliberately wrong shader per check and expects its message.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <typeinfo>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/tessellator.hpp"

namespace tessera::pipeline {

/// InputPatch<T, N> / OutputPatch<T, N>: a patch's control points, indexable like HLSL's.
template <class T, int N>
struct Patch {
    static_assert(N >= 1 && N <= 32, "D3D11 patches have 1 to 32 control points");
    std::array<T, std::size_t(N)> points;  ///< the control points in patch order
    /// Control point i (unchecked, as HLSL's patch[i]).
    const T& operator[](std::size_t i) const { return points[i]; }
    /// Control point i, writable (unchecked).
    T& operator[](std::size_t i) { return points[i]; }
    /// The number of control points, N.
    static constexpr int size() { return N; }
};
/// The hull and patch-constant stages' input: the vertex stage's outputs for one patch.
template <class T, int N>
using InputPatch = Patch<T, N>;
/// The domain stage's input: the hull stage's output control points for one patch.
template <class T, int N>
using OutputPatch = Patch<T, N>;

/// The name of a shader for error messages: its `name` member if it has one, else its type.
template <class S>
std::string_view shader_name() {
    if constexpr (requires { S::name; }) return S::name;
    else return typeid(S).name();
}

// ---------------------------------------------------------------------------------------------
// Tessellation. A tessellating shader defines
//   static constexpr int input_control_points, output_control_points;
//   static constexpr Domain tessellation_domain; static constexpr Partitioning partitioning;
//   static constexpr OutputTopology output_topology;
//   HullOut hull(const InputPatch<VertexOut, input_control_points>&, int control_point_id) const;
//   Constants patch_constants(const InputPatch<VertexOut, input_control_points>&) const;
//   DomainOut domain(const Constants&, Location, const OutputPatch<HullOut, output_control_points>&) const;
// where Constants has `float edges[n]` (SV_TessFactor) and, for quad and tri domains,
// `float inside[m]` (SV_InsideTessFactor), and Location is glm::vec2 (quad, isoline) or
// glm::vec3 (tri) as SV_DomainLocation.

/// SV_DomainLocation's type for a domain: glm::vec3 (u, v, w) for tri, glm::vec2 (u, v) for quad
/// and isoline.
template <Domain D>
using DomainLocation = std::conditional_t<D == Domain::Tri, glm::vec3, glm::vec2>;

/// Whether S is a tessellating shader for vertex-stage output VOut: it has the five constants and
/// hull and patch-constant stages callable with an InputPatch of VOut. (draw() checks the rest,
/// the domain stage and the patch constants, with a message for each problem.)
template <class S, class VOut>
concept HasTessellation = requires {
    { S::input_control_points } -> std::convertible_to<int>;
    { S::output_control_points } -> std::convertible_to<int>;
    { S::tessellation_domain } -> std::convertible_to<Domain>;
    { S::partitioning } -> std::convertible_to<Partitioning>;
    { S::output_topology } -> std::convertible_to<OutputTopology>;
} && requires(const S& s, const InputPatch<VOut, S::input_control_points>& in) {
    s.hull(in, 0);
    s.patch_constants(in);
};

/// The types a tessellating shader S (with vertex-stage output VOut) passes between its stages.
template <class S, class VOut>
struct TessellationTypes {
    /// The hull and patch-constant stages' input patch.
    using Input = InputPatch<VOut, S::input_control_points>;
    /// One output control point of the hull stage.
    using HullOut = std::decay_t<decltype(std::declval<const S&>().hull(std::declval<const Input&>(), 0))>;
    /// The domain stage's patch of hull outputs.
    using Output = OutputPatch<HullOut, S::output_control_points>;
    /// The patch-constant stage's struct (edges and inside factors, and anything else).
    using Constants = std::decay_t<decltype(std::declval<const S&>().patch_constants(std::declval<const Input&>()))>;
    /// SV_DomainLocation for the shader's domain.
    using Location = DomainLocation<S::tessellation_domain>;
    /// The domain stage's output vertex.
    using DomainOut = std::decay_t<decltype(std::declval<const S&>().domain(
        std::declval<const Constants&>(), std::declval<const Location&>(), std::declval<const Output&>()))>;
};

// ---------------------------------------------------------------------------------------------
// Geometry. A geometry shader defines
//   static constexpr int max_vertex_count;
//   void geometry(const std::array<In, K>& primitive, XStream<Out>& stream) const;
// with K = 1 (point), 2 (line) or 3 (triangle) vertices and XStream one of TriangleStream,
// LineStream, PointStream. Strips it emits become lists.

/// What a geometry-stage output stream makes; the value is the vertices per primitive.
enum class StreamTopology : std::uint8_t {
    Point = 1,    ///< PointStream
    Line = 2,     ///< LineStream (strips become lists)
    Triangle = 3  ///< TriangleStream (strips become lists)
};

/// The GS output stream: Append and RestartStrip as in HLSL; strips become lists in the
/// caller's buffer. Throws std::runtime_error naming the shader when more than its declared
/// maximum vertex count is appended.
template <class V, StreamTopology T>
class Stream {
public:
    using Vertex = V;                                    ///< the geometry stage's output vertex
    static constexpr StreamTopology topology = T;         ///< what the stream makes
    static constexpr int vertices_per_primitive = int(T); ///< 1, 2 or 3
    /// List vertices that max_vertex_count appended vertices can make.
    static constexpr std::size_t capacity_for(int max_vertex_count) {
        const std::size_t n = std::size_t(max_vertex_count < 0 ? 0 : max_vertex_count);
        return T == StreamTopology::Point ? n : T == StreamTopology::Line ? 2 * (n > 1 ? n - 1 : 0) : 3 * (n > 2 ? n - 2 : 0);
    }

    /// out must hold capacity_for(max_vertex_count) vertices.
    Stream(V* out, int max_vertex_count, std::string_view shader) : out_(out), max_(max_vertex_count), shader_(shader) {}

    /// Appends a vertex to the current strip (HLSL's Append); a strip's third and later
    /// vertices (second and later for lines) complete a primitive.
    void Append(const V& v) {
        if (++appended_ > max_) {
            throw std::runtime_error("geometry shader " + std::string(shader_) + " appended more than its maxvertexcount of " +
                                     std::to_string(max_) + " vertices");
        }
        if constexpr (T == StreamTopology::Point) {
            out_[size_++] = v;
        } else if constexpr (T == StreamTopology::Line) {
            if (strip_count_ >= 1) {
                out_[size_++] = last_[1];
                out_[size_++] = v;
            }
            last_[1] = v;
        } else {
            if (strip_count_ >= 2) {
                // As the input assembler's strips: odd triangles are (i, i + 2, i + 1).
                const bool odd = strip_count_ % 2 == 1;
                out_[size_++] = last_[0];
                out_[size_++] = odd ? v : last_[1];
                out_[size_++] = odd ? last_[1] : v;
            }
            last_[0] = last_[1];
            last_[1] = v;
        }
        ++strip_count_;
    }
    /// Ends the current strip (HLSL's RestartStrip): the next vertex starts a new one.
    void RestartStrip() { strip_count_ = 0; }

    /// List vertices written so far.
    std::size_t size() const { return size_; }

private:
    V* out_;
    int max_;
    std::string_view shader_;
    int appended_ = 0;
    int strip_count_ = 0;
    std::size_t size_ = 0;
    std::array<V, 2> last_{};  ///< the strip's last two vertices
};

/// HLSL's TriangleStream<V>: the geometry stage emits triangle strips.
template <class V>
using TriangleStream = Stream<V, StreamTopology::Triangle>;
/// HLSL's LineStream<V>: the geometry stage emits line strips.
template <class V>
using LineStream = Stream<V, StreamTopology::Line>;
/// HLSL's PointStream<V>: the geometry stage emits points.
template <class V>
using PointStream = Stream<V, StreamTopology::Point>;

namespace detail {
template <class M>
struct geometry_signature;
template <class S, class In, std::size_t K, class St>
struct geometry_signature<void (S::*)(const std::array<In, K>&, St&) const> {
    using Input = In;
    static constexpr int input_vertices = int(K);
    using Stream = St;
    using Out = typename St::Vertex;
};
}  // namespace detail

/// Whether S has a geometry stage: max_vertex_count and a single const `geometry` method of the
/// form above.
template <class S>
concept HasGeometryStage = requires {
    { S::max_vertex_count } -> std::convertible_to<int>;
    typename detail::geometry_signature<decltype(&S::geometry)>::Stream;
};

/// A geometry shader's types: Input (its input vertex), input_vertices (K), Stream and Out (the
/// emitted vertex).
template <class S>
using GeometryTypes = detail::geometry_signature<decltype(&S::geometry)>;


// ---------------------------------------------------------------------------------------------
// Diagnostics: what draw() checks before it instantiates a stage (see the list at the top).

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
    else if constexpr (!requires { typename detail::geometry_signature<decltype(&S::geometry)>::Stream; }) {
        return P::geometry_signature;
    } else {
        using G = detail::geometry_signature<decltype(&S::geometry)>;
        if constexpr (G::input_vertices < 1 || G::input_vertices > 3) return P::geometry_input_vertices;
        else if constexpr (!std::is_same_v<typename G::Input, Prev>) return P::geometry_input_type;
        else return P::none;
    }
}

}  // namespace detail

}  // namespace tessera::pipeline
