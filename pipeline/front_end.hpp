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

/// clip_and_setup's work on one vertex, done once for a vertex that several triangles share (a
/// patch's domain points): its screen position where no clip plane cuts it.
struct PreparedVertex {
    raster::ScreenVertex screen;  ///< divided by w and in the viewport, where accepted
    bool accepted = false;        ///< finite, inside every clip plane, and projected without NaN
};

/// The vertex (clip position first) prepared for clip_and_setup_prepared.
PreparedVertex prepare_vertex(const float* clip_position, const raster::Viewport& viewport,
                              const raster::GuardBand& band);

/// clip_and_setup for a triangle whose vertices were prepared (prepare_vertex): set up at once
/// from the prepared screen positions where all three are accepted, else clip_and_setup itself.
/// The same primitives either way.
void clip_and_setup_prepared(const float* const (&vertices)[3], const PreparedVertex* const (&prepared)[3], int stride,
                             std::uint32_t primitive_id, const raster::Viewport& viewport,
                             const raster::GuardBand& band, raster::ClipBuffer& scratch, raster::SetupBuffer& out,
                             FrontEndCounters& counters);

/// Triangles `indices` (three a triangle) over `vertices` (`stride` floats each, the clip
/// position first), whose vertices were prepared (prepare_vertex) and snapped once, index for
/// index in `prepared` and `snapped`, all with the id `primitive_id`: the runs of triangles no
/// clip plane cuts set up eight at a time (SetupBuffer::add_triangles), the others by
/// clip_and_setup_prepared one by one, in their order. The same primitives as each triangle
/// through clip_and_setup. `stride` within 4 .. raster::max_vertex_floats.
void set_up_prepared_triangles(std::span<const std::uint32_t> indices, const float* vertices, int stride,
                               const PreparedVertex* prepared, std::span<const raster::SnappedVertex> snapped,
                               std::uint32_t primitive_id, const raster::Viewport& viewport,
                               const raster::GuardBand& band, raster::ClipBuffer& scratch, raster::SetupBuffer& out,
                               FrontEndCounters& counters);

/// clip_and_setup for one triangle by way of prepare_vertex and clip_and_setup_prepared: a
/// triangle no plane cuts (nearly all) is set up without the clipper's pass. The same primitives.
void clip_and_setup_triangle(const float* const (&vertices)[3], int stride, std::uint32_t primitive_id,
                             const raster::Viewport& viewport, const raster::GuardBand& band,
                             raster::ClipBuffer& scratch, raster::SetupBuffer& out, FrontEndCounters& counters);

/// Vertices per piece of the parallel vertex stage.
inline constexpr std::size_t vertices_per_chunk = 1024;
/// Primitives per front-end chunk: fixed, so that the work split never depends on the threads.
inline constexpr std::size_t primitives_per_chunk = 512;
/// Patches per front-end chunk when tessellating (a patch makes many primitives).
inline constexpr std::size_t patches_per_chunk = 16;

/// What one thread reuses from chunk to chunk and draw to draw.
struct FrontEndScratch {
    raster::ClipBuffer clip;          ///< the clipper's polygons
    TessellatorOutput tessellated;    ///< one patch's domain points and primitives, when not a stored pattern
    std::vector<std::byte> domain_out;  ///< one patch's domain-stage outputs
    std::vector<std::byte> emitted;     ///< one batch's geometry-stage outputs (geometry_batch_bytes at most)
    std::vector<std::byte> hull_out;    ///< one chunk's hull-stage output patches
    std::vector<std::byte> constants;   ///< one chunk's patch constants
    std::vector<std::byte> prepared;    ///< one patch's domain points, or a geometry batch's vertices, prepared (PreparedVertex)
    std::vector<std::byte> snapped;     ///< the same vertices snapped (raster::SnappedVertex)
    std::vector<std::byte> emitted_triangles;  ///< a geometry batch's triangles, as indices into `emitted`
};

/// Primitives a geometry-stage batch takes at most: the lane calls' outputs, waiting for setup
/// in order.
inline constexpr std::size_t geometry_batch = 64;
/// The most bytes of output a geometry-stage batch holds: a large maxvertexcount makes the
/// batch smaller (down to one primitive) rather than the scratch buffer large.
inline constexpr std::size_t geometry_batch_bytes = std::size_t(256) << 10;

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

// ---------------------------------------------------------------------------------------------
// The vertex and domain stages on lanes. A stage written once over a lane type takes T<Lanes<N>>
// and returns U<Lanes<N>> where its one-lane form takes T<float> and returns U<float>
// (RebindLanes): float k of lane i's struct is lane i of float k of the wide struct.

/// Whether Wide is One's struct template over Lanes<N>, laid out as N Ones' floats member by member.
template <class Wide, class One, int N>
concept LanesOf = !std::is_void_v<Wide> && std::same_as<Wide, RebindLanes<One, Lanes<N>>> &&
                  sizeof(Wide) == sizeof(One) * std::size_t(N) && sizeof(One) % sizeof(float) == 0;

// A kernel per instruction set, as the back end's (pipeline/lanes.hpp, TESSERA_LANES16_TARGET):
// flatten inlines the stage's lane code into the kernel, compiled for that ISA. ThreadSanitizer
// builds use the portable form (raster/rasterize.hpp's TESSERA_AVX2_CLONES).

/// The body's 8-lane call compiled for AVX2.
template <class Body>
[[gnu::target(TESSERA_LANES8_TARGET)]] [[gnu::flatten]] void lanes8_avx2(const Body& body) {
    body.template operator()<8>();
}
/// The body's 16-lane call compiled for AVX-512.
template <class Body>
[[gnu::target(TESSERA_LANES16_TARGET)]] [[gnu::flatten]] void lanes16_avx512(const Body& body) {
    body.template operator()<16>();
}

/// The body's call on `width` lanes (4, 8 or 16; `body.template operator()` of that width): the
/// native kernel where the CPU runs it, else the portable one (the same bits). Not for
/// LaneWidth::one.
template <class Body>
void run_on_lanes(LaneWidth width, const Body& body) {
    [[maybe_unused]] const bool native = lane_width_native(width);
    switch (width) {
    case LaneWidth::sixteen:
#if !defined(__SANITIZE_THREAD__)
        if (native) return lanes16_avx512(body);
#endif
        return body.template operator()<16>();
    case LaneWidth::eight:
#if !defined(__SANITIZE_THREAD__)
        if (native) return lanes8_avx2(body);
#endif
        return body.template operator()<8>();
    case LaneWidth::four: return body.template operator()<4>();
    case LaneWidth::one: return;
    }
}

/// Whether S's vertex stage runs on N lanes of Vertex: vertex(RebindLanes<Vertex, Lanes<N>>)
/// returns RebindLanes<VOut, Lanes<N>>.
template <class S, class Vertex, class VOut, int N>
concept HasLaneVertexStage = LanesOf<RebindLanes<Vertex, Lanes<N>>, Vertex, N> &&
                             requires(const S& s, const RebindLanes<Vertex, Lanes<N>>& in) {
                                 { s.vertex(in) } -> LanesOf<VOut, N>;
                             };

/// Whether S's domain stage runs on N lanes: domain(constants, LaneVec<K, Lanes<N>> location,
/// patch) returns RebindLanes<DomainOut, Lanes<N>>.
template <class S, class VOut, int N>
concept HasLaneDomainStage =
    HasTessellation<S, VOut> && requires(const S& s, const typename TessellationTypes<S, VOut>::Constants& c,
                                         const LaneVec<TessellationTypes<S, VOut>::Location::length(), Lanes<N>>& uv,
                                         const typename TessellationTypes<S, VOut>::Output& patch) {
        { s.domain(c, uv, patch) } -> LanesOf<typename TessellationTypes<S, VOut>::DomainOut, N>;
    };

/// Whether S's patch-constant stage runs on N lanes: patch_constants(InputPatch of
/// RebindLanes<VOut, Lanes<N>>) returns RebindLanes<Constants, Lanes<N>>, N patches a call.
template <class S, class VOut, int N>
concept HasLanePatchConstantStage =
    HasTessellation<S, VOut> && LanesOf<RebindLanes<VOut, Lanes<N>>, VOut, N> &&
    requires(const S& s, const InputPatch<RebindLanes<VOut, Lanes<N>>, S::input_control_points>& in) {
        { s.patch_constants(in) } -> LanesOf<typename TessellationTypes<S, VOut>::Constants, N>;
    };

/// Whether S's hull stage (its control-point phase) runs on N lanes: hull(InputPatch of
/// RebindLanes<VOut, Lanes<N>>, id) returns RebindLanes<HullOut, Lanes<N>>, N patches a call.
template <class S, class VOut, int N>
concept HasLaneHullStage =
    HasTessellation<S, VOut> && LanesOf<RebindLanes<VOut, Lanes<N>>, VOut, N> &&
    requires(const S& s, const InputPatch<RebindLanes<VOut, Lanes<N>>, S::input_control_points>& in) {
        { s.hull(in, 0) } -> LanesOf<typename TessellationTypes<S, VOut>::HullOut, N>;
    };

/// Whether S's geometry stage runs on N lanes: geometry(std::array of RebindLanes<In, Lanes<N>>,
/// the lane Stream of RebindLanes<Out, Lanes<N>>), N primitives a call.
template <class S, int N>
concept HasLaneGeometryStage =
    HasGeometryStage<S> &&
    LanesOf<RebindLanes<typename GeometryTypes<S>::Input, Lanes<N>>, typename GeometryTypes<S>::Input, N> &&
    LanesOf<RebindLanes<typename GeometryTypes<S>::Out, Lanes<N>>, typename GeometryTypes<S>::Out, N> &&
    requires(const S& s,
             const std::array<RebindLanes<typename GeometryTypes<S>::Input, Lanes<N>>,
                              std::size_t(GeometryTypes<S>::input_vertices)>& in,
             Stream<RebindLanes<typename GeometryTypes<S>::Out, Lanes<N>>, GeometryTypes<S>::Stream::topology>& out) {
        s.geometry(in, out);
    };

/// The vertex stage: out[i] = shader.vertex(vertices[shade[i]]), in parallel pieces, N vertices
/// a call where the shader has a lane vertex stage and `width` is not one (the same bits as one
/// at a time: every lane computes what the one-lane call computes, in the same order).
template <class Shader, class Vertex, class VOut>
void run_vertex_stage(LaneWidth width, raster::ThreadPool& pool, const Shader& shader, std::span<const Vertex> vertices,
                      std::span<const std::uint32_t> shade, VOut* out) {
    pool.parallel_for((shade.size() + vertices_per_chunk - 1) / vertices_per_chunk, [&](std::size_t piece, int) {
        const std::size_t begin = piece * vertices_per_chunk;
        const std::size_t end = std::min(shade.size(), begin + vertices_per_chunk);
        if constexpr (HasLaneVertexStage<Shader, Vertex, VOut, 4> && HasLaneVertexStage<Shader, Vertex, VOut, 8> &&
                      HasLaneVertexStage<Shader, Vertex, VOut, 16>) {
            if (width != LaneWidth::one) {
                return run_on_lanes(width, [&]<int N>() {
                    for (std::size_t first = begin; first < end; first += std::size_t(N)) {
                        const int count = int(std::min<std::size_t>(std::size_t(N), end - first));
                        const auto in = gather_lanes<N, Vertex>(count, [&](int i) -> const Vertex& {
                            return vertices[shade[first + std::size_t(i)]];
                        });
                        scatter_lanes<N, VOut>(shader.vertex(in), count, out + first);
                    }
                });
            }
        }
        for (std::size_t i = begin; i < end; ++i) out[i] = shader.vertex(vertices[shade[i]]);
    });
}

/// The domain stage over one patch's points: out[i] = shader.domain(constants, points[i], patch),
/// N points a call where the shader has a lane domain stage and `width` is not one (the same
/// bits as one at a time).
template <class Shader, class VOut>
void run_domain_stage(LaneWidth width, const Shader& shader,
                      const typename TessellationTypes<Shader, VOut>::Constants& constants,
                      const typename TessellationTypes<Shader, VOut>::Output& patch, std::span<const glm::vec3> points,
                      typename TessellationTypes<Shader, VOut>::DomainOut* out) {
    using TT = TessellationTypes<Shader, VOut>;
    constexpr int components = TT::Location::length();
    if constexpr (HasLaneDomainStage<Shader, VOut, 4> && HasLaneDomainStage<Shader, VOut, 8> &&
                  HasLaneDomainStage<Shader, VOut, 16>) {
        if (width != LaneWidth::one) {
            return run_on_lanes(width, [&]<int N>() {
                LaneVec<components, Lanes<N>> location;
                for (std::size_t first = 0; first < points.size(); first += std::size_t(N)) {
                    const int count = int(std::min<std::size_t>(std::size_t(N), points.size() - first));
                    for (int i = 0; i < N; ++i) {
                        const glm::vec3& p = points[first + std::size_t(i < count ? i : count - 1)];
                        for (int c = 0; c < components; ++c) location[c][i] = p[c];
                    }
                    scatter_lanes<N, typename TT::DomainOut>(shader.domain(constants, location, patch), count,
                                                             out + first);
                }
            });
        }
    }
    for (std::size_t i = 0; i < points.size(); ++i) {
        typename TT::Location location;
        if constexpr (Shader::tessellation_domain == Domain::Tri) location = points[i];
        else location = glm::vec2(points[i]);
        out[i] = shader.domain(constants, location, patch);
    }
}

/// The hull stage of `count` patches, whose control point i of patch p is point(p, i) (a const
/// VOut&): outputs[p][i] = shader.hull(patch p, i) (the control-point phase) and constants[p] =
/// shader.patch_constants(patch p) (the patch-constant phase). N patches a call, from one gather
/// of their control points, for each phase the shader writes over lanes, where `width` is not
/// one; the same bits as one patch at a time.
template <class Shader, class VOut, class Point>
void run_hull_stage(LaneWidth width, const Shader& shader, std::size_t count, const Point& point,
                    typename TessellationTypes<Shader, VOut>::Output* outputs,
                    typename TessellationTypes<Shader, VOut>::Constants* constants) {
    using TT = TessellationTypes<Shader, VOut>;
    constexpr int points = Shader::input_control_points;
    constexpr bool lane_hull = HasLaneHullStage<Shader, VOut, 4> && HasLaneHullStage<Shader, VOut, 8> &&
                               HasLaneHullStage<Shader, VOut, 16>;
    constexpr bool lane_constants = HasLanePatchConstantStage<Shader, VOut, 4> &&
                                    HasLanePatchConstantStage<Shader, VOut, 8> &&
                                    HasLanePatchConstantStage<Shader, VOut, 16>;
    const bool on_lanes = width != LaneWidth::one;
    if constexpr (lane_hull || lane_constants) {
        if (on_lanes) {
            run_on_lanes(width, [&]<int N>() {
                InputPatch<RebindLanes<VOut, Lanes<N>>, points> in;
                for (std::size_t first = 0; first < count; first += std::size_t(N)) {
                    const int lanes = int(std::min<std::size_t>(std::size_t(N), count - first));
                    for (int i = 0; i < points; ++i) {
                        in[std::size_t(i)] = gather_lanes<N, VOut>(lanes, [&](int lane) -> const VOut& {
                            return point(first + std::size_t(lane), i);
                        });
                    }
                    if constexpr (lane_hull) {
                        // Control point i of patch p at stride output_control_points from patch p - 1's.
                        static_assert(sizeof(typename TT::Output) ==
                                      sizeof(typename TT::HullOut) * std::size_t(Shader::output_control_points));
                        for (int i = 0; i < Shader::output_control_points; ++i) {
                            scatter_lanes<N, typename TT::HullOut>(shader.hull(in, i), lanes,
                                                                    &outputs[first][std::size_t(i)],
                                                                    std::size_t(Shader::output_control_points));
                        }
                    }
                    if constexpr (lane_constants) {
                        scatter_lanes<N, typename TT::Constants>(shader.patch_constants(in), lanes, constants + first);
                    }
                }
            });
        }
    }
    const bool hull_done = lane_hull && on_lanes, constants_done = lane_constants && on_lanes;
    if (hull_done && constants_done) return;
    for (std::size_t p = 0; p < count; ++p) {
        typename TT::Input in;
        for (int i = 0; i < points; ++i) in[std::size_t(i)] = point(p, i);
        if (!hull_done) {
            for (int i = 0; i < Shader::output_control_points; ++i) outputs[p][std::size_t(i)] = shader.hull(in, i);
        }
        if (!constants_done) constants[p] = shader.patch_constants(in);
    }
}

/// The geometry stage of `count` primitives, whose vertex k of primitive p is corner(p, k) (a
/// const Input&): primitive p's strips as a list at emitted + p * stride, stride =
/// Stream::capacity_for(max_vertex_count), and its number of list vertices at sizes[p]. N
/// primitives a call where the shader's geometry stage is written over lanes and `width` is not
/// one; the same bits as one primitive at a time.
template <class Shader, class Corner>
void run_geometry_stage(LaneWidth width, const Shader& shader, std::size_t count, const Corner& corner,
                        typename GeometryTypes<Shader>::Out* emitted, std::uint32_t* sizes) {
    using G = GeometryTypes<Shader>;
    using In = typename G::Input;
    using Out = typename G::Out;
    constexpr int k = G::input_vertices;
    constexpr std::size_t stride = G::Stream::capacity_for(Shader::max_vertex_count);
    const std::string_view name = shader_name<Shader>();
    if constexpr (HasLaneGeometryStage<Shader, 4> && HasLaneGeometryStage<Shader, 8> &&
                  HasLaneGeometryStage<Shader, 16>) {
        if (width != LaneWidth::one) {
            return run_on_lanes(width, [&]<int N>() {
                std::array<RebindLanes<In, Lanes<N>>, std::size_t(k)> in;
                for (std::size_t first = 0; first < count; first += std::size_t(N)) {
                    const int lanes = int(std::min<std::size_t>(std::size_t(N), count - first));
                    for (int j = 0; j < k; ++j) {
                        in[std::size_t(j)] = gather_lanes<N, In>(lanes, [&](int lane) -> const In& {
                            return corner(first + std::size_t(lane), j);
                        });
                    }
                    Stream<RebindLanes<Out, Lanes<N>>, G::Stream::topology> stream(emitted + first * stride, stride, lanes,
                                                                                  Shader::max_vertex_count, name);
                    shader.geometry(in, stream);
                    for (int i = 0; i < lanes; ++i) sizes[first + std::size_t(i)] = std::uint32_t(stream.size(i));
                }
            });
        }
    }
    for (std::size_t p = 0; p < count; ++p) {
        std::array<In, std::size_t(k)> primitive;
        for (int j = 0; j < k; ++j) primitive[std::size_t(j)] = corner(p, j);
        typename G::Stream stream(emitted + p * stride, Shader::max_vertex_count, name);
        shader.geometry(primitive, stream);
        sizes[p] = std::uint32_t(stream.size());
    }
}

/// Primitives [first, last) of the assembly, whose vertices the vertex stage shaded into
/// `shaded`: tessellated (hull, patch constants, tessellator, domain) where the shader has those
/// stages, through its geometry stage where it has one, then clipped and set up into `chunk`.
/// `Last` is the output type of the last stage before the rasterizer. `patterns`: the
/// tessellator's patterns, shared by the threads.
template <class Shader, class VOut, class Last>
void run_front_end_chunk(LaneWidth lanes, const Shader& shader, const VOut* shaded, const Assembly& assembly,
                         std::size_t first, std::size_t last, const raster::Viewport& viewport,
                         const raster::GuardBand& band, TessellationCache& patterns, FrontEndScratch& scratch,
                         FrontEndChunk& chunk) {
    constexpr int stride = int(sizeof(Last) / sizeof(float));
    const std::size_t per = std::size_t(assembly.vertices_per_primitive);
    const std::string_view name = shader_name<Shader>();
    // The rasterizer's input: clip, divide, viewport, setup.
    const auto rasterize_primitive = [&](const Last* const* corners, int k, std::uint32_t id) {
        const float* floats[3];
        for (int i = 0; i < k; ++i) floats[i] = reinterpret_cast<const float*>(corners[i]);
        if (k == 3) {
            const float* const triangle[3] = {floats[0], floats[1], floats[2]};
            return clip_and_setup_triangle(triangle, stride, id, viewport, band, scratch.clip, chunk.primitives,
                                           chunk.counters);
        }
        clip_and_setup(std::span<const float* const>(floats, std::size_t(k)), stride, id, viewport, band, scratch.clip,
                       chunk.primitives, chunk.counters);
    };
    // `count` primitives of k vertices, vertex j of primitive p corner(p, j) (a const reference),
    // primitive ID id_of(p): through the geometry stage where the shader has one, a batch at a
    // time, then every primitive emitted, in order; else each primitive as it is.
    const auto geometry_stage = [&](std::size_t count, int k, const auto& corner, const auto& id_of) {
        using T = std::remove_cvref_t<decltype(corner(std::size_t(0), 0))>;
        if constexpr (HasGeometryStage<Shader>) {
            using G = GeometryTypes<Shader>;
            static_assert(std::is_same_v<typename G::Input, T>,
                          "the geometry stage's input must be the previous stage's output type");
            if (k != G::input_vertices) {
                throw std::invalid_argument(std::string(name) + "'s geometry stage takes primitives of " +
                                            std::to_string(G::input_vertices) + " vertices, the draw makes " +
                                            std::to_string(k));
            }
            constexpr std::size_t capacity = G::Stream::capacity_for(Shader::max_vertex_count);
            constexpr std::size_t batch =
                capacity == 0 ? geometry_batch
                              : std::clamp<std::size_t>(geometry_batch_bytes / (capacity * sizeof(Last)), 1, geometry_batch);
            constexpr int out_per = G::Stream::vertices_per_primitive;
            Last* const emitted = scratch_array<Last>(scratch.emitted, batch * capacity);
            std::uint32_t sizes[batch];
            for (std::size_t b = 0; b < count; b += batch) {
                const std::size_t n = std::min(batch, count - b);
                run_geometry_stage(
                    lanes, shader, n, [&](std::size_t p, int j) -> const T& { return corner(b + p, j); }, emitted, sizes);
                if constexpr (out_per == 3 && stride >= 4 && stride <= raster::max_vertex_floats) {
                    // Each emitted vertex clip-tested, projected and snapped once, and the
                    // triangles of consecutive primitives of one id set up together (eight at a
                    // time where no plane cuts them), in their order.
                    auto* const prepared = scratch_array<PreparedVertex>(scratch.prepared, n * capacity);
                    auto* const snapped = scratch_array<raster::SnappedVertex>(scratch.snapped, n * capacity);
                    auto* const order = scratch_array<std::uint32_t>(scratch.emitted_triangles, n * capacity);
                    const float* const floats = reinterpret_cast<const float*>(emitted);
                    for (std::size_t p = 0; p < n;) {
                        const std::uint32_t id = id_of(b + p);
                        std::size_t used = 0;
                        for (; p < n && id_of(b + p) == id; ++p) {
                            const std::size_t whole = sizes[p] - sizes[p] % 3;
                            for (std::size_t v = p * capacity; v < p * capacity + whole; ++v) {
                                prepared[v] = prepare_vertex(floats + v * std::size_t(stride), viewport, band);
                                snapped[v] = raster::snap_vertex(prepared[v].screen);
                                order[used++] = std::uint32_t(v);
                            }
                            chunk.geometry_out += whole / 3;
                        }
                        set_up_prepared_triangles(std::span<const std::uint32_t>(order, used), floats, stride, prepared,
                                                  std::span<const raster::SnappedVertex>(snapped, n * capacity), id,
                                                  viewport, band, scratch.clip, chunk.primitives, chunk.counters);
                    }
                    continue;
                }
                for (std::size_t p = 0; p < n; ++p) {
                    const Last* const list = emitted + p * capacity;
                    for (std::size_t v = 0; v + out_per <= sizes[p]; v += out_per) {
                        const Last* out[3] = {&list[v], &list[v + (out_per > 1 ? 1 : 0)], &list[v + (out_per > 2 ? 2 : 0)]};
                        rasterize_primitive(out, out_per, id_of(b + p));
                        ++chunk.geometry_out;
                    }
                }
            }
        } else {
            for (std::size_t p = 0; p < count; ++p) {
                const T* corners[3];
                for (int j = 0; j < k; ++j) corners[j] = &corner(p, j);
                rasterize_primitive(corners, k, id_of(p));
            }
        }
    };

    if constexpr (HasTessellation<Shader, VOut>) {
        using TT = TessellationTypes<Shader, VOut>;
        using DOut = typename TT::DomainOut;
        const auto control_point = [&](std::size_t p, int i) -> const VOut& {
            return shaded[assembly.primitives[p * per + std::size_t(i)]];
        };
        // The chunk's hull stage first (control points and patch constants), N patches a call.
        auto* const all_outputs = scratch_array<typename TT::Output>(scratch.hull_out, last - first);
        auto* const all_constants = scratch_array<typename TT::Constants>(scratch.constants, last - first);
        run_hull_stage<Shader, VOut>(
            lanes, shader, last - first, [&](std::size_t p, int i) -> const VOut& { return control_point(first + p, i); },
            all_outputs, all_constants);
        for (std::size_t p = first; p < last; ++p) {
            const typename TT::Output& out = all_outputs[p - first];
            const auto& constants = all_constants[p - first];
            const std::span<const float> edges(constants.edges);
            std::span<const float> inside;
            if constexpr (requires { constants.inside; }) inside = std::span<const float>(constants.inside);
            const TessellatorOutput& tessellated = patterns.tessellate(
                Shader::tessellation_domain, Shader::partitioning, Shader::output_topology, edges, inside,
                scratch.tessellated);
            if (tessellated.culled) {
                ++chunk.patches_culled;
                continue;
            }
            const auto& points = tessellated.points;
            DOut* domain_out = scratch_array<DOut>(scratch.domain_out, points.size());
            run_domain_stage<Shader, VOut>(lanes, shader, constants, out, std::span<const glm::vec3>(points), domain_out);
            chunk.domain_points += points.size();
            const auto& indices = tessellated.indices;
            const int k = int(indices_per_primitive(Shader::output_topology));
            if constexpr (!HasGeometryStage<Shader> && std::is_same_v<DOut, Last>) {
                if (k == 3 && stride >= 4 && stride <= raster::max_vertex_floats) {
                    // Each domain point clip-tested, projected and snapped once for the triangles
                    // sharing it.
                    PreparedVertex* prepared = scratch_array<PreparedVertex>(scratch.prepared, points.size());
                    auto* snapped = scratch_array<raster::SnappedVertex>(scratch.snapped, points.size());
                    for (std::size_t i = 0; i < points.size(); ++i) {
                        prepared[i] = prepare_vertex(reinterpret_cast<const float*>(&domain_out[i]), viewport, band);
                        snapped[i] = raster::snap_vertex(prepared[i].screen);
                    }
                    set_up_prepared_triangles(
                        std::span<const std::uint32_t>(indices.data(), indices.size() - indices.size() % 3),
                        reinterpret_cast<const float*>(domain_out), stride, prepared,
                        std::span<const raster::SnappedVertex>(snapped, points.size()), std::uint32_t(p), viewport,
                        band, scratch.clip, chunk.primitives, chunk.counters);
                    continue;
                }
            }
            geometry_stage(
                indices.size() / std::size_t(k), k,
                [&](std::size_t t, int j) -> const DOut& { return domain_out[indices[t * std::size_t(k) + std::size_t(j)]]; },
                [&](std::size_t) { return std::uint32_t(p); });
        }
    } else {
        geometry_stage(
            last - first, int(per),
            [&](std::size_t q, int j) -> const VOut& { return shaded[assembly.primitives[(first + q) * per + std::size_t(j)]]; },
            [&](std::size_t q) { return std::uint32_t(first + q); });
    }
}

}  // namespace tessera::pipeline
