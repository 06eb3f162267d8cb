// The front end: the vertex stage over the draw's distinct vertices, then per chunk of
// primitives the hull, tessellator, domain and geometry stages, and the fixed-function steps
// between the last of them and setup, on vertices as floats: clipping, the divide by w, the
// viewport transform, and handing primitives to setup.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "pipeline/input_assembler.hpp"
#include "pipeline/lanes.hpp"
#include "pipeline/stages.hpp"
#include "pipeline/tessellator.hpp"
#include "raster/clipper.hpp"
#include "raster/setup_buffer.hpp"
#include "raster/state.hpp"
#include "raster/thread_pool.hpp"

namespace tessera::pipeline {

/// Divide by w and viewport transform (D3D11: y flips, pixel (0, 0) at the top-left corner).
raster::ScreenVertex project(const float* clip_position, const raster::Viewport& viewport);

/// What clip_and_setup dropped before setup, added up over a draw for DrawStats.
struct FrontEndCounters {
    std::uint64_t non_finite = 0;    ///< primitives dropped for a NaN or infinite position
    std::uint64_t clipped_away = 0;  ///< primitives wholly outside the clip volume
};

/// Clips one point, line or triangle (vertices of `stride` floats, position first) and hands
/// what is left to setup: a clipped triangle becomes a fan.
void clip_and_setup(std::span<const float* const> vertices, int stride, std::uint32_t primitive_id,
                    const raster::Viewport& viewport, const raster::GuardBand& band, raster::ClipBuffer& scratch,
                    raster::SetupBuffer& out, FrontEndCounters& counters);

/// Vertices per piece of the parallel vertex stage.
inline constexpr std::size_t vertices_per_chunk = 1024;
/// Primitives per front-end chunk: fixed, so that the work split never depends on the threads.
inline constexpr std::size_t primitives_per_chunk = 512;
/// Patches per front-end chunk when tessellating (a patch makes many primitives).
inline constexpr std::size_t patches_per_chunk = 16;

/// What one thread reuses from chunk to chunk and draw to draw.
struct FrontEndScratch {
    raster::ClipBuffer clip;          ///< the clipper's polygons
    TessellatorOutput tessellated;    ///< one patch's domain points and primitives
    std::vector<std::byte> domain_out;  ///< one patch's domain-stage outputs
    std::vector<std::byte> emitted;     ///< one primitive's geometry-stage outputs
};

/// One chunk's output: its primitives set up, merged in chunk order after the front end.
struct FrontEndChunk {
    raster::SetupBuffer primitives;  ///< set up, in submission order
    FrontEndCounters counters;       ///< dropped before setup
    std::uint64_t patches_culled = 0;  ///< by the tessellator
    std::uint64_t domain_points = 0;   ///< domain-stage invocations
    std::uint64_t geometry_out = 0;    ///< primitives the geometry stage emitted
};

/// n objects of a trivially copyable T in reused bytes (implicitly created, C++20).
template <class T>
T* scratch_array(std::vector<std::byte>& bytes, std::size_t n) {
    if (bytes.size() < n * sizeof(T)) bytes.resize(n * sizeof(T));
    return reinterpret_cast<T*>(bytes.data());
}

/// The vertex stage: out[i] = shader.vertex(vertices[shade[i]]), in parallel pieces.
template <class Shader, class Vertex, class VOut>
void run_vertex_stage(raster::ThreadPool& pool, const Shader& shader, std::span<const Vertex> vertices,
                      std::span<const std::uint32_t> shade, VOut* out) {
    pool.parallel_for((shade.size() + vertices_per_chunk - 1) / vertices_per_chunk, [&](std::size_t piece, int) {
        const std::size_t end = std::min(shade.size(), (piece + 1) * vertices_per_chunk);
        for (std::size_t i = piece * vertices_per_chunk; i < end; ++i) out[i] = shader.vertex(vertices[shade[i]]);
    });
}

// ---------------------------------------------------------------------------------------------
// The domain stage on lanes.

/// Whether S's domain stage runs on N lanes: domain(constants, LaneVec<K, Lanes<N>> location,
/// patch) returns the one-lane output's struct template over Lanes<N> (DomainOut = T<float>,
/// T<Lanes<N>> laid out as N DomainOuts' floats, member by member).
template <class S, class VOut, int N>
concept HasLaneDomainStage = HasTessellation<S, VOut> && requires {
    typename RebindLanes<typename TessellationTypes<S, VOut>::DomainOut, Lanes<N>>;
} && !std::is_void_v<RebindLanes<typename TessellationTypes<S, VOut>::DomainOut, Lanes<N>>> &&
    sizeof(RebindLanes<typename TessellationTypes<S, VOut>::DomainOut, Lanes<N>>) ==
        sizeof(typename TessellationTypes<S, VOut>::DomainOut) * std::size_t(N) &&
    requires(const S& s, const typename TessellationTypes<S, VOut>::Constants& c,
             const LaneVec<TessellationTypes<S, VOut>::Location::length(), Lanes<N>>& location,
             const typename TessellationTypes<S, VOut>::Output& patch) {
        {
            s.domain(c, location, patch)
        } -> std::same_as<RebindLanes<typename TessellationTypes<S, VOut>::DomainOut, Lanes<N>>>;
    };

/// out[i] = shader.domain(constants, points[i], patch) for every point, N points a call: the
/// same bits as one at a time (every lane computes what the one-lane call computes, in the
/// same order). The last call's missing lanes repeat its last point, and are not stored.
template <class Shader, class VOut, int N>
void domain_lanes(const Shader& shader, const typename TessellationTypes<Shader, VOut>::Constants& constants,
                  const typename TessellationTypes<Shader, VOut>::Output& patch, std::span<const glm::vec3> points,
                  typename TessellationTypes<Shader, VOut>::DomainOut* out) {
    using TT = TessellationTypes<Shader, VOut>;
    using DOut = typename TT::DomainOut;
    constexpr int components = TT::Location::length();
    constexpr int stride = int(sizeof(DOut) / sizeof(float));
    LaneVec<components, Lanes<N>> location;
    for (std::size_t first = 0; first < points.size(); first += std::size_t(N)) {
        const int count = int(std::min<std::size_t>(std::size_t(N), points.size() - first));
        for (int i = 0; i < N; ++i) {
            const glm::vec3& p = points[first + std::size_t(i < count ? i : count - 1)];
            for (int c = 0; c < components; ++c) location[c][i] = p[c];
        }
        const auto wide = shader.domain(constants, location, patch);
        float across[stride][N];  // member float k of lane i at [k][i]
        std::memcpy(across, &wide, sizeof across);
        for (int i = 0; i < count; ++i) {
            float one[stride];
            for (int k = 0; k < stride; ++k) one[k] = across[k][i];
            std::memcpy(static_cast<void*>(&out[first + std::size_t(i)]), one, sizeof one);
        }
    }
}

// A kernel per instruction set, as the back end's (pipeline/lanes.hpp, TESSERA_LANES16_TARGET).
// ThreadSanitizer builds use the portable form (raster/rasterize.hpp's TESSERA_AVX2_CLONES).

/// domain_lanes with 8 lanes for AVX2.
template <class Shader, class VOut>
[[gnu::target(TESSERA_LANES8_TARGET)]] [[gnu::flatten]] void domain_lanes8_avx2(
    const Shader& shader, const typename TessellationTypes<Shader, VOut>::Constants& constants,
    const typename TessellationTypes<Shader, VOut>::Output& patch, std::span<const glm::vec3> points,
    typename TessellationTypes<Shader, VOut>::DomainOut* out) {
    domain_lanes<Shader, VOut, 8>(shader, constants, patch, points, out);
}
/// domain_lanes with 16 lanes for AVX-512.
template <class Shader, class VOut>
[[gnu::target(TESSERA_LANES16_TARGET)]] [[gnu::flatten]] void domain_lanes16_avx512(
    const Shader& shader, const typename TessellationTypes<Shader, VOut>::Constants& constants,
    const typename TessellationTypes<Shader, VOut>::Output& patch, std::span<const glm::vec3> points,
    typename TessellationTypes<Shader, VOut>::DomainOut* out) {
    domain_lanes<Shader, VOut, 16>(shader, constants, patch, points, out);
}

/// The domain stage over one patch's points on `width` lanes where the shader has a lane domain
/// stage (the native kernel where the CPU runs it, else the portable one: the same bits), else
/// one point at a time.
template <class Shader, class VOut>
void run_domain_stage(LaneWidth width, const Shader& shader,
                      const typename TessellationTypes<Shader, VOut>::Constants& constants,
                      const typename TessellationTypes<Shader, VOut>::Output& patch, std::span<const glm::vec3> points,
                      typename TessellationTypes<Shader, VOut>::DomainOut* out) {
    using TT = TessellationTypes<Shader, VOut>;
    if constexpr (HasLaneDomainStage<Shader, VOut, 4> && HasLaneDomainStage<Shader, VOut, 8> &&
                  HasLaneDomainStage<Shader, VOut, 16>) {
        [[maybe_unused]] const bool native = lane_width_native(width);
        switch (width) {
        case LaneWidth::sixteen:
#if !defined(__SANITIZE_THREAD__)
            if (native) return domain_lanes16_avx512<Shader, VOut>(shader, constants, patch, points, out);
#endif
            return domain_lanes<Shader, VOut, 16>(shader, constants, patch, points, out);
        case LaneWidth::eight:
#if !defined(__SANITIZE_THREAD__)
            if (native) return domain_lanes8_avx2<Shader, VOut>(shader, constants, patch, points, out);
#endif
            return domain_lanes<Shader, VOut, 8>(shader, constants, patch, points, out);
        case LaneWidth::four: return domain_lanes<Shader, VOut, 4>(shader, constants, patch, points, out);
        case LaneWidth::one: break;
        }
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
        typename TT::Location location;
        if constexpr (Shader::tessellation_domain == Domain::Tri) location = points[i];
        else location = glm::vec2(points[i]);
        out[i] = shader.domain(constants, location, patch);
    }
}

/// Primitives [first, last) of the assembly, whose vertices the vertex stage shaded into
/// `shaded`: tessellated (hull, patch constants, tessellator, domain) where the shader has those
/// stages, through its geometry stage where it has one, then clipped and set up into `chunk`.
/// `Last` is the output type of the last stage before the rasterizer.
template <class Shader, class VOut, class Last>
void run_front_end_chunk(LaneWidth lanes, const Shader& shader, const VOut* shaded, const Assembly& assembly,
                         std::size_t first, std::size_t last, const raster::Viewport& viewport,
                         const raster::GuardBand& band, FrontEndScratch& scratch, FrontEndChunk& chunk) {
    constexpr int stride = int(sizeof(Last) / sizeof(float));
    const std::size_t per = std::size_t(assembly.vertices_per_primitive);
    const std::string_view name = shader_name<Shader>();
    // The rasterizer's input: clip, divide, viewport, setup.
    const auto rasterize_primitive = [&](const Last* const* corners, int k, std::uint32_t id) {
        const float* floats[3];
        for (int i = 0; i < k; ++i) floats[i] = reinterpret_cast<const float*>(corners[i]);
        clip_and_setup(std::span<const float* const>(floats, std::size_t(k)), stride, id, viewport, band, scratch.clip,
                       chunk.primitives, chunk.counters);
    };
    // The geometry stage, where the shader has one.
    const auto geometry_stage = [&]<class T>(const T* const* corners, int k, std::uint32_t id) {
        if constexpr (HasGeometryStage<Shader>) {
            using G = GeometryTypes<Shader>;
            static_assert(std::is_same_v<typename G::Input, T>,
                          "the geometry stage's input must be the previous stage's output type");
            if (k != G::input_vertices) {
                throw std::invalid_argument(std::string(name) + "'s geometry stage takes primitives of " +
                                            std::to_string(G::input_vertices) + " vertices, the draw makes " +
                                            std::to_string(k));
            }
            std::array<T, std::size_t(G::input_vertices)> primitive;
            for (int i = 0; i < G::input_vertices; ++i) primitive[std::size_t(i)] = *corners[i];
            Last* emitted = scratch_array<Last>(scratch.emitted, G::Stream::capacity_for(Shader::max_vertex_count));
            typename G::Stream stream(emitted, Shader::max_vertex_count, name);
            shader.geometry(primitive, stream);
            constexpr int out_per = G::Stream::vertices_per_primitive;
            for (std::size_t v = 0; v + out_per <= stream.size(); v += out_per) {
                const Last* out[3] = {&emitted[v], &emitted[v + (out_per > 1 ? 1 : 0)],
                                      &emitted[v + (out_per > 2 ? 2 : 0)]};
                rasterize_primitive(out, out_per, id);
                ++chunk.geometry_out;
            }
        } else {
            rasterize_primitive(corners, k, id);
        }
    };

    if constexpr (HasTessellation<Shader, VOut>) {
        using TT = TessellationTypes<Shader, VOut>;
        using DOut = typename TT::DomainOut;
        for (std::size_t p = first; p < last; ++p) {
            typename TT::Input in;
            for (int i = 0; i < Shader::input_control_points; ++i) {
                in[std::size_t(i)] = shaded[assembly.primitives[p * per + std::size_t(i)]];
            }
            typename TT::Output out;
            for (int i = 0; i < Shader::output_control_points; ++i) out[std::size_t(i)] = shader.hull(in, i);
            const auto constants = shader.patch_constants(in);
            const std::span<const float> edges(constants.edges);
            std::span<const float> inside;
            if constexpr (requires { constants.inside; }) inside = std::span<const float>(constants.inside);
            tessellate(Shader::tessellation_domain, Shader::partitioning, Shader::output_topology, edges, inside,
                       scratch.tessellated);
            if (scratch.tessellated.culled) {
                ++chunk.patches_culled;
                continue;
            }
            const auto& points = scratch.tessellated.points;
            DOut* domain_out = scratch_array<DOut>(scratch.domain_out, points.size());
            run_domain_stage<Shader, VOut>(lanes, shader, constants, out, std::span<const glm::vec3>(points), domain_out);
            chunk.domain_points += points.size();
            const auto& indices = scratch.tessellated.indices;
            const int k = int(indices_per_primitive(Shader::output_topology));
            for (std::size_t i = 0; i + std::size_t(k) <= indices.size(); i += std::size_t(k)) {
                const DOut* corners[3];
                for (int j = 0; j < k; ++j) corners[j] = &domain_out[indices[i + std::size_t(j)]];
                geometry_stage(corners, k, std::uint32_t(p));
            }
        }
    } else {
        for (std::size_t p = first; p < last; ++p) {
            const VOut* corners[3];
            for (std::size_t k = 0; k < per; ++k) corners[k] = &shaded[assembly.primitives[p * per + k]];
            geometry_stage(corners, int(per), std::uint32_t(p));
        }
    }
}

}  // namespace tessera::pipeline
