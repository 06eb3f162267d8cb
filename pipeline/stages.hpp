// The optional programmable stages between the vertex stage and the rasterizer: hull and patch
// constants, domain, and geometry with its output streams. A shader opts into them by defining
// the methods and constants below; draw() detects them with these concepts.
//
// Also the pixel stage's types (PixelOutput, PixelContext) and what draw() deduces from a
// shader's stages: its pixel result and the last stage before the rasterizer. The compile-time
// checks of a shader are in pipeline/shader_checks.hpp.
#pragma once

#include <array>
#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <typeinfo>

#include <optional>

#include <glm/fwd.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/hlsl.hpp"
#include "pipeline/lanes.hpp"
#include "pipeline/tessellator.hpp"
#include "raster/clipper.hpp"
#include "raster/output_merger.hpp"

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
// LineStream, PointStream. Strips it emits become lists. Written once over a lane type, as
//   template <class F> void geometry(const std::array<In<F>, K>&, XStream<Out<F>>&) const;
// the pipeline runs it on N primitives a call (the lane Stream below); a branch becomes the
// mask of Append and RestartStrip.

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
    /// Append(v) where `where` holds: the one-lane form of a lane stream's masked Append, for a
    /// stage written once over a lane type whose branch is a mask.
    void Append(const V& v, bool where) {
        if (where) Append(v);
    }
    /// Ends the current strip (HLSL's RestartStrip): the next vertex starts a new one.
    void RestartStrip() { strip_count_ = 0; }
    /// RestartStrip() where `where` holds (the one-lane form of the lane stream's).
    void RestartStrip(bool where) {
        if (where) RestartStrip();
    }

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

/// The GS output stream of N invocations at once, for a geometry stage written over a lane type
/// (V = T<Lanes<N>>, RebindLanes): lane i's Append and RestartStrip are those of invocation i's
/// one-lane Stream<T<float>, T>, whose list it writes to its own part of the caller's buffer, so
/// every invocation makes the bytes its one-lane call makes. Lanes from `live` on are padding:
/// what they append is dropped.
template <class V, StreamTopology T>
    requires(lanes_of_struct<V> > 1)
class Stream<V, T> {
public:
    using Vertex = V;                                     ///< the geometry stage's output, N invocations
    using One = RebindLanes<V, float>;                    ///< one invocation's output vertex
    using Lane = Stream<One, T>;                          ///< one invocation's stream
    static constexpr int lanes = lanes_of_struct<V>;      ///< N
    static constexpr StreamTopology topology = T;          ///< what the stream makes
    static constexpr int vertices_per_primitive = int(T);  ///< 1, 2 or 3
    /// List vertices that max_vertex_count appended vertices make in one invocation.
    static constexpr std::size_t capacity_for(int max_vertex_count) { return Lane::capacity_for(max_vertex_count); }

    /// Lane i < live writes its list at out + i * stride; stride >= capacity_for(max_vertex_count).
    Stream(One* out, std::size_t stride, int live, int max_vertex_count, std::string_view shader)
        : Stream(out, stride, max_vertex_count, shader, std::make_index_sequence<std::size_t(lanes)>{}) {
        live_ = live < 0 ? 0 : live > lanes ? lanes : live;
    }

    /// Appends lane i of v to lane i's strip, for every live lane.
    void Append(const V& v) { append(v, live_bits()); }
    /// Appends lane i of v to lane i's strip where `where` holds: an invocation that would not
    /// reach its Append (a branch become a mask) appends nothing.
    void Append(const V& v, const LaneMask<lanes>& where) { append(v, where.bits() & live_bits()); }
    /// Ends every live lane's strip.
    void RestartStrip() { restart(live_bits()); }
    /// Ends the strips of the lanes where `where` holds.
    void RestartStrip(const LaneMask<lanes>& where) { restart(where.bits() & live_bits()); }

    /// List vertices lane i has written so far.
    std::size_t size(int i) const { return lanes_[std::size_t(i)].size(); }

private:
    template <std::size_t... I>
    Stream(One* out, std::size_t stride, int max_vertex_count, std::string_view shader, std::index_sequence<I...>)
        : lanes_{Lane(out + I * stride, max_vertex_count, shader)...} {}
    unsigned live_bits() const { return live_ >= 32 ? ~0u : (1u << live_) - 1u; }
    void append(const V& v, unsigned bits) {
        if (bits == 0) return;
        One one[lanes];
        scatter_lanes<lanes, One>(v, live_, one);
        for (; bits != 0; bits &= bits - 1) {
            const int i = std::countr_zero(bits);
            lanes_[std::size_t(i)].Append(one[i]);
        }
    }
    void restart(unsigned bits) {
        for (; bits != 0; bits &= bits - 1) lanes_[std::size_t(std::countr_zero(bits))].RestartStrip();
    }

    std::array<Lane, std::size_t(lanes)> lanes_;
    int live_ = 0;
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
/// &S::geometry; where S's geometry stage is a template of the lane type (written once for one
/// lane and N), its one-lane form &S::geometry<float>.
template <class S>
consteval auto one_lane_geometry() {
    if constexpr (requires { &S::geometry; }) return &S::geometry;
    else if constexpr (requires { &S::template geometry<float>; }) return &S::template geometry<float>;
    else return nullptr;
}
/// The type of one_lane_geometry<S>().
template <class S>
using OneLaneGeometry = decltype(one_lane_geometry<S>());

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
    typename detail::geometry_signature<detail::OneLaneGeometry<S>>::Stream;
};

/// A geometry shader's types: Input (its input vertex), input_vertices (K), Stream and Out (the
/// emitted vertex).
template <class S>
using GeometryTypes = detail::geometry_signature<detail::OneLaneGeometry<S>>;

// ---------------------------------------------------------------------------------------------
// The pixel stage.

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

namespace detail {
template <int Bit, int N, int... I>
Lanes<N> quad_difference(const Lanes<N>& v, std::integer_sequence<int, I...>) {
    return Lanes<N>(__builtin_shufflevector(v.v, v.v, (I | Bit)...) - __builtin_shufflevector(v.v, v.v, (I & ~Bit)...));
}
/// Lane i's value at lane i | Bit minus its value at lane i & ~Bit, every lane: the fine
/// derivative across 2 x 2 quads of lanes (Bit 1: ddx within a row, 2: ddy within a column),
/// two shuffles and a subtraction.
template <int Bit, int N>
Lanes<N> quad_difference(const Lanes<N>& v) {
    static_assert(Bit == 1 || Bit == 2);
    return quad_difference<Bit>(v, std::make_integer_sequence<int, N>{});
}
}  // namespace detail

/// The pixel context of N lanes: quads of 4 lanes (lane 4q + 0 .. 3 is quad q's top-left,
/// top-right, bottom-left, bottom-right), each quad of its own primitive (quads of several
/// primitives of a draw share a call). ddx and ddy are the one-lane context's, for every lane at
/// once.
template <template <class> class T, int N>
class PixelContext<T<Lanes<N>>> {
public:
    /// The context of the batch `in`: quad q is of the primitive with SV_IsFrontFace bit q of
    /// `front_faces` and SV_PrimitiveID primitive_ids[q].
    PixelContext(const T<Lanes<N>>& in, unsigned front_faces, const std::uint32_t (&primitive_ids)[N / 4])
        : in_(in) {
        std::uint32_t faces = 0;
        std::int32_t ids[N];
        for (int q = 0; q < N / 4; ++q) {
            if (front_faces & (1u << q)) faces |= 15u << (4 * q);
            for (int i = 0; i < 4; ++i) ids[4 * q + i] = std::int32_t(primitive_ids[q]);
        }
        front_face_ = LaneMask<N>::from_bits(faces);
        std::memcpy(&ids_, ids, sizeof ids_);
    }
    /// The context of the batch `in` whose quads are all of one primitive.
    PixelContext(const T<Lanes<N>>& in, bool front_face, std::uint32_t primitive_id)
        : in_(in), front_face_(LaneMask<N>::from_bits(front_face ? ~0u : 0u)),
          ids_(typename LaneMask<N>::Vector{} + std::int32_t(primitive_id)) {}

    LaneMask<N> is_front_face() const { return front_face_; }  ///< SV_IsFrontFace, lane by lane
    /// SV_PrimitiveID lane by lane (as int32: below 2^31 in any draw this renderer takes).
    typename LaneMask<N>::Vector primitive_id() const { return ids_; }

    /// ddx_fine of an input member in every lane: its quad row's right lane minus its left lane.
    template <class M>
    M ddx(M T<Lanes<N>>::*member) const {
        return across<1>(in_.*member);
    }
    /// ddy_fine of an input member in every lane: its quad column's bottom lane minus its top lane.
    template <class M>
    M ddy(M T<Lanes<N>>::*member) const {
        return across<2>(in_.*member);
    }

private:
    template <int Bit>
    static Lanes<N> across(const Lanes<N>& v) {
        return detail::quad_difference<Bit>(v);
    }
    template <int Bit, int K>
    static LaneVec<K, Lanes<N>> across(const LaneVec<K, Lanes<N>>& v) {
        LaneVec<K, Lanes<N>> r;
        for (int k = 0; k < K; ++k) r[k] = detail::quad_difference<Bit>(v[k]);
        return r;
    }

    const T<Lanes<N>>& in_;
    LaneMask<N> front_face_;
    typename LaneMask<N>::Vector ids_;
};


/// The N lanes' results of a pixel stage that may discard: the values, and the lanes kept.
template <class T, int N>
struct LaneDiscard {
    T value;           ///< every lane's result, kept or not (finite or not: it is not read)
    LaneMask<N> kept;  ///< the lanes not discarded
};

namespace detail {
template <class T, class F>
struct discardable {
    using type = std::optional<T>;
};
template <class T, int N>
struct discardable<T, Lanes<N>> {
    using type = LaneDiscard<T, N>;
};
}  // namespace detail

/// The result over lane type F of a pixel stage that may discard: std::optional<T> for one lane
/// (std::nullopt discards), LaneDiscard<T, N> for N lanes.
template <class T, class F>
using Discardable = typename detail::discardable<T, F>::type;

/// HLSL's clip(x) followed by returning `value`: discarded where x < 0 (NaN is not < 0 and keeps
/// the pixel), on one lane or N.
///@{
template <class T>
std::optional<T> clip(float x, const T& value) {
    if (hlsl::clip_discards(x)) return std::nullopt;
    return value;
}
template <class T, int N>
LaneDiscard<T, N> clip(Lanes<N> x, const T& value) {
    return {value, !(x < 0.0f)};
}
///@}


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

}  // namespace tessera::pipeline
