// Front-end stages alone, one thread, rates as items_per_second:
// - BM_DomainStage: domain points per second of the terrain's domain stage over one patch's
//   points (a patch of the 100 x 100 grid under the default camera, all factors `factor`): the
//   scene pass's TessellationQuadShader::domain (range(0) = 0; displaced surface point, world
//   position, light 0's clip position) and the depth passes' DepthShader::domain (1), through
//   pipeline::run_domain_stage on one lane (lanes:1) or the native width (lanes:0);
// - BM_HullStage: patches per second of the terrain's hull stage (the control points passed
//   through; the patch-constant stage's frustum test, five heightmap reads, distance factors)
//   over all of the grid's 100 x 100 patches under the default camera, through
//   pipeline::run_hull_stage on one lane (lanes:1) or the native width (lanes:0);
// - BM_GeometryStage: primitives per second of a geometry stage through
//   pipeline::run_geometry_stage, 64 at a time as the front end runs it: the snow's
//   (GeometryShader, snow:1; a billboard per point of the canonical 10,000) or the terrain's
//   (TessellationQuadShader, snow:0; the plane's frame on 64k triangles), lanes as above;
// - BM_TriangleSetup: triangle setups per second, raster::SetupBuffer::add_triangle (facing,
//   fixed-point edge functions, bounds, interpolation planes) for 100k small screen triangles
//   carrying `attributes` floats each (0: the shadow pass; 18: the terrain's pixel input);
// - BM_TriangleSetupBatch: the same through raster::SetupBuffer::add_triangles, eight at a time;
// - BM_ClipAndSetup: the same triangles from clip space through pipeline::clip_and_setup
//   (clip tests, divide by w, viewport, setup; prepared:0), or through
//   pipeline::clip_and_setup_triangle (prepared:1), as the front end runs a triangle one at a time;
// - BM_Binning: set-up primitives per second sorted into the default tiles (raster::TileBins).
// Release builds only.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "pipeline/front_end.hpp"
#include "pipeline/tessellator.hpp"
#include "pipeline/texture.hpp"
#include "raster/clipper.hpp"
#include "raster/setup_buffer.hpp"
#include "raster/tile_bins.hpp"
#include "scene/assets.hpp"
#include "scene/camera.hpp"
#include "scene/lights.hpp"
#include "scene/meshes.hpp"
#include "shaders_cpp/depth_shader.hpp"
#include "shaders_cpp/geometry_shader.hpp"
#include "shaders_cpp/tessellation_quad_shader.hpp"

using namespace tessera;

namespace {

constexpr int width = 1280, height = 720;

/// One patch's domain points through the domain stage, all factors `factor`, on one lane
/// (range(2) = 1) or the native width (0).
/// The canonical heightmap, as the frame's passes read it.
pipeline::Texture2D canonical_heightmap() {
    const scene::Assets assets = scene::generate_assets();
    return pipeline::Texture2D(std::span<const std::uint8_t>(assets.heightmap.pixels), assets.heightmap.width,
                               assets.heightmap.height, 1);
}

/// A terrain shader as the scene pass sets it up: the default camera, `heightmap` (which must
/// outlive it); validated.
template <class Shader>
void view_terrain(Shader& shader, const pipeline::Texture2D& heightmap) {
    const scene::Camera camera;
    shader.matrices.view = camera.view();
    shader.matrices.projection = camera.projection();
    shader.tessellation.camera_position = camera.position();
    shader.heightmap.texture = heightmap;
    shader.validate();
}

template <class Shader>
void domain_stage(benchmark::State& st, Shader& shader, float factor) {
    const pipeline::Texture2D heightmap = canonical_heightmap();
    view_terrain(shader, heightmap);
    // The patch in the middle of the grid.
    const scene::Mesh patches = scene::terrain_patches();
    const std::size_t patch = std::size_t(scene::terrain_patches_per_side / 2 * scene::terrain_patches_per_side +
                                          scene::terrain_patches_per_side / 2);
    typename Shader::InputPatch in;
    for (int i = 0; i < 4; ++i) in[std::size_t(i)] = shader.vertex(patches.vertices[patches.indices[patch * 4 + std::size_t(i)]]);
    typename Shader::OutputPatch out;
    for (int i = 0; i < 4; ++i) out[std::size_t(i)] = shader.hull(in, i);
    shaders::TessellationFactors factors{};
    for (float& e : factors.edges) e = factor;
    for (float& e : factors.inside) e = factor;
    pipeline::TessellatorOutput tessellated;
    pipeline::tessellate(Shader::tessellation_domain, Shader::partitioning, Shader::output_topology, factors.edges,
                         factors.inside, tessellated);
    using DomainOut = decltype(shader.domain(factors, glm::vec2(0.0f), out));
    using VOut = std::remove_cvref_t<decltype(in[0])>;
    std::vector<DomainOut> results(tessellated.points.size());
    const pipeline::LaneWidth lanes = st.range(2) == 1 ? pipeline::LaneWidth::one : pipeline::native_lane_width();
    for (auto _ : st) {
        pipeline::run_domain_stage<Shader, VOut>(lanes, shader, factors, out,
                                                 std::span<const glm::vec3>(tessellated.points), results.data());
        benchmark::DoNotOptimize(results.data());
        benchmark::ClobberMemory();
    }
    st.SetItemsProcessed(std::int64_t(st.iterations()) * std::int64_t(tessellated.points.size()));
    st.counters["points/patch"] = double(tessellated.points.size());
    st.counters["lanes"] = double(int(lanes));
}

/// args: shader (0 TessellationQuadShader, 1 DepthShader), factor, lanes (1 one lane, 0 native).
void BM_DomainStage(benchmark::State& st) {
    const float factor = float(st.range(1));
    if (st.range(0) == 0) {
        shaders::TessellationQuadShader terrain;
        const scene::DirectionalLight light;
        terrain.light_matrices = {scene::light_view(light), scene::light_projection()};
        domain_stage(st, terrain, factor);
    } else {
        shaders::DepthShader depth;
        domain_stage(st, depth, factor);
    }
}
BENCHMARK(BM_DomainStage)
    ->ArgsProduct({{0, 1}, {2, 16, 64}, {1, 0}})
    ->ArgNames({"depth_shader", "factor", "lanes"});

/// args: lanes (1 one lane, 0 native).
void BM_HullStage(benchmark::State& st) {
    const pipeline::Texture2D heightmap = canonical_heightmap();
    shaders::TessellationQuadShader terrain;
    view_terrain(terrain, heightmap);
    const scene::Mesh patches = scene::terrain_patches();
    std::vector<shaders::VertexIn> shaded;
    for (const scene::MeshVertex& v : patches.vertices) shaded.push_back(terrain.vertex(v));
    const std::size_t count = patches.indices.size() / 4;
    std::vector<shaders::TessellationFactors> factors(count);
    std::vector<shaders::TerrainTessellation::OutputPatch> outputs(count);
    const pipeline::LaneWidth lanes = st.range(0) == 1 ? pipeline::LaneWidth::one : pipeline::native_lane_width();
    for (auto _ : st) {
        pipeline::run_hull_stage<shaders::TessellationQuadShader, shaders::VertexIn>(
            lanes, terrain, count,
            [&](std::size_t p, int i) -> const shaders::VertexIn& { return shaded[patches.indices[p * 4 + std::size_t(i)]]; },
            outputs.data(), factors.data());
        benchmark::DoNotOptimize(factors.data());
        benchmark::DoNotOptimize(outputs.data());
        benchmark::ClobberMemory();
    }
    st.SetItemsProcessed(std::int64_t(st.iterations()) * std::int64_t(count));
    st.counters["culled"] = double(std::count_if(factors.begin(), factors.end(),
                                                 [](const shaders::TessellationFactors& f) { return f.edges[0] == 0.0f; }));
    st.counters["lanes"] = double(int(lanes));
}
BENCHMARK(BM_HullStage)->Arg(1)->Arg(0)->ArgNames({"lanes"});

/// `count` primitives of `shader`'s geometry stage, vertex j of primitive p at
/// inputs[p * K + j], through run_geometry_stage 64 at a time; items: primitives.
template <class Shader>
void geometry_stage(benchmark::State& st, const Shader& shader,
                    const std::vector<typename pipeline::GeometryTypes<Shader>::Input>& inputs) {
    using G = pipeline::GeometryTypes<Shader>;
    constexpr std::size_t k = std::size_t(G::input_vertices);
    constexpr std::size_t capacity = G::Stream::capacity_for(Shader::max_vertex_count);
    const std::size_t count = inputs.size() / k;
    std::vector<typename G::Out> emitted(pipeline::geometry_batch * capacity);
    std::vector<std::uint32_t> sizes(pipeline::geometry_batch);
    const pipeline::LaneWidth lanes = st.range(1) == 1 ? pipeline::LaneWidth::one : pipeline::native_lane_width();
    std::uint64_t vertices = 0;
    for (auto _ : st) {
        for (std::size_t b = 0; b < count; b += pipeline::geometry_batch) {
            const std::size_t n = std::min(pipeline::geometry_batch, count - b);
            pipeline::run_geometry_stage(
                lanes, shader, n,
                [&](std::size_t p, int j) -> const typename G::Input& { return inputs[(b + p) * k + std::size_t(j)]; },
                emitted.data(), sizes.data());
            vertices += sizes[0];
            benchmark::DoNotOptimize(emitted.data());
            benchmark::ClobberMemory();
        }
    }
    st.SetItemsProcessed(std::int64_t(st.iterations()) * std::int64_t(count));
    benchmark::DoNotOptimize(vertices);
    st.counters["lanes"] = double(int(lanes));
}

/// args: snow (1 the GeometryShader, 0 the TessellationQuadShader), lanes (1 one lane, 0 native).
void BM_GeometryStage(benchmark::State& st) {
    const scene::Camera camera;
    if (st.range(0) == 1) {
        shaders::GeometryShader snow;
        snow.matrices.view = camera.view();
        snow.matrices.projection = camera.projection();
        snow.camera.camera_position = camera.position();
        const scene::Mesh points = scene::snow_mesh(0.0f);
        std::vector<shaders::VertexIn> inputs;
        for (const scene::MeshVertex& v : points.vertices) inputs.push_back(snow.vertex(v));
        geometry_stage(st, snow, inputs);
    } else {
        shaders::TessellationQuadShader terrain;
        terrain.matrices.view = camera.view();
        terrain.matrices.projection = camera.projection();
        std::vector<shaders::TessellationQuadShader::DomainOut> inputs(3 * 65536);
        for (std::size_t i = 0; i < inputs.size(); ++i) {
            const float x = float(i % 301) * 0.1f, z = float(i % 257) * 0.1f;
            inputs[i] = {glm::vec4(x, 0.5f, z, 1.0f), glm::vec2(x, z) * 0.01f, glm::vec3(0, 1, 0),
                         glm::vec3(x, 0.5f, z), glm::vec4(x, z, 0.5f, 1.0f)};
        }
        geometry_stage(st, terrain, inputs);
    }
}
BENCHMARK(BM_GeometryStage)->ArgsProduct({{1, 0}, {1, 0}})->ArgNames({"snow", "lanes"});

/// 100k right triangles with legs of 4.5 pixels (about 10 pixels each) on a grid over the
/// screen, clockwise (front-facing), in clip space (w = 1), each vertex followed by
/// `attributes` floats.
std::vector<float> small_triangles(int count, int attributes) {
    std::vector<float> v;
    const int columns = 260, stride = 4 + attributes;
    v.reserve(std::size_t(count) * 3 * std::size_t(stride));
    for (int i = 0; i < count; ++i) {
        const float x = 4.8f * float(i % columns) + 0.3f, y = 4.8f * float((i / columns) % 148) + 0.2f;
        const auto vertex = [&](float px, float py) {
            v.insert(v.end(), {px / (0.5f * width) - 1.0f, 1.0f - py / (0.5f * height), 0.5f, 1.0f});
            for (int a = 0; a < attributes; ++a) v.push_back(float(a) * 0.25f + px * 0.001f);
        };
        vertex(x, y);
        vertex(x + 4.5f, y);
        vertex(x, y + 4.5f);
    }
    return v;
}

constexpr int triangle_count = 100000;

struct SetupInput {
    int attributes;
    int stride;
    std::vector<float> clip;  ///< the triangles in clip space
    raster::Viewport viewport = pipeline::full_viewport(width, height);
    raster::RasterizerState state;
    raster::Rect target{0, 0, width, height};
    explicit SetupInput(int a) : attributes(a), stride(4 + a), clip(small_triangles(triangle_count, a)) {
        state.cull = raster::CullMode::Back;
    }
    const float* vertex(int triangle, int k) const {
        return clip.data() + (std::size_t(triangle) * 3 + std::size_t(k)) * std::size_t(stride);
    }
    /// Every triangle through clip_and_setup into `buffer` (`prepared`: through
    /// clip_and_setup_triangle, as the front end runs a triangle now).
    void clip_and_setup_all(raster::ClipBuffer& scratch, raster::SetupBuffer& buffer, bool prepared) const {
        const raster::GuardBand band = raster::guard_band(viewport);
        pipeline::FrontEndCounters counters;
        buffer.reset(attributes, target, state);
        for (int t = 0; t < triangle_count; ++t) {
            const float* const v[3] = {vertex(t, 0), vertex(t, 1), vertex(t, 2)};
            if (prepared) {
                pipeline::clip_and_setup_triangle(v, stride, std::uint32_t(t), viewport, band, scratch, buffer, counters);
            } else {
                pipeline::clip_and_setup(v, stride, std::uint32_t(t), viewport, band, scratch, buffer, counters);
            }
        }
    }
};

/// Times run(), which sets up the triangle_count triangles into `buffer`, after a warm-up run
/// that brings the buffer to its steady size.
template <class Run>
void time_setup(benchmark::State& st, const raster::SetupBuffer& buffer, const Run& run) {
    run();  // warm-up: the buffer at its steady size
    for (auto _ : st) {
        run();
        benchmark::DoNotOptimize(buffer.primitives().data());
    }
    st.SetItemsProcessed(std::int64_t(st.iterations()) * triangle_count);
    st.counters["set_up"] = double(buffer.stats().triangles);
}

/// The triangles projected to the screen, three vertices each.
std::vector<raster::ScreenVertex> screen_vertices(const SetupInput& in) {
    std::vector<raster::ScreenVertex> screen(std::size_t(triangle_count) * 3);
    for (int t = 0; t < triangle_count; ++t) {
        for (int k = 0; k < 3; ++k) screen[std::size_t(t * 3 + k)] = pipeline::project(in.vertex(t, k), in.viewport);
    }
    return screen;
}

/// args: attributes.
void BM_TriangleSetup(benchmark::State& st) {
    const SetupInput in(int(st.range(0)));
    const std::vector<raster::ScreenVertex> screen = screen_vertices(in);
    raster::SetupBuffer buffer;
    const auto run = [&] {
        buffer.reset(in.attributes, in.target, in.state);
        for (int t = 0; t < triangle_count; ++t) {
            const raster::ScreenVertex v[3] = {screen[std::size_t(t * 3)], screen[std::size_t(t * 3 + 1)],
                                               screen[std::size_t(t * 3 + 2)]};
            const float* const a[3] = {in.vertex(t, 0) + 4, in.vertex(t, 1) + 4, in.vertex(t, 2) + 4};
            buffer.add_triangle(v, a, std::uint32_t(t));
        }
    };
    time_setup(st, buffer, run);
}
BENCHMARK(BM_TriangleSetup)->Arg(0)->Arg(18)->ArgName("attributes")->Unit(benchmark::kMillisecond);

/// BM_TriangleSetup's triangles through SetupBuffer::add_triangles, eight at a time, as the front
/// end sets up a patch's unclipped triangles: 128 triangles a patch, whose vertices are snapped
/// in the loop (each triangle has its own three here, where a patch's triangles share theirs).
/// args: attributes.
void BM_TriangleSetupBatch(benchmark::State& st) {
    const SetupInput in(int(st.range(0)));
    const std::vector<raster::ScreenVertex> screen = screen_vertices(in);
    constexpr std::size_t per_patch = 128;
    std::vector<std::uint32_t> indices(3 * per_patch);
    for (std::size_t i = 0; i < indices.size(); ++i) indices[i] = std::uint32_t(i);
    std::vector<raster::SnappedVertex> snapped(indices.size());
    raster::SetupBuffer buffer;
    const auto run = [&] {
        buffer.reset(in.attributes, in.target, in.state);
        for (std::size_t first = 0; first < std::size_t(triangle_count); first += per_patch) {
            const std::size_t count = std::min(per_patch, std::size_t(triangle_count) - first);
            for (std::size_t i = 0; i < 3 * count; ++i) snapped[i] = raster::snap_vertex(screen[3 * first + i]);
            buffer.add_triangles(snapped, std::span<const std::uint32_t>(indices.data(), 3 * count),
                                 in.vertex(int(first), 0) + 4, std::size_t(in.stride), std::uint32_t(first));
        }
    };
    time_setup(st, buffer, run);
}
BENCHMARK(BM_TriangleSetupBatch)->Arg(0)->Arg(18)->ArgName("attributes")->Unit(benchmark::kMillisecond);

/// args: attributes, prepared (0 clip_and_setup, 1 clip_and_setup_triangle).
void BM_ClipAndSetup(benchmark::State& st) {
    const SetupInput in(int(st.range(0)));
    raster::ClipBuffer scratch;
    raster::SetupBuffer buffer;
    time_setup(st, buffer, [&] { in.clip_and_setup_all(scratch, buffer, st.range(1) == 1); });
}
BENCHMARK(BM_ClipAndSetup)
    ->ArgsProduct({{0, 18}, {0, 1}})
    ->ArgNames({"attributes", "prepared"})
    ->Unit(benchmark::kMillisecond);

void BM_Binning(benchmark::State& st) {
    const SetupInput in(0);
    raster::ClipBuffer scratch;
    raster::SetupBuffer buffer;
    in.clip_and_setup_all(scratch, buffer, false);
    raster::TileBins bins;
    bins.bin(buffer, width, height);  // warm-up: the bins at their steady size
    for (auto _ : st) {
        bins.bin(buffer, width, height);
        benchmark::DoNotOptimize(bins.tile(0).data());
    }
    st.SetItemsProcessed(std::int64_t(st.iterations()) * std::int64_t(buffer.primitives().size()));
}
BENCHMARK(BM_Binning)->Unit(benchmark::kMillisecond);

}  // namespace
