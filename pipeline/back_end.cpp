#include "pipeline/back_end.hpp"

namespace tessera::pipeline {

namespace {

/// depth_only_tile's work, inlined into a kernel per instruction set.
template <raster::SmallTriangles Small>
inline std::uint64_t depth_only_kernel(const PipelineState& state, const RenderTargets& targets,
                                       std::span<const raster::BinnedPrimitive> primitives,
                                       const raster::Rect& rect) {
    const detail::TileDepth depth(state, targets);
    std::uint64_t passed = 0;
    if (!primitives.empty()) depth.prefetch(rect);
    for (std::size_t p = 0; p < primitives.size(); ++p) {
        detail::prefetch_ahead(primitives, p);
        const raster::BinnedPrimitive& binned = primitives[p];
        const raster::PrimitiveSetup& prim = *binned.setup;
        const float* planes = binned.planes;
        if (prim.kind == raster::PrimitiveKind::Triangle && depth) {
            // Rows of eight: no helpers are needed, and a row's depths are one load and store.
            const Lanes<8> z0(planes[0]), dz1(planes[1]), dz2(planes[2]);
            const auto test_row = [&](const raster::RowFragment& f) {
                Lanes<8> l1, l2;
                std::memcpy(&l1, f.l1.data(), sizeof l1);
                std::memcpy(&l2, f.l2.data(), sizeof l2);
                // eval_plane_quad's sum, in its order: the same bits.
                passed += unsigned(__builtin_popcount(depth.test_row(f.x, f.y, z0 + l1 * dz1 + l2 * dz2, f.mask)));
            };
            raster::rasterize_rows<Small>(prim, rect, test_row);
            continue;
        }
        raster::rasterize(prim, rect, [&](const raster::QuadFragment& q) {
            const unsigned mask = depth ? depth.test_quad(q.x, q.y, detail::eval_plane_quad(planes, 0, q), q.mask) : q.mask;
            passed += unsigned(__builtin_popcount(mask));
        });
    }
    return passed;
}

// A kernel per instruction set, as the lane kernels (back_end.hpp): flatten builds the
// rasterizer inlined into each for its instruction set (target_clones cannot be combined with
// flatten in Clang).
[[gnu::flatten]] std::uint64_t depth_only_portable(const PipelineState& state, const RenderTargets& targets,
                                                   std::span<const raster::BinnedPrimitive> primitives,
                                                   const raster::Rect& rect) {
    return depth_only_kernel<raster::SmallTriangles::blocks>(state, targets, primitives, rect);
}

[[gnu::target(TESSERA_LANES8_TARGET)]] [[gnu::flatten]] std::uint64_t depth_only_avx2(
    const PipelineState& state, const RenderTargets& targets, std::span<const raster::BinnedPrimitive> primitives,
    const raster::Rect& rect) {
    return depth_only_kernel<raster::SmallTriangles::pixels>(state, targets, primitives, rect);
}

[[gnu::target(TESSERA_LANES16_TARGET)]] [[gnu::flatten]]
std::uint64_t depth_only_avx512(const PipelineState& state, const RenderTargets& targets,
                                std::span<const raster::BinnedPrimitive> primitives,
                                const raster::Rect& rect) {
    return depth_only_kernel<raster::SmallTriangles::pixels>(state, targets, primitives, rect);
}

}  // namespace

std::uint64_t depth_only_tile(const PipelineState& state, const RenderTargets& targets,
                              std::span<const raster::BinnedPrimitive> primitives,
                              const raster::Rect& rect) {
#if !defined(__SANITIZE_THREAD__)
    // The baseline's popcount is a libgcc call per quad; AVX2's compares and selects are wider.
    static const bool avx512 = lane_width_native(LaneWidth::sixteen), avx2 = lane_width_native(LaneWidth::eight);
    if (avx512) return depth_only_avx512(state, targets, primitives, rect);
    if (avx2) return depth_only_avx2(state, targets, primitives, rect);
#endif
    return depth_only_portable(state, targets, primitives, rect);
}

}  // namespace tessera::pipeline
