// The optional programmable stages between the vertex stage and the rasterizer: hull and patch
// constants, domain, and geometry with its output streams. A shader opts into them by defining
// the methods and constants below; draw() detects them with these concepts.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <typeinfo>
#include <string_view>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/tessellator.hpp"

namespace tessera::pipeline {

/// InputPatch<T, N> / OutputPatch<T, N>: a patch's control points, indexable like HLSL's.
template <class T, int N>
struct Patch {
    static_assert(N >= 1 && N <= 32, "D3D11 patches have 1 to 32 control points");
    std::array<T, std::size_t(N)> points;
    const T& operator[](std::size_t i) const { return points[i]; }
    T& operator[](std::size_t i) { return points[i]; }
    static constexpr int size() { return N; }
};
template <class T, int N>
using InputPatch = Patch<T, N>;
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

template <Domain D>
using DomainLocation = std::conditional_t<D == Domain::Tri, glm::vec3, glm::vec2>;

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

template <class S, class VOut>
struct TessellationTypes {
    using Input = InputPatch<VOut, S::input_control_points>;
    using HullOut = std::decay_t<decltype(std::declval<const S&>().hull(std::declval<const Input&>(), 0))>;
    using Output = OutputPatch<HullOut, S::output_control_points>;
    using Constants = std::decay_t<decltype(std::declval<const S&>().patch_constants(std::declval<const Input&>()))>;
    using Location = DomainLocation<S::tessellation_domain>;
    using DomainOut = std::decay_t<decltype(std::declval<const S&>().domain(
        std::declval<const Constants&>(), std::declval<const Location&>(), std::declval<const Output&>()))>;
};

// ---------------------------------------------------------------------------------------------
// Geometry. A geometry shader defines
//   static constexpr int max_vertex_count;
//   void geometry(const std::array<In, K>& primitive, XStream<Out>& stream) const;
// with K = 1 (point), 2 (line) or 3 (triangle) vertices and XStream one of TriangleStream,
// LineStream, PointStream. Strips it emits become lists.

enum class StreamTopology : std::uint8_t { Point = 1, Line = 2, Triangle = 3 };

/// The GS output stream: Append and RestartStrip as in HLSL; strips become lists in the
/// caller's buffer. Throws std::runtime_error naming the shader when more than its declared
/// maximum vertex count is appended.
template <class V, StreamTopology T>
class Stream {
public:
    using Vertex = V;
    static constexpr StreamTopology topology = T;
    static constexpr int vertices_per_primitive = int(T);
    /// List vertices that max_vertex_count appended vertices can make.
    static constexpr std::size_t capacity_for(int max_vertex_count) {
        const std::size_t n = std::size_t(max_vertex_count < 0 ? 0 : max_vertex_count);
        return T == StreamTopology::Point ? n : T == StreamTopology::Line ? 2 * (n > 1 ? n - 1 : 0) : 3 * (n > 2 ? n - 2 : 0);
    }

    /// out must hold capacity_for(max_vertex_count) vertices.
    Stream(V* out, int max_vertex_count, std::string_view shader) : out_(out), max_(max_vertex_count), shader_(shader) {}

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

template <class V>
using TriangleStream = Stream<V, StreamTopology::Triangle>;
template <class V>
using LineStream = Stream<V, StreamTopology::Line>;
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

template <class S>
concept HasGeometryStage = requires {
    { S::max_vertex_count } -> std::convertible_to<int>;
    typename detail::geometry_signature<decltype(&S::geometry)>::Stream;
};

template <class S>
using GeometryTypes = detail::geometry_signature<decltype(&S::geometry)>;

}  // namespace tessera::pipeline
