// Coverage: which pixel centres of a clip rectangle (a tile, in the end) a set-up primitive
// covers, handed to a sink as 2 x 2 quads with the barycentric weights of every lane.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

#include "raster/fixed_point.hpp"
#include "raster/primitive_setup.hpp"

// Hot kernels are compiled for AVX2 and a portable default, chosen at load time (an ifunc).
// ThreadSanitizer instruments the ifunc resolver, which then runs before its runtime and
// crashes, so TSan builds get the portable kernel only.
#if defined(__SANITIZE_THREAD__)
#define TESSERA_AVX2_CLONES
#else
#define TESSERA_AVX2_CLONES [[gnu::target_clones("avx2", "default")]]
#endif

namespace tessera::raster {

/// Lanes of a quad: 0 (x, y), 1 (x + 1, y), 2 (x, y + 1), 3 (x + 1, y + 1). Uncovered lanes are
/// helpers: their weights are extrapolated, so that differences across the quad are derivatives.
struct QuadFragment {
    int x = 0;  ///< even
    int y = 0;  ///< even
    unsigned mask = 0;  ///< bit i set where lane i is covered
    std::array<float, 4> l1{};  ///< weight of vertex 1 at each lane's centre
    std::array<float, 4> l2{};  ///< weight of vertex 2 (vertex 0's is 1 - l1 - l2)
};

namespace detail {

/// A bound on t of a segment's parameter, as the fraction num / den (den > 0).
struct TBound {
    std::int64_t num, den;
    bool strict;
};

/// Keeps the part of [lo, hi] where k0 + t * k1 > 0 (strict) or >= 0; false when it is empty.
inline bool constrain(TBound& lo, TBound& hi, std::int64_t k0, std::int64_t k1, bool strict) {
    if (k1 == 0) return strict ? k0 > 0 : k0 >= 0;
    if (k1 > 0) {  // t > -k0 / k1
        const TBound b{-k0, k1, strict};
        const std::int64_t l = b.num * lo.den, r = lo.num * b.den;
        if (l > r) lo = b;
        else if (l == r) lo.strict = lo.strict || strict;
    } else {  // t < k0 / -k1
        const TBound b{k0, -k1, strict};
        const std::int64_t l = b.num * hi.den, r = hi.num * b.den;
        if (l < r) hi = b;
        else if (l == r) hi.strict = hi.strict || strict;
    }
    return true;
}

/// D3D11's diamond-exit rule (3.4.3): the line covers pixel (i, j) when it leaves the pixel's
/// diamond |dx| + |dy| < 1/2 around the centre, counting the diamond's lower-left and
/// lower-right edges and bottom corner as inside (y down), and for y-major lines its right
/// corner too. A line that ends inside the diamond does not leave it.
inline bool line_exits_diamond(const PrimitiveSetup& s, int i, int j) {
    const std::int64_t cx = pixel_centre(i), cy = pixel_centre(j), h = subpixel_half;
    // Rotated coordinates: the diamond is the square -h < u <= h, -h <= v < h.
    const std::int64_t u0 = (s.x0 - cx) + (s.y0 - cy), v0 = (s.x0 - cx) - (s.y0 - cy);
    const std::int64_t dx = s.x1 - s.x0, dy = s.y1 - s.y0;
    const std::int64_t du = dx + dy, dv = dx - dy;
    const std::int64_t ue = u0 + du, ve = v0 + dv;
    const bool corner_counts = !s.x_major;
    const auto inside = [&](std::int64_t u, std::int64_t v) {
        return (u > -h && u <= h && v >= -h && v < h) || (corner_counts && u == h && v == h);
    };
    if (inside(ue, ve)) return false;

    TBound lo{0, 1, false}, hi{1, 1, false};
    bool hit = constrain(lo, hi, u0 + h, du, true) && constrain(lo, hi, h - u0, -du, false) &&
               constrain(lo, hi, v0 + h, dv, false) && constrain(lo, hi, h - v0, -dv, true);
    if (hit) {
        const std::int64_t l = lo.num * hi.den, r = hi.num * lo.den;
        hit = l < r || (l == r && !lo.strict && !hi.strict);
    }
    if (!hit && corner_counts) {  // the right corner (cx + h, cy) on the segment
        const std::int64_t rx = cx + h - s.x0, ry = cy - s.y0;
        const std::int64_t along = rx * dx + ry * dy;
        hit = rx * dy - ry * dx == 0 && along >= 0 && along <= dx * dx + dy * dy;
    }
    return hit;
}

template <class Sink>
void emit_single(const PrimitiveSetup& s, int x, int y, Sink& sink) {
    QuadFragment q;
    q.x = x & ~1;
    q.y = y & ~1;
    q.mask = 1u << ((x & 1) | ((y & 1) << 1));
    if (s.kind == PrimitiveKind::Line) {
        // Weight of the end point: the lane centre projected onto the line.
        const std::int64_t dx = s.x1 - s.x0, dy = s.y1 - s.y0;
        for (int lane = 0; lane < 4; ++lane) {
            const std::int64_t px = pixel_centre(q.x + (lane & 1)) - s.x0;
            const std::int64_t py = pixel_centre(q.y + (lane >> 1)) - s.y0;
            q.l1[lane] = float(px * dx + py * dy) * s.inv_length2;
        }
    }
    sink(q);
}

/// Pixels of the 8 x 8 block at (bx, by) whose centres a triangle covers, within columns
/// [x0, x1) and rows [y0, y1) of the block (bit y * 8 + x). Defined once, in rasterize.cpp: a
/// target_clones function defined inline gets its ifunc resolver emitted, non-inline, in every
/// translation unit that includes it, which clang's objects cannot link twice.
std::uint64_t block_coverage(const PrimitiveSetup& s, int bx, int by, int x0, int x1, int y0, int y1);

inline constexpr int block_size = 8;

inline constexpr int blocks_per_run = 16;  ///< blocks of a row whose pixels are emitted together

/// The coverage of a triangle in r, by runs of up to blocks_per_run 8 x 8 blocks along each row
/// of blocks: emit(by, y0, y1, run, run_end, masks) with the block row at by, its rows [y0, y1)
/// inside r (relative to by), the run's columns [run, run_end) and block_coverage's mask of
/// each of its blocks (masks[(x - run) / 8]), for runs that cover something. Blocks are
/// rejected or accepted whole from the edge functions at their corner pixels' centres (the
/// functions are linear, so the corners bound the block), evaluated per pixel only where an
/// edge crosses them.
template <class Emit>
void triangle_block_runs(const PrimitiveSetup& s, const Rect& r, Emit&& emit) {
    const int bx0 = r.left & ~(block_size - 1), by0 = r.top & ~(block_size - 1);
    const std::int64_t step = subpixel_one;
    std::uint64_t masks[blocks_per_run];
    for (int by = by0; by < r.bottom; by += block_size) {
        const int y0 = std::max(by, r.top) - by, y1 = std::min(by + block_size, r.bottom) - by;
        for (int run = bx0; run < r.right; run += blocks_per_run * block_size) {
            const int run_end = std::min(run + blocks_per_run * block_size, r.right);
            bool any = false;
            for (int bx = run, b = 0; bx < run_end; bx += block_size, ++b) {
                // The block's part inside r, relative to the block.
                const int x0 = std::max(bx, r.left) - bx, x1 = std::min(bx + block_size, r.right) - bx;
                bool reject = false, accept = true;
                for (int i = 0; i < 3 && !reject; ++i) {
                    const std::int64_t e00 = s.a[i] * pixel_centre(bx + x0) + s.b[i] * pixel_centre(by + y0) + s.c[i];
                    const std::int64_t dx = s.a[i] * step * (x1 - 1 - x0), dy = s.b[i] * step * (y1 - 1 - y0);
                    const std::int64_t lo = e00 + std::min<std::int64_t>(dx, 0) + std::min<std::int64_t>(dy, 0);
                    const std::int64_t hi = e00 + std::max<std::int64_t>(dx, 0) + std::max<std::int64_t>(dy, 0);
                    reject = hi <= s.threshold[i];
                    accept = accept && lo > s.threshold[i];
                }
                std::uint64_t mask = 0;
                if (reject) {
                } else if (accept) {
                    const std::uint64_t row = ((1u << x1) - 1u) & ~((1u << x0) - 1u);
                    for (int y = y0; y < y1; ++y) mask |= row << (8 * y);
                } else {
                    mask = block_coverage(s, bx, by, x0, x1, y0, y1);
                }
                masks[b] = mask;
                any = any || mask != 0;
            }
            if (any) emit(by, y0, y1, run, run_end, masks);
        }
    }
}

// Weights at pixel centres come from the exact edge functions, stepped in doubles, which hold
// them exactly (below 2^53: fixed_point.hpp), so that lanes convert to float together; float(e)
// of the exact integer is the one rounding either way, whichever path stepped to it. The lanes
// are computed in vector registers and stored whole: a sink's vector load of lane-by-lane
// stores would miss store-to-load forwarding, a stall per fragment.
typedef double weights_d4 __attribute__((vector_size(32)));
typedef float weights_f4 __attribute__((vector_size(16)));
typedef float weights_f8 __attribute__((vector_size(32)));
typedef double weights_d8 __attribute__((vector_size(64)));

/// Triangles whose part of the clip rectangle is at most this many pixels wide and high are
/// rasterized pixel by pixel over that part (small_triangle_quads, small_triangle_rows) instead
/// of by 8 x 8 blocks, whose rejection and acceptance tests cost more than they save on a
/// triangle of a few blocks' corners (the shadow pass's are about 17 pixels, the terrain's about
/// 24). Measured on the shadow pass: 8 pixels 48 ms, 16 44-45, 32 45, blocks alone 51.
inline constexpr int small_triangle_pixels = 16;

/// Whether r (a triangle's part of the clip rectangle) is small (small_triangle_pixels).
inline bool small_triangle(const Rect& r) {
    return r.right - r.left <= small_triangle_pixels && r.bottom - r.top <= small_triangle_pixels;
}

}  // namespace detail

/// How rasterize and rasterize_rows take a small triangle (detail::small_triangle_pixels): by
/// 8 x 8 blocks like any other, or pixel by pixel, which is faster where four doubles fill a
/// register (AVX2 and AVX-512 kernels: the frame about 1.5 ms faster on two threads, the shadow
/// pass 51 -> 45 ms on one) and slower in the baseline instruction set, which splits them
/// (BM_SmallTriangles 27.7 -> 34.9 ms). Either way the same fragments and bits.
enum class SmallTriangles { blocks, pixels };

namespace detail {

/// The edge functions' thresholds made half-integers: for an integer E, E > threshold exactly
/// where E - cut > 0, which is never 0 and at least 1/2 away from it (exact in doubles: |E| <
/// 2^51), so that its conversion to float keeps its sign; the least of the three is positive
/// where a sample is covered. Converted before the minimum, which then runs on floats, half as
/// wide (the baseline instruction set splits a vector of four doubles).
struct EdgeCuts {
    double cut[3];  ///< threshold + 1/2, per edge
    explicit EdgeCuts(const PrimitiveSetup& s) {
        for (int i = 0; i < 3; ++i) cut[i] = double(s.threshold[i]) + 0.5;
    }
    /// The least of e_i - cut_i, as floats: negative where not covered.
    template <class F, class D>
    F least(const D& e0, const D& e1, const D& e2) const {
        const F d0 = __builtin_convertvector(e0 - cut[0], F), d1 = __builtin_convertvector(e1 - cut[1], F),
                d2 = __builtin_convertvector(e2 - cut[2], F);
        const F d01 = d0 < d1 ? d0 : d1;
        return d01 < d2 ? d01 : d2;
    }
};

/// Bit i set where lane i of `v` is negative (movmskps).
inline unsigned negative_lanes(weights_f4 v) {
#if defined(__SSE__)
    return unsigned(__builtin_ia32_movmskps(v));
#else
    unsigned bits = 0;
    for (int i = 0; i < 4; ++i) bits |= unsigned(v[i] < 0.0f) << i;
    return bits;
#endif
}

/// A quad's or a row's weights from the exact edge values of vertices 1 and 2 at its pixels (F:
/// their float vector type).
template <class F, class D, class Fragment>
void set_weights(Fragment& f, const D& e1, const D& e2, float inv_area2) {
    const F l1 = __builtin_convertvector(e1, F) * inv_area2;
    const F l2 = __builtin_convertvector(e2, F) * inv_area2;
    std::memcpy(f.l1.data(), &l1, sizeof l1);
    std::memcpy(f.l2.data(), &l2, sizeof l2);
}

/// rasterize_triangle for a small triangle (small_triangle(r)): the same quads with the same
/// weights (the exact edge functions stepped in doubles, as there), in the same order (rows of
/// quads top to bottom, each left to right), each quad's lanes covered where inside the
/// triangle and inside r.
template <class Sink>
void small_triangle_quads(const PrimitiveSetup& s, const Rect& r, Sink& sink) {
    const std::int64_t step = subpixel_one;
    const EdgeCuts cuts(s);
    const auto quad_lanes = [&](int i) {  // edge i's change from lane 0 to each lane
        return weights_d4{0.0, double(step * s.a[i]), double(step * s.b[i]), double(step * (s.a[i] + s.b[i]))};
    };
    const weights_d4 lanes0 = quad_lanes(0), lanes1 = quad_lanes(1), lanes2 = quad_lanes(2);
    const double across0 = double(2 * step * s.a[0]), across1 = double(2 * step * s.a[1]),
                 across2 = double(2 * step * s.a[2]);
    const int qx0 = r.left & ~1;
    for (int qy = r.top & ~1; qy < r.bottom; qy += 2) {
        const std::int64_t px = pixel_centre(qx0), py = pixel_centre(qy);
        double e0 = double(s.a[0] * px + s.b[0] * py + s.c[0]);
        double e1 = double(s.a[1] * px + s.b[1] * py + s.c[1]);
        double e2 = double(s.a[2] * px + s.b[2] * py + s.c[2]);
        unsigned rows = 15u;                   // lanes 0, 1 in row qy; 2, 3 in row qy + 1
        if (qy < r.top) rows &= ~3u;
        if (qy + 1 >= r.bottom) rows &= ~12u;
        for (int qx = qx0; qx < r.right; qx += 2, e0 += across0, e1 += across1, e2 += across2) {
            unsigned keep = rows;              // lanes 0, 2 in column qx; 1, 3 in column qx + 1
            if (qx < r.left) keep &= ~5u;
            if (qx + 1 >= r.right) keep &= ~10u;
            const weights_d4 w1 = lanes1 + e1, w2 = lanes2 + e2;
            const unsigned mask = ~negative_lanes(cuts.least<weights_f4>(lanes0 + e0, w1, w2)) & keep;
            if (mask == 0) continue;
            QuadFragment q;
            q.x = qx;
            q.y = qy;
            q.mask = mask;
            set_weights<weights_f4>(q, w1, w2, s.inv_area2);
            sink(q);
        }
    }
}

/// The steps of a triangle's edge functions 1 and 2 (those of the weights) over a row of quads,
/// exact in doubles: from a quad's lane 0 to each of its lanes, and to the next quad's.
struct QuadWeightSteps {
    weights_d4 lane1, lane2;  ///< lane 0 to lanes 0 .. 3
    double across1, across2;  ///< one quad to the next, two pixels on
    explicit QuadWeightSteps(const PrimitiveSetup& s) {
        const std::int64_t step = subpixel_one;
        lane1 = weights_d4{0.0, double(step * s.a[1]), double(step * s.b[1]), double(step * (s.a[1] + s.b[1]))};
        lane2 = weights_d4{0.0, double(step * s.a[2]), double(step * s.b[2]), double(step * (s.a[2] + s.b[2]))};
        across1 = double(2 * step * s.a[1]);
        across2 = double(2 * step * s.a[2]);
    }
};

template <SmallTriangles Small, class Sink>
void rasterize_triangle(const PrimitiveSetup& s, const Rect& r, Sink& sink) {
    // A run's quads go out a row of quads at a time across the run: a large triangle reads and
    // writes its targets' rows in long sequential stretches, which the hardware prefetcher
    // follows (an 8 x 8 block touches eight rows a pitch apart for two cache lines each).
    if (Small == SmallTriangles::pixels && small_triangle(r)) return small_triangle_quads(s, r, sink);
    const QuadWeightSteps steps(s);
    triangle_block_runs(s, r, [&](int by, int y0, int y1, int run, int run_end, const std::uint64_t* masks) {
        const int qx0 = std::max(run, r.left) & ~1;
        for (int qy = y0 & ~1; qy < y1; qy += 2) {
            const std::int64_t py = pixel_centre(by + qy);
            double e1 = double(s.a[1] * pixel_centre(qx0) + s.b[1] * py + s.c[1]);
            double e2 = double(s.a[2] * pixel_centre(qx0) + s.b[2] * py + s.c[2]);
            for (int x = qx0; x < run_end; x += 2, e1 += steps.across1, e2 += steps.across2) {
                const std::uint64_t mask = masks[(x - run) / block_size];
                const int qx = x & (block_size - 1);
                const unsigned qmask = unsigned((mask >> (qy * 8 + qx)) & 3u) |
                                       unsigned((mask >> ((qy + 1) * 8 + qx)) & 3u) << 2;
                if (qmask == 0) continue;
                QuadFragment q;
                q.x = x;
                q.y = by + qy;
                q.mask = qmask;
                set_weights<weights_f4>(q, steps.lane1 + e1, steps.lane2 + e2, s.inv_area2);
                sink(q);
            }
        }
    });
}

}  // namespace detail

/// Eight pixels of a row that a triangle covers: pixel i at (x + i, y), with no helpers (what
/// needs no derivatives, a depth-only draw). The weights are those of the same pixels' quad
/// lanes, bit for bit.
struct RowFragment {
    int x = 0;  ///< a multiple of 8
    int y = 0;  ///< the row
    unsigned mask = 0;  ///< bit i set where pixel i is covered
    std::array<float, 8> l1{};  ///< weight of vertex 1 at each pixel's centre
    std::array<float, 8> l2{};  ///< weight of vertex 2
};

namespace detail {

/// rasterize_rows for a small triangle (small_triangle(r)): the same row fragments with the same
/// weights, in rows within each column of eight (the order does not matter to a depth-only
/// draw: a triangle covers a pixel once).
template <class Sink>
void small_triangle_rows(const PrimitiveSetup& s, const Rect& r, Sink& sink) {
    const std::int64_t step = subpixel_one;
    const EdgeCuts cuts(s);
    const weights_d8 lane = {0, 1, 2, 3, 4, 5, 6, 7};
    const weights_d8 along0 = lane * double(step * s.a[0]), along1 = lane * double(step * s.a[1]),
                     along2 = lane * double(step * s.a[2]);
    const double down0 = double(step * s.b[0]), down1 = double(step * s.b[1]), down2 = double(step * s.b[2]);
    for (int x = r.left & ~(block_size - 1); x < r.right; x += block_size) {
        // The columns of r in this group of eight.
        const unsigned columns = ((1u << std::min(8, r.right - x)) - 1u) & ~((1u << std::max(0, r.left - x)) - 1u);
        const std::int64_t px = pixel_centre(x), py = pixel_centre(r.top);
        double e0 = double(s.a[0] * px + s.b[0] * py + s.c[0]);
        double e1 = double(s.a[1] * px + s.b[1] * py + s.c[1]);
        double e2 = double(s.a[2] * px + s.b[2] * py + s.c[2]);
        for (int y = r.top; y < r.bottom; ++y, e0 += down0, e1 += down1, e2 += down2) {
            const weights_d8 w1 = along1 + e1, w2 = along2 + e2;
            const weights_f8 least = cuts.least<weights_f8>(along0 + e0, w1, w2);
            const unsigned negative = negative_lanes(__builtin_shufflevector(least, least, 0, 1, 2, 3)) |
                                      negative_lanes(__builtin_shufflevector(least, least, 4, 5, 6, 7)) << 4;
            const unsigned mask = ~negative & columns;
            if (mask == 0) continue;
            RowFragment f;
            f.x = x;
            f.y = y;
            f.mask = mask;
            set_weights<weights_f8>(f, w1, w2, s.inv_area2);
            sink(f);
        }
    }
}

}  // namespace detail

/// Calls sink(const RowFragment&) for every row of an 8 x 8 block of clip that the triangle s
/// covers (s.kind == PrimitiveKind::Triangle): in the order of rasterize's blocks, or for a
/// small triangle in rows within each column of eight.
template <SmallTriangles Small = SmallTriangles::blocks, class Sink>
void rasterize_rows(const PrimitiveSetup& s, const Rect& clip, Sink&& sink) {
    const Rect r = intersect(s.bounds, clip);
    if (r.empty()) return;
    if (Small == SmallTriangles::pixels && detail::small_triangle(r)) return detail::small_triangle_rows(s, r, sink);
    using d8 = detail::weights_d8;
    using f8 = detail::weights_f8;
    const std::int64_t step = subpixel_one;
    const d8 along1 = d8{0, 1, 2, 3, 4, 5, 6, 7} * double(step * s.a[1]);
    const d8 along2 = d8{0, 1, 2, 3, 4, 5, 6, 7} * double(step * s.a[2]);
    // Stepped from block to block and row to row in doubles, which hold the exact values
    // (detail's note on weights): the sums rasterize_triangle steps to, without a multiply.
    const double block1 = double(detail::block_size * step * s.a[1]), row1 = double(step * s.b[1]);
    const double block2 = double(detail::block_size * step * s.a[2]), row2 = double(step * s.b[2]);
    detail::triangle_block_runs(s, r, [&](int by, int y0, int y1, int run, int run_end, const std::uint64_t* masks) {
        const std::int64_t py0 = pixel_centre(by + y0);
        double start1 = double(s.a[1] * pixel_centre(run) + s.b[1] * py0 + s.c[1]);
        double start2 = double(s.a[2] * pixel_centre(run) + s.b[2] * py0 + s.c[2]);
        for (int y = y0; y < y1; ++y, start1 += row1, start2 += row2) {
            double e1 = start1, e2 = start2;
            for (int bx = run; bx < run_end; bx += detail::block_size, e1 += block1, e2 += block2) {
                const unsigned mask = unsigned(masks[(bx - run) / detail::block_size] >> (8 * y)) & 0xffu;
                if (mask == 0) continue;
                RowFragment f;
                f.x = bx;
                f.y = by + y;
                f.mask = mask;
                detail::set_weights<f8>(f, along1 + e1, along2 + e2, s.inv_area2);
                sink(f);
            }
        }
    });
}

namespace detail {

template <class Sink>
void rasterize_line(const PrimitiveSetup& s, const Rect& r, Sink& sink) {
    const std::int64_t dx = s.x1 - s.x0, dy = s.y1 - s.y0;
    if (s.x_major) {
        for (int i = r.left; i < r.right; ++i) {
            const std::int64_t yc = s.y0 + (pixel_centre(i) - s.x0) * dy / dx;
            const int j0 = int(floor_div(yc, subpixel_one));
            for (int j = std::max(j0 - 2, r.top); j <= std::min(j0 + 2, r.bottom - 1); ++j) {
                if (line_exits_diamond(s, i, j)) emit_single(s, i, j, sink);
            }
        }
    } else {
        for (int j = r.top; j < r.bottom; ++j) {
            const std::int64_t xc = s.x0 + (pixel_centre(j) - s.y0) * dx / dy;
            const int i0 = int(floor_div(xc, subpixel_one));
            for (int i = std::max(i0 - 2, r.left); i <= std::min(i0 + 2, r.right - 1); ++i) {
                if (line_exits_diamond(s, i, j)) emit_single(s, i, j, sink);
            }
        }
    }
}

}  // namespace detail

/// Whether triangle s (s.kind == PrimitiveKind::Triangle) covers every pixel centre of r (not
/// empty): each edge function, linear, passes its test at r's four corner pixels, and so at
/// every pixel between them.
inline bool covers_rect(const PrimitiveSetup& s, const Rect& r) {
    if (s.kind != PrimitiveKind::Triangle || r.empty()) return false;
    const Rect inside = intersect(s.bounds, r);
    if (inside.left != r.left || inside.top != r.top || inside.right != r.right || inside.bottom != r.bottom) return false;
    const std::int64_t xs[2] = {pixel_centre(r.left), pixel_centre(r.right - 1)};
    const std::int64_t ys[2] = {pixel_centre(r.top), pixel_centre(r.bottom - 1)};
    for (int e = 0; e < 3; ++e) {
        for (const std::int64_t x : xs) {
            for (const std::int64_t y : ys) {
                if (!(s.a[std::size_t(e)] * x + s.b[std::size_t(e)] * y + s.c[std::size_t(e)] > s.threshold[std::size_t(e)])) {
                    return false;
                }
            }
        }
    }
    return true;
}

/// rasterize for a triangle that covers all of r (covers_rect; r.left and r.top even, as a
/// tile's): every quad of r with the weights rasterize gives it, bit for bit (the exact edge
/// values stepped in doubles, as there), rows of quads top to bottom, each left to right,
/// without a coverage test. A full-screen pass's tiles take it.
template <class Sink>
void rasterize_covered_rect(const PrimitiveSetup& s, const Rect& r, Sink&& sink) {
    const detail::QuadWeightSteps steps(s);
    for (int qy = r.top; qy < r.bottom; qy += 2) {
        const std::int64_t py = pixel_centre(qy);
        double e1 = double(s.a[1] * pixel_centre(r.left) + s.b[1] * py + s.c[1]);
        double e2 = double(s.a[2] * pixel_centre(r.left) + s.b[2] * py + s.c[2]);
        const unsigned rows = qy + 1 < r.bottom ? 15u : 3u;  // lanes 2, 3 are in row qy + 1
        for (int qx = r.left; qx < r.right; qx += 2, e1 += steps.across1, e2 += steps.across2) {
            QuadFragment q;
            q.x = qx;
            q.y = qy;
            q.mask = qx + 1 < r.right ? rows : rows & 5u;  // lanes 1, 3 are in column qx + 1
            detail::set_weights<detail::weights_f4>(q, steps.lane1 + e1, steps.lane2 + e2, s.inv_area2);
            sink(q);
        }
    }
}

/// Calls sink(const QuadFragment&) for every quad of clip that the primitive covers: triangles
/// in rows of 8 x 8 blocks, each row's quads a row of quads at a time across runs of up to 16
/// blocks; lines along their major axis.
/// A quad straddling two 8 x 8 blocks cannot occur: blocks and quads are aligned.
template <SmallTriangles Small = SmallTriangles::blocks, class Sink>
void rasterize(const PrimitiveSetup& s, const Rect& clip, Sink&& sink) {
    const Rect r = intersect(s.bounds, clip);
    if (r.empty()) return;
    switch (s.kind) {
    case PrimitiveKind::Triangle: detail::rasterize_triangle<Small>(s, r, sink); break;
    case PrimitiveKind::Line: detail::rasterize_line(s, r, sink); break;
    case PrimitiveKind::Point: detail::emit_single(s, r.left, r.top, sink); break;
    }
}

}  // namespace tessera::raster
