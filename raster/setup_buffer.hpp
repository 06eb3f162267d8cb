// Setup: the per-draw arena of set-up primitives, each culled by facing (triangles), expanded to
// its edges in wireframe, and given its interpolation planes. Reused across draws, so a
// steady-state frame allocates nothing.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <type_traits>
#include <utility>
#include <vector>

#include "raster/primitive_setup.hpp"
#include "raster/state.hpp"

namespace tessera::raster {

namespace detail {
/// std::allocator whose construct without a value leaves a (trivially copyable) element as it
/// is: SetupBuffer grows its planes without first zeroing what setup then writes.
template <class T>
struct UninitializedAllocator : std::allocator<T> {
    static_assert(std::is_trivially_copyable_v<T> && std::is_trivially_destructible_v<T>);
    using value_type = T;  ///< the element
    UninitializedAllocator() = default;
    /// From the allocator of another element type.
    template <class U>
    UninitializedAllocator(const UninitializedAllocator<U>&) noexcept {}
    /// Value-initialisation by resize(): nothing.
    template <class U>
    void construct(U*) noexcept {}
    /// Every other construction, as std::allocator's.
    template <class U, class... A>
    void construct(U* p, A&&... a) {
        ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
    }
};
}  // namespace detail

/// Counts of what the back end received and what it kept.
struct SetupStats {
    /// Primitives set up for rasterization, by kind.
    ///@{
    std::uint64_t triangles = 0, lines = 0, points = 0;
    ///@}
    std::uint64_t culled = 0;                            ///< by facing or zero area
};

/// Each primitive owns (2 + attributes) planes of 3 floats: value at vertex 0 and its changes
/// towards vertices 1 and 2, for z, 1/w and every attribute divided by w (not divided where the
/// primitive is affine, its w all equal). A value at a sample is plane[0] + l1 * plane[1] +
/// l2 * plane[2].
class SetupBuffer {
public:
    /// Starts a draw: attribute_count floats per vertex after the position.
    void reset(int attribute_count, const Rect& clip, const RasterizerState& state);

    /// Culls by facing, then sets up a triangle, or in wireframe its edges as lines: those of
    /// edge_mask (bit e: v[e] to v[e + 1]), so that a clipped polygon's fan shows only its outline.
    void add_triangle(const ScreenVertex (&v)[3], const float* const (&attributes)[3], std::uint32_t primitive_id,
                      unsigned edge_mask = 7);
    /// add_triangle for triangles no clip plane cuts, eight at a time: triangle t has the corners
    /// vertices[indices[3 t + k]], k = 0, 1, 2, whose attributes are at attributes +
    /// attribute_stride * indices[3 t + k], and the id primitive_id. Facing, area, edge functions
    /// and bounds in vector form; the same primitives, planes, order and counts as add_triangle
    /// one triangle at a time.
    void add_triangles(std::span<const SnappedVertex> vertices, std::span<const std::uint32_t> indices,
                       const float* attributes, std::size_t attribute_stride, std::uint32_t primitive_id);
    /// Sets up a line (from a line list or strip, or a wireframe edge).
    void add_line(const ScreenVertex (&v)[2], const float* const (&attributes)[2], std::uint32_t primitive_id);
    /// Sets up a point.
    void add_point(const ScreenVertex& v, const float* attributes, std::uint32_t primitive_id);

    int attribute_count() const { return attribute_count_; }  ///< as given to reset()
    /// The set-up primitives in submission order.
    std::span<const PrimitiveSetup> primitives() const { return primitives_; }
    /// The interpolation planes of primitive p: z, 1/w, then the attributes (see the class).
    const float* planes(const PrimitiveSetup& p) const { return planes_.data() + p.attributes; }
    const SetupStats& stats() const { return stats_; }  ///< since reset()

private:
    void push(PrimitiveSetup setup, const ScreenVertex* v, const float* const* attributes, int count,
              std::uint32_t primitive_id);
    /// The interpolation planes of s (count vertices v with their attributes) appended, with
    /// s.attributes and s.affine set.
    void add_planes(PrimitiveSetup& s, const ScreenVertex* v, const float* const* attributes, int count);

    int attribute_count_ = 0;
    Rect clip_{};
    RasterizerState state_{};
    std::vector<PrimitiveSetup, detail::UninitializedAllocator<PrimitiveSetup>> primitives_;
    std::vector<float, detail::UninitializedAllocator<float>> planes_;
    SetupStats stats_{};
};

}  // namespace tessera::raster
