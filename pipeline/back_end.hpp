// The back end of one screen tile: coverage of each set-up primitive binned to it, in
// submission order, by 2 x 2 quads; early depth; interpolation of the pixel stage's input;
// the pixel stage; the late depth test of a stage that may discard; the output merger.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <type_traits>

#include "pipeline/capture.hpp"
#include "pipeline/draw_state.hpp"
#include "pipeline/lanes.hpp"
#include "pipeline/stages.hpp"
#include "raster/comparison.hpp"
#include "raster/output_merger.hpp"
#include "raster/rasterize.hpp"
#include "raster/setup_buffer.hpp"
#include "raster/state.hpp"
#include "raster/surface.hpp"

namespace tessera::pipeline {

/// Shades the primitives `indices` of `setup` inside `rect` (one tile) with the shader's pixel
/// stage (depth only without one) and writes `targets`. Returns the pixels shaded (covered
/// pixels that reached the pixel stage, or passed early depth without one). `capture`: the
/// capture policy (pipeline/capture.hpp); NoCapture's empty hooks compile away.
template <class Shader, class PixelIn, class Capture = NoCapture>
std::uint64_t shade_tile(const Shader& shader, const PipelineState& state, const RenderTargets& targets,
                         const raster::SetupBuffer& setup, std::span<const std::uint32_t> indices,
                         const raster::Rect& rect, Capture capture = {}) {
    constexpr int stride = int(sizeof(PixelIn) / sizeof(float));
    constexpr int attribute_count = stride - 4;
    constexpr bool has_pixel = HasPixelStage<Shader, PixelIn>;
    using Result = typename detail::pixel_result<Shader, PixelIn>::type;
    constexpr bool may_discard = detail::is_optional<Result>::value;

    raster::Surface* depth = state.depth.enable ? targets.depth : nullptr;
    const bool depth_writes = depth && state.depth.write;
    const float min_depth = state.viewport.min_depth, max_depth = state.viewport.max_depth;
    const auto primitives = setup.primitives();
    // Counted locally and added once per tile: a counter in shared memory written per pixel
    // would bounce its cache line between the threads.
    std::uint64_t pixels_shaded = 0;
    for (const std::uint32_t index : indices) {
        const raster::PrimitiveSetup& prim = primitives[index];
        const float* planes = setup.planes(prim);
        raster::rasterize(prim, rect, [&](const raster::QuadFragment& q) {
            capture.quad(q.x, q.y, q.mask, prim.primitive_id, prim.front_face);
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
                const float stored = depth->load_depth(x, y);
                const bool passed = raster::compare(state.depth.func, depths[std::size_t(lane)], stored);
                capture.depth_test(x, y, depths[std::size_t(lane)], stored, passed);
                if (!passed) return false;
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

/// Whether S's pixel stage runs on N lanes for input P: P is T<float> for a struct template T,
/// and `pixel(const T<Lanes<N>>&[, const PixelContext<T<Lanes<N>>>&]) const` returns the N lanes'
/// colours (one target, no discard).
template <class S, class P, int N>
concept HasLanePixelStage =
    !std::is_void_v<WidePixelIn<P, N>> && sizeof(WidePixelIn<P, N>) == sizeof(P) * std::size_t(N) &&
    (requires(const S& s, const WidePixelIn<P, N>& in, const PixelContext<WidePixelIn<P, N>>& c) {
        { s.pixel(in, c) } -> std::same_as<LaneVec<4, Lanes<N>>>;
    } || requires(const S& s, const WidePixelIn<P, N>& in) {
        { s.pixel(in) } -> std::same_as<LaneVec<4, Lanes<N>>>;
    });

/// shade_tile with the pixel stage on N lanes: the covered quads of a primitive are gathered N / 4
/// at a time, interpolated for all N lanes at once, shaded in one call and merged lane by lane.
/// The same bits as shade_tile: every lane computes what the one-lane path computes, in the same
/// order.
template <class Shader, class PixelIn, int N>
    requires HasLanePixelStage<Shader, PixelIn, N>
std::uint64_t shade_tile_lanes(const Shader& shader, const PipelineState& state, const RenderTargets& targets,
                               const raster::SetupBuffer& setup, std::span<const std::uint32_t> indices,
                               const raster::Rect& rect) {
    using F = Lanes<N>;
    using Wide = WidePixelIn<PixelIn, N>;
    constexpr int stride = int(sizeof(PixelIn) / sizeof(float));
    constexpr int quads = N / 4;
    raster::Surface* depth = state.depth.enable ? targets.depth : nullptr;
    const bool depth_writes = depth && state.depth.write;
    const float min_depth = state.viewport.min_depth, max_depth = state.viewport.max_depth;
    const auto primitives = setup.primitives();
    std::uint64_t pixels_shaded = 0;

    // The quads waiting to be shaded: positions, coverage and barycentrics per lane.
    int count = 0;
    int qx[quads], qy[quads];
    unsigned mask = 0;
    alignas(64) float l1[N], l2[N];
    for (const std::uint32_t index : indices) {
        const raster::PrimitiveSetup& prim = primitives[index];
        const float* planes = setup.planes(prim);
        const auto flush = [&] {
            // Lanes of the missing quads repeat the first quad's, with no coverage: finite values.
            for (int i = count * 4; i < N; ++i) {
                l1[i] = l1[i & 3];
                l2[i] = l2[i & 3];
            }
            F b1, b2;
            std::memcpy(&b1, l1, sizeof b1);
            std::memcpy(&b2, l2, sizeof b2);
            const auto eval = [&](int plane) {
                const float* p = planes + plane * 3;
                return F(p[0]) + b1 * p[1] + b2 * p[2];
            };
            F across[stride];
            const F w = F(1.0f) / eval(1);
            for (int i = 0; i < N; ++i) {
                const int q = i < count * 4 ? i >> 2 : 0;
                across[0][i] = float(qx[q] + (i & 1)) + 0.5f;
                across[1][i] = float(qy[q] + ((i >> 1) & 1)) + 0.5f;
            }
            across[2] = eval(0);
            across[3] = w;
            for (int k = 4; k < stride; ++k) across[k] = eval(k - 2) * w;
            Wide in;
            std::memcpy(&in, across, sizeof in);
            const LaneVec<4, F> colour = [&] {
                if constexpr (requires(const PixelContext<Wide>& c) { shader.pixel(in, c); }) {
                    return shader.pixel(in, PixelContext<Wide>(in, prim.front_face, prim.primitive_id));
                } else {
                    return shader.pixel(in);
                }
            }();
            pixels_shaded += unsigned(__builtin_popcount(mask));
            if (raster::Surface* target = targets.color[0]) {  // one colour: SV_Target0
                for (unsigned m = mask; m; m &= m - 1) {
                    const int i = __builtin_ctz(m);
                    raster::merge_pixel(*target, qx[i >> 2] + (i & 1), qy[i >> 2] + ((i >> 1) & 1), state.blend.target(0),
                                        lane(colour, i), state.blend.factor);
                }
            }
            count = 0;
            mask = 0;
        };
        raster::rasterize(prim, rect, [&](const raster::QuadFragment& q) {
            unsigned m = q.mask;
            // Early depth, as in shade_tile (the lane stage cannot discard).
            if (depth) {
                for (int lane = 0; lane < 4; ++lane) {
                    if (!(m & (1u << lane))) continue;
                    const float z = planes[0] + q.l1[std::size_t(lane)] * planes[1] + q.l2[std::size_t(lane)] * planes[2];
                    const float d = z < min_depth ? min_depth : (z > max_depth ? max_depth : z);
                    const int x = q.x + (lane & 1), y = q.y + (lane >> 1);
                    if (!raster::compare(state.depth.func, d, depth->load_depth(x, y))) {
                        m &= ~(1u << lane);
                    } else if (depth_writes) {
                        depth->store_depth(x, y, d);
                    }
                }
            }
            if (m == 0) return;
            qx[count] = q.x;
            qy[count] = q.y;
            mask |= m << (4 * count);
            for (int lane = 0; lane < 4; ++lane) {
                l1[4 * count + lane] = q.l1[std::size_t(lane)];
                l2[4 * count + lane] = q.l2[std::size_t(lane)];
            }
            if (++count == quads) flush();
        });
        if (count > 0) flush();
    }
    return pixels_shaded;
}

// The lane kernels compiled for each instruction set: GCC's vector code follows the function
// it is inlined into, and flatten inlines the whole tile (the shader's pixel stage included).
// ThreadSanitizer builds use the portable forms (TESSERA_AVX2_CLONES' reason).

/// shade_tile_lanes with 4 lanes, in the baseline instruction set (SSE2).
template <class Shader, class PixelIn>
[[gnu::flatten]] std::uint64_t shade_tile_lanes4(const Shader& shader, const PipelineState& state,
                                                 const RenderTargets& targets, const raster::SetupBuffer& setup,
                                                 std::span<const std::uint32_t> indices, const raster::Rect& rect) {
    return shade_tile_lanes<Shader, PixelIn, 4>(shader, state, targets, setup, indices, rect);
}
/// shade_tile_lanes with 8 lanes for AVX2.
template <class Shader, class PixelIn>
[[gnu::target("avx2,fma,bmi,bmi2,popcnt,lzcnt,f16c")]] [[gnu::flatten]] std::uint64_t shade_tile_lanes8_avx2(
    const Shader& shader, const PipelineState& state, const RenderTargets& targets, const raster::SetupBuffer& setup,
    std::span<const std::uint32_t> indices, const raster::Rect& rect) {
    return shade_tile_lanes<Shader, PixelIn, 8>(shader, state, targets, setup, indices, rect);
}
/// shade_tile_lanes with 16 lanes for AVX-512.
template <class Shader, class PixelIn>
[[gnu::target("avx512f,avx512vl,avx512bw,avx512dq,avx512cd,avx2,fma,bmi,bmi2,popcnt,lzcnt,f16c")]] [[gnu::flatten]]
std::uint64_t shade_tile_lanes16_avx512(const Shader& shader, const PipelineState& state, const RenderTargets& targets,
                                        const raster::SetupBuffer& setup, std::span<const std::uint32_t> indices,
                                        const raster::Rect& rect) {
    return shade_tile_lanes<Shader, PixelIn, 16>(shader, state, targets, setup, indices, rect);
}

/// The lane widths the back end can run: 1 (the one-lane stage), 4, 8 and 16.
enum class LaneWidth : int { one = 1, four = 4, eight = 8, sixteen = 16 };

/// The widest lanes this CPU runs natively: 16 with AVX-512 (F, VL, BW, DQ), 8 with AVX2, else 4.
LaneWidth native_lane_width() noexcept;
/// Whether this CPU has the instruction set of the native kernel of that width.
bool lane_width_native(LaneWidth width) noexcept;

/// The tile with the pixel stage on `width` lanes where the shader has a lane stage (the native
/// kernel where the CPU runs it, else the portable one, with the same bits), else one lane.
template <class Shader, class PixelIn>
std::uint64_t shade_tile_at(LaneWidth width, const Shader& shader, const PipelineState& state,
                            const RenderTargets& targets, const raster::SetupBuffer& setup,
                            std::span<const std::uint32_t> indices, const raster::Rect& rect) {
    if constexpr (HasLanePixelStage<Shader, PixelIn, 4> && HasLanePixelStage<Shader, PixelIn, 8> &&
                  HasLanePixelStage<Shader, PixelIn, 16>) {
        const bool native = lane_width_native(width);
        switch (width) {
        case LaneWidth::sixteen:
#if !defined(__SANITIZE_THREAD__)
            if (native) return shade_tile_lanes16_avx512<Shader, PixelIn>(shader, state, targets, setup, indices, rect);
#endif
            return shade_tile_lanes<Shader, PixelIn, 16>(shader, state, targets, setup, indices, rect);
        case LaneWidth::eight:
#if !defined(__SANITIZE_THREAD__)
            if (native) return shade_tile_lanes8_avx2<Shader, PixelIn>(shader, state, targets, setup, indices, rect);
#endif
            return shade_tile_lanes<Shader, PixelIn, 8>(shader, state, targets, setup, indices, rect);
        case LaneWidth::four: return shade_tile_lanes4<Shader, PixelIn>(shader, state, targets, setup, indices, rect);
        case LaneWidth::one: break;
        }
    }
    return shade_tile<Shader, PixelIn>(shader, state, targets, setup, indices, rect);
}

}  // namespace tessera::pipeline
