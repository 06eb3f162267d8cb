// The fixed-function D3D11 tessellator as a pure function: factors in, domain points and
// primitives out.
//
// It reproduces Microsoft's reference tessellator (CHWTessellator, the hardware part of the
// D3D11 reference, MIT licensed) bit for bit: 16.16 fixed point, the same clamping and
// rounding of factors, the same point placement, stitching and output order. What the
// reference leaves to the HLSL compiler (deriving inside factors from edge factors with
// ProcessQuadTessFactorsAvg and friends, rounding pow2 factors to powers of two) is the hull
// shader's business and is not done here: the factors given are the final SV_TessFactor /
// SV_InsideTessFactor values the hull shader wrote.
//
// Conventions (those of D3D11 and of the reference):
// - Quad: outer[0] the u = 0 edge, [1] v = 0, [2] u = 1, [3] v = 1; inner[0] along u,
//   inner[1] along v. Points are (u, v, 0).
// - Tri: outer[0] the u = 0 edge, [1] v = 0, [2] w = 0; inner[0]. Points are (u, v, w) with
//   w = 1 - u - v (exact: u and v are multiples of 2^-16).
// - Isoline: outer[0] the line density (how many lines, always integer-partitioned, clamped
//   to [1, 64]), outer[1] the line detail (segments per line, partitioned as asked); no inner
//   factors. Points are (u, v, 0), u along a line, v selects the line (v = 1 is not drawn).
// - Winding: a triangle that the reference calls clockwise, (a, b, c), has a POSITIVE 2D
//   cross product (b - a) x (c - a) = (b.u - a.u)(c.v - a.v) - (b.v - a.v)(c.u - a.u) in
//   domain coordinates: it is clockwise when the domain is drawn with u to the right and v
//   pointing down. TriangleCW emits such triangles, TriangleCCW the same ones as (a, c, b).
// - Culling: a patch with any outer factor <= 0 or NaN produces no points and no primitives
//   (culled = true). Inside factors never cull; NaN inside factors clamp to the minimum.
//   +infinity clamps to the maximum. Ranges: integer and pow2 [1, 64], fractional_odd
//   [1, 63], fractional_even [2, 64].
// - Pow2 partitioning behaves exactly like integer partitioning in the tessellator (the
//   D3D11 hardware does not distinguish them).
// - Valid topologies: point or triangle_cw / triangle_ccw for quad and tri domains; point or
//   line for the isoline domain (D3D11 allows no other combination). Anything else, and a
//   wrong number of factors, throws std::invalid_argument before any work.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>

namespace tessera::pipeline {

/// HLSL [domain]: the patch's parameter space (conventions above).
enum class Domain { Quad, Tri, Isoline };
/// HLSL [partitioning]: how a factor becomes segments along an edge.
enum class Partitioning { Integer, Pow2, FractionalOdd, FractionalEven };
/// HLSL [outputtopology]: what the tessellator's indices form.
enum class OutputTopology { Point, Line, TriangleCW, TriangleCCW };

/// What the tessellator produces for one patch.
struct TessellatorOutput {
    /// SV_DomainLocation of each point: (u, v, 0) for quad and isoline, (u, v, w) for tri.
    std::vector<glm::vec3> points;
    /// Indices into `points`: 3 per triangle, 2 per line, 1 per point.
    std::vector<std::uint32_t> indices;
    /// True when an outer factor was <= 0 or NaN: points and indices are then empty.
    bool culled = false;
};

/// Number of outer (edge) factors a domain takes: quad 4, tri 3, isoline 2.
constexpr std::size_t outer_factor_count(Domain domain) {
    return domain == Domain::Quad ? 4 : domain == Domain::Tri ? 3 : 2;
}
/// Number of inside factors a domain takes: quad 2, tri 1, isoline 0.
constexpr std::size_t inner_factor_count(Domain domain) {
    return domain == Domain::Quad ? 2 : domain == Domain::Tri ? 1 : 0;
}
/// Indices per primitive of a topology: point 1, line 2, triangles 3.
constexpr std::size_t indices_per_primitive(OutputTopology topology) {
    return topology == OutputTopology::Point ? 1 : topology == OutputTopology::Line ? 2 : 3;
}
/// Whether D3D11 allows this output topology with this domain.
constexpr bool topology_valid_for_domain(Domain domain, OutputTopology topology) {
    if (topology == OutputTopology::Point) return true;
    if (domain == Domain::Isoline) return topology == OutputTopology::Line;
    return topology != OutputTopology::Line;
}

/// Tessellates one patch into `out`, reusing its capacity (a steady state allocates nothing).
/// Throws std::invalid_argument, before touching `out`, when outer.size() or inner.size() is
/// not the domain's count or the topology is not valid for the domain.
void tessellate(Domain domain, Partitioning partitioning, OutputTopology topology,
                std::span<const float> outer, std::span<const float> inner,
                TessellatorOutput& out);

/// Convenience form that returns a fresh output.
TessellatorOutput tessellate(Domain domain, Partitioning partitioning, OutputTopology topology,
                             std::span<const float> outer, std::span<const float> inner);

/// tessellate() with the patterns it made remembered, for draws whose patches share factors (a
/// hull stage that picks from a few factors, or integer partitioning, which rounds them up to
/// whole numbers: the terrain's patches make at most 32 patterns between them). A pattern is
/// keyed by what decides it: the domain, the partitioning, the topology and the factors as the
/// tessellator clamps and rounds them. Several threads may call tessellate() at once; a pattern
/// once stored is never changed until clear().
class TessellationCache {
public:
    /// Keeps at most `capacity` patterns (0 keeps none: every call tessellates).
    explicit TessellationCache(std::size_t capacity = 256);

    /// tessellate()'s output for these arguments, the same points, indices and culled flag bit
    /// for bit: a stored pattern, or one made now (stored while there is room, else left in
    /// `scratch`, whose capacity is reused). Throws as tessellate() does.
    const TessellatorOutput& tessellate(Domain domain, Partitioning partitioning, OutputTopology topology,
                                        std::span<const float> outer, std::span<const float> inner,
                                        TessellatorOutput& scratch);

    std::size_t size() const;                             ///< patterns stored
    std::size_t capacity() const { return capacity_; }  ///< patterns it can store
    /// Forgets every pattern, keeping their memory for the next ones. Not while another thread
    /// is in tessellate().
    void clear();

    /// What decides a pattern (public for the implementation's helpers).
    struct Key {
        std::uint8_t domain = 0;                 ///< the Domain's value
        std::uint8_t partitioning = 0;           ///< the Partitioning's value
        std::uint8_t topology = 0;               ///< the OutputTopology's value
        std::uint8_t culled = 0;                 ///< 1 where an outer factor culls (the factors are then 0)
        std::array<std::uint32_t, 6> factors{};  ///< the rounded factors' bits, outer then inner
        bool operator==(const Key&) const = default;  ///< the same pattern
    };

private:
    struct Entry {
        Key key;
        TessellatorOutput output;
    };
    const TessellatorOutput* find(const Key& key, std::size_t hash) const;

    std::size_t capacity_;
    std::unique_ptr<Entry[]> entries_;  ///< the first used_ are stored, each written before it is published
    std::size_t slot_mask_;             ///< slots_ has slot_mask_ + 1 entries, a power of two
    std::unique_ptr<std::atomic<std::int32_t>[]> slots_;  ///< open addressing: an entry's index, or -1
    mutable std::mutex mutex_;                           ///< held while storing
    std::size_t used_ = 0;
};

/// HLSL spellings: "quad" "tri" "isoline"; "integer" "pow2" "fractional_odd"
/// "fractional_even"; "point" "line" "triangle_cw" "triangle_ccw".
///@{
std::string_view to_string(Domain domain);
std::string_view to_string(Partitioning partitioning);
std::string_view to_string(OutputTopology topology);
///@}
/// Parses the HLSL spellings above (exact, lower case); nullopt for anything else.
///@{
std::optional<Domain> parse_domain(std::string_view text);
std::optional<Partitioning> parse_partitioning(std::string_view text);
std::optional<OutputTopology> parse_output_topology(std::string_view text);
///@}

}  // namespace tessera::pipeline
