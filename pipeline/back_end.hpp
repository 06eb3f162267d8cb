// The back end of one screen tile: coverage of each set-up primitive binned to it, in
// submission order, by 2 x 2 quads; early depth; interpolation of the pixel stage's input;
// the pixel stage; the late depth test of a stage that may discard; the output merger.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <new>
#include <span>
#include <type_traits>
#include <utility>

#include "pipeline/capture.hpp"
#include "pipeline/draw_state.hpp"
#include "pipeline/lanes.hpp"
#include "pipeline/stages.hpp"
#include "raster/comparison.hpp"
#include "raster/output_merger.hpp"
#include "raster/rasterize.hpp"
#include "raster/state.hpp"
#include "raster/surface.hpp"
#include "raster/tile_bins.hpp"

namespace tessera::pipeline {

namespace detail {

/// A tile's depth test: the draw's depth buffer (none when the test is off) and its state.
struct TileDepth {
    typedef float pair __attribute__((vector_size(8)));  ///< a quad's row of two depths

    raster::Surface* target;  ///< null: no depth test
    raster::Comparison func;  ///< passes where `depth func stored`
    bool write;               ///< stores the depths that pass
    float min_depth;          ///< the viewport's depth range, which depths are clamped to
    float max_depth;          ///< (upper end)

    TileDepth(const PipelineState& state, const RenderTargets& targets)
        : target(state.depth.enable ? targets.depth : nullptr),
          func(state.depth.func),
          write(state.depth.enable && targets.depth && state.depth.write),
          min_depth(state.viewport.min_depth),
          max_depth(state.viewport.max_depth),
          rejects_early(target && (!write || func != raster::Comparison::NotEqual)) {}

    explicit operator bool() const { return target != nullptr; }  ///< whether depth is tested

    /// Whether a pixel that fails the test now fails it at any later point of the draw, so that
    /// a stage that may discard can be spared it (passes_quad before the stage, test_quad after):
    /// the draw's writes only move the stored depths towards failing (LESS, LESS_EQUAL, GREATER,
    /// GREATER_EQUAL), keep them (EQUAL, no writes) or never reject (ALWAYS, NEVER); NOT_EQUAL
    /// with writes can turn a failed pixel into a passing one.
    bool rejects_early;

    /// Requests the tile's depth rows for writing before its first primitive (prefetch_tile).
    void prefetch(const raster::Rect& rect) const;

    /// The depth test of the covered lanes `mask` of the quad at (x, y), even (lane i at
    /// x + (i & 1), y + (i >> 1)): D3D11's `depth func stored` with the depth clamped to
    /// [min_depth, max_depth]. Returns the lanes that pass; with `write`, stores their depths
    /// (the others keep theirs). Four lanes at once, the same bits as raster::compare lane by lane.
    unsigned test_quad(int x, int y, Lanes<4> z, unsigned mask) const {
        const Lanes<4> d = clamped(z);
        const bool inside = x + 1 < target->width() && y + 1 < target->height();
        const Lanes<4> old = stored_quad(x, y, mask, inside);
        const unsigned pass = compare_bits(func, d, old) & mask;
        if (write && pass && inside) {
            // The whole quad back, the old depths where a lane did not pass: tiles are multiples
            // of 8 pixels and quads start at even pixels, so all four are this tile's, this
            // thread's.
            const Lanes<4> merged = select(LaneMask<4>::from_bits(pass), d, old);
            const pair top = __builtin_shufflevector(merged.v, merged.v, 0, 1);
            const pair bottom = __builtin_shufflevector(merged.v, merged.v, 2, 3);
            std::memcpy(target->texel_address(x, y), &top, sizeof top);
            std::memcpy(target->texel_address(x, y + 1), &bottom, sizeof bottom);
        } else if (write) {
            for (unsigned m = pass; m; m &= m - 1) {
                const int lane = __builtin_ctz(m);
                target->store_depth(x + (lane & 1), y + (lane >> 1), d[lane]);
            }
        }
        return pass;
    }

    /// test_quad's result without its writes: the early test of a stage that may discard
    /// (rejects_early), whose kept pixels take test_quad after the stage.
    unsigned passes_quad(int x, int y, Lanes<4> z, unsigned mask) const {
        const bool inside = x + 1 < target->width() && y + 1 < target->height();
        return compare_bits(func, clamped(z), stored_quad(x, y, mask, inside)) & mask;
    }

    /// test_quad for the covered pixels `mask` of eight in a row, pixel i at (x + i, y).
    unsigned test_row(int x, int y, Lanes<8> z, unsigned mask) const {
        const Lanes<8> d = clamped(z);
        Lanes<8> old;
        float* const row = reinterpret_cast<float*>(target->texel_address(x, y));
        // Tiles are multiples of 8 wide, so the row is this tile's, this thread's, whole.
        const bool whole = x + 8 <= target->width();
        if (whole) {
            std::memcpy(&old, row, sizeof old);
        } else {  // at the target's right edge: the pixels beyond it are not covered
            for (int i = 0; i < 8; ++i) old[i] = mask & (1u << i) ? row[i] : 0.0f;
        }
        const unsigned pass = compare_bits(func, d, old) & mask;
        if (write && pass) {
            if (whole) {
                const Lanes<8> merged = select(LaneMask<8>::from_bits(pass), d, old);
                std::memcpy(row, &merged, sizeof merged);
            } else {
                for (unsigned m = pass; m; m &= m - 1) row[__builtin_ctz(m)] = d[__builtin_ctz(m)];
            }
        }
        return pass;
    }

private:
    /// The stored depths of the quad at (x, y), the lanes outside `mask` 0 where the quad is
    /// not `inside` the target.
    Lanes<4> stored_quad(int x, int y, unsigned mask, bool inside) const {
        Lanes<4> old;
        if (inside) {
            // Two 8-byte loads straight into the vector: a 16-byte load of two 8-byte stores to
            // a buffer would miss store forwarding and stall.
            pair top, bottom;
            std::memcpy(&top, target->texel_address(x, y), sizeof top);
            std::memcpy(&bottom, target->texel_address(x, y + 1), sizeof bottom);
            old.v = __builtin_shufflevector(top, bottom, 0, 1, 2, 3);
        } else {  // at the target's right or bottom edge: the lanes beyond it are not covered
            for (int lane = 0; lane < 4; ++lane) {
                old[lane] = mask & (1u << lane) ? target->load_depth(x + (lane & 1), y + (lane >> 1)) : 0.0f;
            }
        }
        return old;
    }
    /// Depths clamped to the viewport's range.
    template <int N>
    Lanes<N> clamped(Lanes<N> z) const {
        return select(z < min_depth, Lanes<N>(min_depth), select(z > max_depth, Lanes<N>(max_depth), z));
    }
};

/// Requests the rows of `target` inside `rect` for writing, every row at once, before a tile's
/// first primitive: the rows of a tile are a pitch apart, which the hardware prefetcher does
/// not follow, and touched first by the depth test or a colour write each would wait on memory
/// (depth: the shadow pass about 15% faster).
inline void prefetch_tile(const raster::Surface& target, const raster::Rect& rect) {
    const raster::Rect r = raster::intersect(rect, {0, 0, target.width(), target.height()});
    if (r.empty()) return;
    const std::size_t row_bytes = std::size_t(r.right - r.left) * raster::bytes_per_texel(target.format());
    for (int y = r.top; y < r.bottom; ++y) {
        const std::byte* row = target.texel_address(r.left, y);
        for (std::size_t b = 0; b < row_bytes; b += 64) __builtin_prefetch(row + b, 1);
    }
}

inline void TileDepth::prefetch(const raster::Rect& rect) const {
    if (target) prefetch_tile(*target, rect);
}

/// How many primitives ahead of the one rasterized a tile's loop requests setups and planes
/// (prefetch_ahead).
inline constexpr std::size_t primitive_prefetch_distance = 4;

/// Requests the setup (both of its cache lines) and the start of the planes of the primitive
/// primitive_prefetch_distance after `p` in a tile's `primitives`, where there is one, before
/// its turn: the front end set them up a whole draw earlier, so a tile's loop over small
/// triangles otherwise waits on memory at each one's bounds and z plane.
inline void prefetch_ahead(std::span<const raster::BinnedPrimitive> primitives, std::size_t p) {
    if (p + primitive_prefetch_distance >= primitives.size()) return;
    const raster::BinnedPrimitive& ahead = primitives[p + primitive_prefetch_distance];
    __builtin_prefetch(ahead.setup);
    __builtin_prefetch(reinterpret_cast<const std::byte*>(ahead.setup) + 64);
    __builtin_prefetch(ahead.planes);
}

/// The four lanes of plane `plane` (a + b l1 + c l2) of `planes` at a quad's barycentrics.
inline Lanes<4> eval_plane_quad(const float* planes, int plane, const raster::QuadFragment& q) {
    Lanes<4> l1, l2;
    std::memcpy(&l1, q.l1.data(), sizeof l1);
    std::memcpy(&l2, q.l2.data(), sizeof l2);
    const float* p = planes + plane * 3;
    return Lanes<4>(p[0]) + l1 * p[1] + l2 * p[2];
}

/// Whether all N lanes are kept and the N / 4 quads lie side by side in one row of quads, left
/// to right (a full-screen pass, a large triangle's inside): each of the two rows of texels is
/// then one run of N / 2.
template <int N>
inline bool full_row_of_quads(const int* qx, const int* qy, unsigned keep) {
    if (keep != (1u << N) - 1u) return false;
    for (int q = 1; q < N / 4; ++q) {
        if (qy[q] != qy[0] || qx[q] != qx[0] + 2 * q) return false;
    }
    return true;
}

/// Lane k of N's words in row order: the top row's N / 2 texels of the N / 4 quads, left to
/// right, then the bottom row's (quad q's lanes 4q, 4q + 1 on top, 4q + 2, 4q + 3 below).
template <int N>
constexpr int row_order_lane(int k) {
    return (k % (N / 2)) / 2 * 4 + (k / (N / 2)) * 2 + k % 2;
}

/// Writes lanes `keep` of `colour` to `target` without blending (a blend state that is off and
/// writes every channel), quad q's lanes at (qx[q] + (i & 1), qy[q] + (i >> 1 & 1)): the texels
/// converted in vector form, with the bits of Surface::store. Other formats go through it.
template <int N>
inline void store_lanes(raster::Surface& target, const int* qx, const int* qy, unsigned keep,
                        const LaneVec<4, Lanes<N>>& colour) {
    using F = Lanes<N>;
    // Writes quad q's kept texels of `bytes` each from `from` (four in lane order: 4q and 4q + 1
    // side by side in one row, 4q + 2 and 4q + 3 in the next). A row's two small texels go in
    // one store; 16-byte texels one by one, each straight from its register (one load of two
    // just-made stores would stall on store forwarding).
    const auto store_quad = [&](int q, const std::byte* from, std::size_t bytes) {
        const unsigned m = (keep >> (4 * q)) & 15u;
        if (m == 0) return;
        for (int row = 0; row < 2; ++row) {
            const unsigned pair = (m >> (2 * row)) & 3u;
            if (pair == 0u) continue;  // (a bottom row past the target's is never kept)
            std::byte* at = target.texel_address(qx[q], qy[q] + row);
            const std::size_t first = std::size_t(2 * row) * bytes;
            if (pair == 3u && bytes < 16) {
                std::memcpy(at, from + first, 2 * bytes);
                continue;
            }
            if (pair & 1u) std::memcpy(at, from + first, bytes);
            if (pair & 2u) std::memcpy(at + bytes, from + first + bytes, bytes);
        }
    };
    switch (target.format()) {
    case raster::Format::R32G32B32A32_FLOAT: {
        // Plain stores, not streaming ones: the next pass reads the target, and finds it in the
        // shared cache (the back-buffer pass after the vertical blur's 14.7 MB, docs/benchmarks.md).
        const bool full_row = full_row_of_quads<N>(qx, qy, keep);
        std::byte* const top = full_row ? target.texel_address(qx[0], qy[0]) : nullptr;
        std::byte* const bottom = full_row ? target.texel_address(qx[0], qy[0] + 1) : nullptr;
        for (int g = 0; g < N; g += 4) {
            if (!((keep >> g) & 15u)) continue;
            Lanes<4>::Vector channel[4], texels[4];
            for (int c = 0; c < 4; ++c) std::memcpy(&channel[c], reinterpret_cast<const float*>(&colour[c].v) + g, 16);
            transpose4(channel, texels);  // its own inverse
            if (full_row) {  // quad g / 4's texels at 32 (g / 4) bytes into each row, no address computed
                std::memcpy(top + 8 * g, &texels[0], 32);
                std::memcpy(bottom + 8 * g, &texels[2], 32);
                continue;
            }
            store_quad(g / 4, reinterpret_cast<const std::byte*>(texels), 16);
        }
        return;
    }
    case raster::Format::R8G8B8A8_UNORM: {  // float4_to_unorm8x4: clamp (NaN to 0), * 255 + 0.5, truncate
        using Ints = typename LaneMask<N>::Vector;
        Ints word{};
        for (int c = 0; c < 4; ++c) {
            const F positive = select(colour[c] > 0.0f, colour[c], F(0.0f));
            const F clamped = select(positive < 1.0f, positive, F(1.0f));
            word |= __builtin_convertvector((clamped * 255.0f + 0.5f).v, Ints) << (8 * c);
        }
        if constexpr (N >= 8) {
            if (full_row_of_quads<N>(qx, qy, keep)) {  // each row of texels in one store
                const Ints rows = [&]<std::size_t... K>(std::index_sequence<K...>) {
                    return __builtin_shufflevector(word, word, row_order_lane<N>(int(K))...);
                }(std::make_index_sequence<N>{});
                std::memcpy(target.texel_address(qx[0], qy[0]), &rows, sizeof rows / 2);
                std::memcpy(target.texel_address(qx[0], qy[0] + 1), reinterpret_cast<const std::byte*>(&rows) + sizeof rows / 2,
                            sizeof rows / 2);
                return;
            }
        }
        std::int32_t words[N];
        std::memcpy(words, &word, sizeof words);
        for (int q = 0; q < N / 4; ++q) store_quad(q, reinterpret_cast<const std::byte*>(words + 4 * q), 4);
        return;
    }
    case raster::Format::R32_FLOAT: {  // x, a row's two texels at once (store_quad)
        float words[N];
        std::memcpy(words, &colour.x.v, sizeof words);
        for (int q = 0; q < N / 4; ++q) store_quad(q, reinterpret_cast<const std::byte*>(words + 4 * q), 4);
        return;
    }
    default:
        for (unsigned m = keep; m; m &= m - 1) {
            const int i = __builtin_ctz(m);
            target.store(qx[i >> 2] + (i & 1), qy[i >> 2] + ((i >> 1) & 1), lane(colour, i));
        }
    }
}

/// The quads waiting for one N-lane call of the pixel stage: quad q's place, coverage,
/// barycentrics and primitive (lanes 4q .. 4q + 3).
template <int N>
struct QuadBatch {
    static constexpr int quads = N / 4;  ///< quads a call
    int count = 0;                       ///< quads waiting
    unsigned mask = 0;                   ///< the covered lanes
    bool mixed = false;                  ///< of more than one primitive
    int qx[quads], qy[quads];            ///< quad q's top-left pixel
    Lanes<4> l1[quads], l2[quads];       ///< quad q's barycentrics (QuadFragment's)
    const raster::BinnedPrimitive* from[quads];  ///< quad q's primitive

    /// Appends quad q of `binned` with the covered lanes `mask` (a batch with room for it).
    void add(const raster::QuadFragment& q, const raster::BinnedPrimitive& binned, unsigned mask) noexcept {
        qx[count] = q.x;
        qy[count] = q.y;
        from[count] = &binned;
        mixed = mixed || binned.setup != from[0]->setup;
        this->mask |= mask << (4 * count);
        std::memcpy(&l1[count], q.l1.data(), sizeof l1[count]);
        std::memcpy(&l2[count], q.l2.data(), sizeof l2[count]);
        ++count;
    }

    /// Fills the free slots with copies of quad 0: finite values, whose lanes are not covered.
    void fill_up() noexcept {
        for (int q = count; q < quads; ++q) {
            qx[q] = qx[0];
            qy[q] = qy[0];
            l1[q] = l1[0];
            l2[q] = l2[0];
            from[q] = from[0];
        }
    }
};

/// The pixel stage's input for a batch of 1 .. N / 4 quads: `stride` lane values, SV_Position's
/// x, y (pixel centres), z and w, then the attributes, each quad with its own primitive's planes
/// (perspective-divided, or not for an affine primitive): what shade_tile computes for each
/// pixel, in the same order, so the same bits. The missing quads repeat the first (finite
/// values; their lanes are not covered).
template <int N>
inline void interpolate_batch(QuadBatch<N>& b, int stride, Lanes<N>* across) noexcept {
    using F = Lanes<N>;
    constexpr int quads = N / 4;
    b.fill_up();
    Lanes<4> xs[quads], ys[quads];
    for (int q = 0; q < quads; ++q) {
        const float x0 = float(b.qx[q]) + 0.5f, x1 = float(b.qx[q] + 1) + 0.5f;
        const float y0 = float(b.qy[q]) + 0.5f, y1 = float(b.qy[q] + 1) + 0.5f;
        xs[q] = Lanes<4>(Lanes<4>::Vector{x0, x1, x0, x1});
        ys[q] = Lanes<4>(Lanes<4>::Vector{y0, y0, y1, y1});
    }
    const F b1 = join_quads<N>(b.l1), b2 = join_quads<N>(b.l2);
    across[0] = join_quads<N>(xs);
    across[1] = join_quads<N>(ys);
    // Plane k at every lane, eval_plane_quad's sum in its order: a + b l1 + c l2.
    if (!b.mixed) {
        const float* const planes = b.from[0]->planes;
        const auto eval = [&](int plane) {
            const float* p = planes + 3 * plane;
            return F(p[0]) + b1 * p[1] + b2 * p[2];
        };
        across[2] = eval(0);
        if (b.from[0]->setup->affine) {
            // Its w all equal: 1 / w is the constant plane[3] (its steps are 0, the same bits as
            // evaluated), and no divide (SetupBuffer).
            across[3] = F(1.0f / planes[3]);
            for (int k = 4; k < stride; ++k) across[k] = eval(k - 2);
        } else {
            const F w = F(1.0f) / eval(1);
            across[3] = w;
            for (int k = 4; k < stride; ++k) across[k] = eval(k - 2) * w;
        }
        return;
    }
    const auto eval = [&](int plane) {  // each quad with its primitive's coefficients, then joined
        Lanes<4> value[quads];
        for (int q = 0; q < quads; ++q) {
            const float* p = b.from[q]->planes + 3 * plane;
            value[q] = Lanes<4>(p[0]) + b.l1[q] * p[1] + b.l2[q] * p[2];
        }
        return join_quads<N>(value);
    };
    across[2] = eval(0);
    // 1 / w evaluated in every lane: an affine primitive's steps are 0, so the same bits.
    const F w = F(1.0f) / eval(1);
    across[3] = w;
    unsigned affine = 0;
    for (int q = 0; q < quads; ++q) affine |= b.from[q]->setup->affine ? 15u << (4 * q) : 0u;
    const LaneMask<N> flat = LaneMask<N>::from_bits(affine);
    for (int k = 4; k < stride; ++k) {
        const F value = eval(k - 2);
        across[k] = select(flat, value, value * w);
    }
}

}  // namespace detail

/// Shades a tile's binned `primitives` inside `rect` (one tile) with the shader's pixel
/// stage (depth only without one) and writes `targets`. Returns the pixels shaded (covered
/// pixels that reached the pixel stage, or passed early depth without one). `capture`: the
/// capture policy (pipeline/capture.hpp); NoCapture's empty hooks compile away.
template <class Shader, class PixelIn, class Capture = NoCapture>
std::uint64_t shade_tile(const Shader& shader, const PipelineState& state, const RenderTargets& targets,
                         std::span<const raster::BinnedPrimitive> primitives,
                         const raster::Rect& rect, Capture capture = {}) {
    constexpr int stride = int(sizeof(PixelIn) / sizeof(float));
    constexpr int attribute_count = stride - 4;
    constexpr bool has_pixel = HasPixelStage<Shader, PixelIn>;
    using Result = typename detail::pixel_result<Shader, PixelIn>::type;
    constexpr bool may_discard = detail::is_optional<Result>::value;

    const detail::TileDepth depth(state, targets);
    // Counted locally and added once per tile: a counter in shared memory written per pixel
    // would bounce its cache line between the threads.
    std::uint64_t pixels_shaded = 0;
    for (const raster::BinnedPrimitive& binned : primitives) {
        const raster::PrimitiveSetup& prim = *binned.setup;
        const float* planes = binned.planes;
        raster::rasterize(prim, rect, [&](const raster::QuadFragment& q) {
            capture.quad(q.x, q.y, q.mask, prim.primitive_id, prim.front_face);
            const Lanes<4> z = detail::eval_plane_quad(planes, 0, q);
            std::array<float, 4> depths;
            for (int lane = 0; lane < 4; ++lane) {
                const float d = z[lane];
                depths[std::size_t(lane)] = d < depth.min_depth ? depth.min_depth : (d > depth.max_depth ? depth.max_depth : d);
            }
            const auto depth_passes = [&](int lane) {
                const int x = q.x + (lane & 1), y = q.y + (lane >> 1);
                const float stored = depth.target->load_depth(x, y);
                const bool passed = raster::compare(depth.func, depths[std::size_t(lane)], stored);
                capture.depth_test(x, y, depths[std::size_t(lane)], stored, passed);
                if (!passed) return false;
                if (depth.write) depth.target->store_depth(x, y, depths[std::size_t(lane)]);
                return true;
            };
            unsigned mask = q.mask;
            // Early depth, before any interpolation: without discard the order cannot be observed.
            if (depth && !may_discard) {
                if constexpr (std::is_same_v<Capture, NoCapture>) {
                    mask = depth.test_quad(q.x, q.y, z, mask);
                } else {  // lane by lane, so that capture sees each test (the same results)
                    for (int lane = 0; lane < 4; ++lane) {
                        if ((mask & (1u << lane)) && !depth_passes(lane)) mask &= ~(1u << lane);
                    }
                }
            } else if (may_discard && depth.rejects_early) {
                // Only the final failures before a stage that may discard (the lane path's
                // TileDepth::passes_quad); the pixels kept take the test after the stage.
                const unsigned passed = depth.passes_quad(q.x, q.y, z, mask);
                for (unsigned m = mask & ~passed; m; m &= m - 1) {  // capture sees each failure once
                    const int lane = __builtin_ctz(m);
                    const int x = q.x + (lane & 1), y = q.y + (lane >> 1);
                    capture.depth_test(x, y, depths[std::size_t(lane)], depth.target->load_depth(x, y), false);
                }
                mask = passed;
            }
            if (mask == 0) return;
            // Planes across the four lanes, then gathered into each lane's input.
            const Lanes<4> w = Lanes<4>(1.0f) / detail::eval_plane_quad(planes, 1, q);
            std::array<Lanes<4>, stride> across;
            for (int lane = 0; lane < 4; ++lane) {
                across[0][lane] = float(q.x + (lane & 1)) + 0.5f;
                across[1][lane] = float(q.y + (lane >> 1)) + 0.5f;
            }
            across[2] = z;
            across[3] = w;
            for (int k = 0; k < attribute_count; ++k) {
                const Lanes<4> value = detail::eval_plane_quad(planes, 2 + k, q);
                across[std::size_t(4 + k)] = prim.affine ? value : value * w;
            }
            std::array<std::array<float, stride>, 4> lanes;
            for (int k = 0; k < stride; ++k) {
                for (int lane = 0; lane < 4; ++lane) lanes[std::size_t(lane)][std::size_t(k)] = across[std::size_t(k)][lane];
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
                    capture.shaded(q.x + (lane & 1), q.y + (lane >> 1), shader, quad, lane, result);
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
                        capture.blend(x, y, *target, t, state.blend.target(t), detail::target_colour(out, t));
                        raster::merge_pixel(*target, x, y, state.blend.target(t), detail::target_colour(out, t),
                                            state.blend.factor);
                        capture.blended(x, y, *target);
                    }
                }
            } else {
                pixels_shaded += unsigned(__builtin_popcount(mask));
            }
        });
    }
    return pixels_shaded;
}

// ---------------------------------------------------------------------------------------------
// The pixel stage on lanes.

/// The N-lane form of a pixel-stage input P = T<float>: T<Lanes<N>> (void when P is not a
/// template of the lane type).
template <class P, int N>
using WidePixelIn = RebindLanes<P, Lanes<N>>;

/// A lane pixel stage's result on N lanes: the N lanes' colours (one target), or those with the
/// lanes kept (a stage that may discard).
template <class R, int N>
concept LaneColour = std::same_as<R, LaneVec<4, Lanes<N>>> || std::same_as<R, LaneDiscard<LaneVec<4, Lanes<N>>, N>>;

/// Whether S's pixel stage runs on N lanes for input P: P is T<float> for a struct template T,
/// and `pixel(const T<Lanes<N>>&[, const PixelContext<T<Lanes<N>>>&]) const` returns a
/// LaneColour.
template <class S, class P, int N>
concept HasLanePixelStage =
    !std::is_void_v<WidePixelIn<P, N>> && sizeof(WidePixelIn<P, N>) == sizeof(P) * std::size_t(N) &&
    (requires(const S& s, const WidePixelIn<P, N>& in, const PixelContext<WidePixelIn<P, N>>& c) {
        { s.pixel(in, c) } -> LaneColour<N>;
    } || requires(const S& s, const WidePixelIn<P, N>& in) {
        { s.pixel(in) } -> LaneColour<N>;
    });

namespace detail {

/// Shades the waiting quads of `batch` in one N-lane call of the pixel stage and writes them
/// (store_lanes to an opaque target, else merge_pixel lane by lane), then empties the batch.
/// Returns the pixels shaded: the covered lanes.
template <class Shader, class PixelIn, int N>
inline unsigned shade_batch(const Shader& shader, const PipelineState& state, const RenderTargets& targets,
                            const TileDepth& depth, QuadBatch<N>& batch) {
    using F = Lanes<N>;
    using Wide = WidePixelIn<PixelIn, N>;
    constexpr int stride = int(sizeof(PixelIn) / sizeof(float));
    constexpr int quads = N / 4;
    constexpr bool may_discard = !std::is_same_v<typename pixel_result<Shader, Wide>::type, LaneVec<4, F>>;
    const unsigned mask = batch.mask;
    Wide in;
    F* const across = std::launder(reinterpret_cast<F*>(&in));
    interpolate_batch<N>(batch, stride, across);
    unsigned front_faces = 0;
    std::uint32_t ids[quads];
    for (int q = 0; q < quads; ++q) {
        front_faces |= unsigned(batch.from[q]->setup->front_face) << q;
        ids[q] = batch.from[q]->setup->primitive_id;
    }
    const ScopedLiveLanes live(mask);  // sampling skips the lanes not covered
    const auto result = [&] {
        if constexpr (requires(const PixelContext<Wide>& c) { shader.pixel(in, c); }) {
            return shader.pixel(in, PixelContext<Wide>(in, front_faces, ids));
        } else {
            return shader.pixel(in);
        }
    }();
    unsigned keep = mask;
    const LaneVec<4, F>* colour = nullptr;
    if constexpr (may_discard) {
        colour = &result.value;
        keep &= result.kept.bits();
        // The late depth test of what is kept, quad by quad (they do not overlap).
        if (depth) {
            unsigned passed = 0;
            for (int q = 0; q < batch.count; ++q) {
                Lanes<4> z;
                std::memcpy(&z, reinterpret_cast<const float*>(&across[2]) + 4 * q, sizeof z);
                passed |= depth.test_quad(batch.qx[q], batch.qy[q], z, (keep >> (4 * q)) & 15u) << (4 * q);
            }
            keep = passed;
        }
    } else {
        colour = &result;
    }
    const raster::TargetBlend& blend = state.blend.target(0);
    raster::Surface* target = targets.color[0];  // one colour: SV_Target0
    if (target && !blend.enable && blend.write_mask == raster::WriteAll) {
        store_lanes<N>(*target, batch.qx, batch.qy, keep, *colour);
    } else if (target) {
        for (unsigned m = keep; m; m &= m - 1) {
            const int i = __builtin_ctz(m);
            raster::merge_pixel(*target, batch.qx[i >> 2] + (i & 1), batch.qy[i >> 2] + ((i >> 1) & 1), blend,
                                lane(*colour, i), state.blend.factor);
        }
    }
    batch.count = 0;
    batch.mask = 0;
    batch.mixed = false;
    return unsigned(__builtin_popcount(mask));
}

// shade_batch compiled once per kernel and called, not inlined: the rasterizer calls its quad
// callback from several loops (blocks, partial blocks, small triangles), and a pixel stage
// inlined into each would be as many copies of the shader and its samplers (a 420 KB kernel for
// the terrain, six copies), which the instruction cache then holds in turn.

/// shade_batch in the baseline instruction set.
struct ShadeBatchPortable {
    /// shade_batch, not inlined.
    template <class Shader, class PixelIn, int N>
    [[gnu::flatten]] [[gnu::noinline]] static unsigned run(const Shader& shader, const PipelineState& state,
                                                           const RenderTargets& targets, const TileDepth& depth,
                                                           QuadBatch<N>& batch) {
        return shade_batch<Shader, PixelIn, N>(shader, state, targets, depth, batch);
    }
};
/// shade_batch for AVX2.
struct ShadeBatchAvx2 {
    /// shade_batch, not inlined.
    template <class Shader, class PixelIn, int N>
    [[gnu::target(TESSERA_LANES8_TARGET)]] [[gnu::flatten]] [[gnu::noinline]] static unsigned run(
        const Shader& shader, const PipelineState& state, const RenderTargets& targets, const TileDepth& depth,
        QuadBatch<N>& batch) {
        return shade_batch<Shader, PixelIn, N>(shader, state, targets, depth, batch);
    }
};
/// shade_batch for AVX-512.
struct ShadeBatchAvx512 {
    /// shade_batch, not inlined.
    template <class Shader, class PixelIn, int N>
    [[gnu::target(TESSERA_LANES16_TARGET)]] [[gnu::flatten]] [[gnu::noinline]] static unsigned run(
        const Shader& shader, const PipelineState& state, const RenderTargets& targets, const TileDepth& depth,
        QuadBatch<N>& batch) {
        return shade_batch<Shader, PixelIn, N>(shader, state, targets, depth, batch);
    }
};

}  // namespace detail

/// shade_tile with the pixel stage on N lanes: the covered quads of the tile's primitives are
/// gathered N / 4 at a time, across primitives (a tessellated surface's triangles cover a few
/// quads each, and a call per triangle would leave most lanes idle), interpolated for all N
/// lanes at once, each quad with its own primitive's planes, shaded in one call and written
/// (detail::shade_batch, through Kernel's instruction set). A quad at the place of one already
/// waiting flushes the batch first, so no pixel is twice in a call and the writes keep
/// submission order.
/// The same bits as shade_tile: every lane computes what the one-lane path computes, in the same
/// order.
template <class Shader, class PixelIn, int N, class Kernel = detail::ShadeBatchPortable>
    requires HasLanePixelStage<Shader, PixelIn, N>
std::uint64_t shade_tile_lanes(const Shader& shader, const PipelineState& state, const RenderTargets& targets,
                               std::span<const raster::BinnedPrimitive> primitives,
                               const raster::Rect& rect) {
    using Wide = WidePixelIn<PixelIn, N>;
    constexpr int quads = N / 4;
    constexpr bool may_discard = !std::is_same_v<typename detail::pixel_result<Shader, Wide>::type, LaneVec<4, Lanes<N>>>;
    const detail::TileDepth depth(state, targets);
    std::uint64_t pixels_shaded = 0;

    if (!primitives.empty()) {
        depth.prefetch(rect);
        // Not for a tile of one primitive (a full-screen pass), which writes its rows in order
        // (a32beb1: the back buffer 2.71-2.81 -> 2.22-2.36 ms without, docs/benchmarks.md).
        if (targets.color[0] && primitives.size() > 1) detail::prefetch_tile(*targets.color[0], rect);
    }
    detail::QuadBatch<N> batch;  // the quads waiting to be shaded
    const auto flush = [&] {
        pixels_shaded += Kernel::template run<Shader, PixelIn, N>(shader, state, targets, depth, batch);
    };
    // A tile that one triangle covers whole, with no depth test (a full-screen pass): its quads
    // straight into batches, without the rasterizer's coverage tests or early depth; the same
    // quads and weights, so the same bits.
    if (primitives.size() == 1 && !depth && (rect.left % 2) == 0 && (rect.top % 2) == 0 &&
        raster::covers_rect(*primitives[0].setup, rect)) {
        const raster::BinnedPrimitive& binned = primitives[0];
        raster::rasterize_covered_rect(*binned.setup, rect, [&](const raster::QuadFragment& q) {
            if (batch.count == quads) flush();
            batch.add(q, binned, q.mask);
        });
        if (batch.count > 0) flush();
        return pixels_shaded;
    }
    for (std::size_t p = 0; p < primitives.size(); ++p) {
        detail::prefetch_ahead(primitives, p);
        const raster::BinnedPrimitive& binned = primitives[p];
        const float* planes = binned.planes;
        // Small triangles pixel by pixel where four doubles are one register (SmallTriangles).
        constexpr auto small = N >= 8 ? raster::SmallTriangles::pixels : raster::SmallTriangles::blocks;
        raster::rasterize<small>(*binned.setup, rect, [&](const raster::QuadFragment& q) {
            unsigned m = q.mask;
            // Early depth, before any interpolation (shade_tile's): the test where the stage
            // cannot discard, else its final failures (TileDepth::rejects_early).
            if (depth && !may_discard) {
                m = depth.test_quad(q.x, q.y, detail::eval_plane_quad(planes, 0, q), m);
            } else if (may_discard && depth.rejects_early) {
                m = depth.passes_quad(q.x, q.y, detail::eval_plane_quad(planes, 0, q), m);
            }
            if (m == 0) return;
            // A full batch goes when the next quad comes, and so does one with an earlier
            // primitive's quad at this quad's place (its writes first), filled up with
            // uncovered copies of its first quad.
            int& count = batch.count;
            bool overlap = false;
            // A primitive covers a quad once: only a batch holding another primitive's quads can
            // hold this one's place.
            if (count > 0 && (batch.mixed || batch.from[0]->setup != binned.setup)) {
                for (int k = 0; k < count; ++k) overlap = overlap || (batch.qx[k] == q.x && batch.qy[k] == q.y);
            }
            if (overlap) {
                batch.fill_up();
                count = quads;
            }
            if (count == quads) flush();
            batch.add(q, binned, m);
        });
    }
    if (batch.count > 0) flush();
    return pixels_shaded;
}

// The lane kernels compiled for each instruction set: GCC's vector code follows the function
// it is inlined into, and flatten inlines the whole tile but the batch's shading, compiled once
// for the same instruction set (detail::ShadeBatch*). ThreadSanitizer builds use the portable
// forms (TESSERA_AVX2_CLONES' reason).

/// shade_tile_lanes with 4 lanes, in the baseline instruction set (SSE2).
template <class Shader, class PixelIn>
[[gnu::flatten]] std::uint64_t shade_tile_lanes4(const Shader& shader, const PipelineState& state,
                                                 const RenderTargets& targets,
                                                 std::span<const raster::BinnedPrimitive> primitives,
                                                 const raster::Rect& rect) {
    return shade_tile_lanes<Shader, PixelIn, 4>(shader, state, targets, primitives, rect);
}
/// shade_tile_lanes with 8 lanes for AVX2.
template <class Shader, class PixelIn>
[[gnu::target(TESSERA_LANES8_TARGET)]] [[gnu::flatten]] std::uint64_t shade_tile_lanes8_avx2(
    const Shader& shader, const PipelineState& state, const RenderTargets& targets,
    std::span<const raster::BinnedPrimitive> primitives,
    const raster::Rect& rect) {
    return shade_tile_lanes<Shader, PixelIn, 8, detail::ShadeBatchAvx2>(shader, state, targets, primitives, rect);
}
/// shade_tile_lanes with 16 lanes for AVX-512.
template <class Shader, class PixelIn>
[[gnu::target(TESSERA_LANES16_TARGET)]] [[gnu::flatten]]
std::uint64_t shade_tile_lanes16_avx512(const Shader& shader, const PipelineState& state, const RenderTargets& targets,
                                        std::span<const raster::BinnedPrimitive> primitives,
                                        const raster::Rect& rect) {
    return shade_tile_lanes<Shader, PixelIn, 16, detail::ShadeBatchAvx512>(shader, state, targets, primitives, rect);
}

/// The tile of a draw without a pixel stage: coverage and the depth test, four lanes a quad, as
/// shade_tile does it without one (the same bits and count: the pixels that passed, or were
/// covered with depth off). Not a template: no shader is involved (back_end.cpp).
std::uint64_t depth_only_tile(const PipelineState& state, const RenderTargets& targets,
                              std::span<const raster::BinnedPrimitive> primitives,
                              const raster::Rect& rect);

/// The tile with the pixel stage on `width` lanes where the shader has a lane stage (the native
/// kernel where the CPU runs it, else the portable one, with the same bits), else one lane;
/// depth_only_tile without a pixel stage.
template <class Shader, class PixelIn>
std::uint64_t shade_tile_at(LaneWidth width, const Shader& shader, const PipelineState& state,
                            const RenderTargets& targets, std::span<const raster::BinnedPrimitive> primitives,
                            const raster::Rect& rect) {
    if constexpr (!HasPixelStage<Shader, PixelIn>) {
        return depth_only_tile(state, targets, primitives, rect);
    } else if constexpr (HasLanePixelStage<Shader, PixelIn, 4> && HasLanePixelStage<Shader, PixelIn, 8> &&
                  HasLanePixelStage<Shader, PixelIn, 16>) {
        const bool native = lane_width_native(width);
        switch (width) {
        case LaneWidth::sixteen:
#if !defined(__SANITIZE_THREAD__)
            if (native) return shade_tile_lanes16_avx512<Shader, PixelIn>(shader, state, targets, primitives, rect);
#endif
            return shade_tile_lanes<Shader, PixelIn, 16>(shader, state, targets, primitives, rect);
        case LaneWidth::eight:
#if !defined(__SANITIZE_THREAD__)
            if (native) return shade_tile_lanes8_avx2<Shader, PixelIn>(shader, state, targets, primitives, rect);
#endif
            return shade_tile_lanes<Shader, PixelIn, 8>(shader, state, targets, primitives, rect);
        case LaneWidth::four: return shade_tile_lanes4<Shader, PixelIn>(shader, state, targets, primitives, rect);
        case LaneWidth::one: break;
        }
    }
    return shade_tile<Shader, PixelIn>(shader, state, targets, primitives, rect);
}

}  // namespace tessera::pipeline
