// Pixel-shader rates of the seed's shaders on a full 1280 x 720 target (one full-screen draw per
// iteration), at 1 and 2 threads (the benchmark's argument): the terrain's pixel shader
// (TessellationQuadShader: two trilinear samples, normal mapping, one light, the shadow-map
// compare), the LightShader's (two lights with the specular term) and the blurs' (9 taps).
//
// BM_PixelStage/<shader>/lanes:L: every shader of shaders_cpp/ (the nine of the seed, and the
// GeometryDepthShader) on the same full-screen workload at 1 thread, with the one-lane pixel
// stage (lanes:1) and the native width (lanes:N; shaders without a lane stage run one lane
// there too): pixels per second as items_per_second. Shaders whose earlier stages are not a
// vertex stage (tessellated, or with a geometry stage) get their pixel input from a full-screen
// quad through ScreenPixels, which forwards the pixel stage in both forms.
// Release builds only.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "allocation_counter.hpp"
#include "bench_targets.hpp"
#include "pipeline/pipeline.hpp"
#include "pipeline/texture.hpp"
#include "scene/assets.hpp"
#include "scene/camera.hpp"
#include "scene/lights.hpp"
#include "scene/meshes.hpp"
#include "shaders_cpp/depth_blur_shader.hpp"
#include "shaders_cpp/depth_shader.hpp"
#include "shaders_cpp/geometry_shader.hpp"
#include "shaders_cpp/horizontal_blur_shader.hpp"
#include "shaders_cpp/light_shader.hpp"
#include "shaders_cpp/shadow_shader.hpp"
#include "shaders_cpp/tessellation_quad_shader.hpp"
#include "shaders_cpp/texture_shader.hpp"
#include "shaders_cpp/vertical_blur_shader.hpp"

using namespace tessera;

namespace {

constexpr int width = 1280, height = 720;

pipeline::Texture2D texture_of(const scene::Image8& image) {
    pipeline::Texture2D t(std::span<const std::uint8_t>(image.pixels), image.width, image.height, image.channels);
    t.generate_mips();
    return t;
}

struct Frame : bench::BenchTargets {
    scene::Mesh quad = scene::fullscreen_quad(width, height);
    explicit Frame(int threads, int lanes = 0)
        : BenchTargets(width, height, raster::Format::R32G32B32A32_FLOAT, threads, lanes) {}
    template <class Shader>
    pipeline::DrawStats draw(const Shader& shader) {
        depth.clear(glm::vec4(1.0f));
        return renderer.draw(shader, std::span<const scene::MeshVertex>(quad.vertices),
                             pipeline::IndexBuffer(std::span<const std::uint32_t>(quad.indices)),
                             pipeline::DrawArgs{6, 0, 0}, state, targets);
    }
};

/// Reports the pixel rate and the allocations of a steady-state iteration.
template <class Run>
void measure(benchmark::State& st, Run&& run) {
    std::uint64_t pixels = 0, allocations = 0;
    run();  // warm-up: arenas reach their steady size
    for (auto _ : st) {
        const std::uint64_t before = bench::allocation_count();
        const pipeline::DrawStats s = run();
        allocations += bench::allocation_count() - before;
        pixels += s.pixels_shaded;
    }
    st.counters["Mpixels/s"] = benchmark::Counter(double(pixels) / 1e6, benchmark::Counter::kIsRate);
    st.SetItemsProcessed(std::int64_t(pixels));
    st.counters["allocs/iter"] = benchmark::Counter(double(allocations), benchmark::Counter::kAvgIterations);
}

/// The clip position of a fullscreen_quad vertex (pixel units, centred) at depth 0.5.
glm::vec4 screen_clip(const scene::MeshVertex& v) {
    return {v.position.x / (0.5f * width), v.position.y / (0.5f * height), 0.5f, 1.0f};
}

/// A shader's pixel stage over the whole screen: `make` gives its pixel input per vertex of the
/// full-screen quad, as its earlier stages would; the pixel stage is the shader's, one lane and
/// (where it has one) on lanes.
template <class Shader, class PixelIn, class Make>
struct ScreenPixels {
    const Shader* shader;
    Make make;
    PixelIn vertex(const scene::MeshVertex& v) const { return make(v); }
    template <class P>
    auto pixel(const P& in) const -> decltype(shader->pixel(in)) {
        return shader->pixel(in);
    }
    template <class P>
    auto pixel(const P& in, const pipeline::PixelContext<P>& quad) const -> decltype(shader->pixel(in, quad)) {
        return shader->pixel(in, quad);
    }
};
template <class PixelIn, class Shader, class Make>
ScreenPixels<Shader, PixelIn, Make> screen_pixels(const Shader& shader, Make make) {
    return {&shader, make};
}

/// The terrain's pixel stage: the vertices carry what the geometry stage would, for the plane
/// seen from above (uv 0..1 across the screen as across the 100-unit terrain, a gently tilted
/// tangent frame, Position3D and light 0's clip position); pcf: the 2 x 2 shadow filter.
void terrain_pixels(benchmark::State& st, Frame& f, bool pcf) {
    const scene::Assets assets = scene::generate_assets();
    const pipeline::Texture2D normal_map = texture_of(assets.normalmap), colour = texture_of(assets.terrain);
    raster::Surface shadow_map(scene::shadow_map_size, scene::shadow_map_size, raster::Format::D32_FLOAT);
    shadow_map.clear(glm::vec4(1.0f));
    const scene::DirectionalLight light;
    shaders::TessellationQuadShader terrain;
    terrain.normal_map = normal_map;
    terrain.texture = colour;
    terrain.light = {light.ambient, light.diffuse, glm::vec3(0.0f), light.direction};
    terrain.light_matrices = {scene::light_view(light), scene::light_projection()};
    terrain.shadow.depth = shadow_map;
    if (pcf) terrain.shadow.sampler = shaders::shadow_pcf_sampler();
    terrain.validate();
    const auto shader = screen_pixels<shaders::TessellationQuadShader::PixelIn>(terrain, [&terrain](const scene::MeshVertex& v) {
        const glm::vec3 world(v.tex.x * 100.0f - 50.0f, 2.0f, v.tex.y * 100.0f - 50.0f);
        const glm::vec3 n = glm::normalize(glm::vec3(0.2f, 1.0f, 0.1f));
        const glm::vec3 b = glm::normalize(glm::cross(glm::vec3(1, 0, 0), n));
        return shaders::TessellationQuadShader::PixelIn{screen_clip(v), v.tex, n, glm::cross(n, b), b, world,
                                                        shaders::to_light_clip(terrain.light_matrices, glm::vec4(world, 1.0f))};
    });
    measure(st, [&] { return f.draw(shader); });
}

void BM_TerrainPixelShader(benchmark::State& st) {
    Frame f(int(st.range(0)));
    terrain_pixels(st, f, st.range(1) != 0);
}
BENCHMARK(BM_TerrainPixelShader)
    ->ArgsProduct({{1, 2}, {0, 1}})
    ->ArgNames({"threads", "pcf"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

/// The whole terrain draw of the scene pass from docs/scene.md's default camera: 100 x 100 patches
/// through hull (with frustum culling), tessellator, domain, geometry and pixel stages.
void BM_TerrainDraw(benchmark::State& st) {
    Frame f(int(st.range(0)));
    const scene::Assets assets = scene::generate_assets();
    const pipeline::Texture2D heightmap(std::span<const std::uint8_t>(assets.heightmap.pixels), assets.heightmap.width,
                                        assets.heightmap.height, 1);
    const pipeline::Texture2D normal_map = texture_of(assets.normalmap), colour = texture_of(assets.terrain);
    raster::Surface shadow_map(scene::shadow_map_size, scene::shadow_map_size, raster::Format::D32_FLOAT);
    shadow_map.clear(glm::vec4(1.0f));
    const scene::Camera camera;
    const scene::DirectionalLight light;
    shaders::TessellationQuadShader terrain;
    terrain.matrices.view = camera.view();
    terrain.matrices.projection = camera.projection();
    terrain.tessellation.camera_position = camera.position();
    terrain.heightmap.texture = heightmap;
    terrain.normal_map = normal_map;
    terrain.texture = colour;
    terrain.light = {light.ambient, light.diffuse, glm::vec3(0.0f), light.direction};
    terrain.light_matrices = {scene::light_view(light), scene::light_projection()};
    terrain.shadow.depth = shadow_map;
    terrain.validate();
    const scene::Mesh patches = scene::terrain_patches();
    pipeline::PipelineState state = f.state;
    state.topology = pipeline::PrimitiveTopology::patch_list(4);
    state.rasterizer.cull = raster::CullMode::Back;
    std::uint64_t patches_culled = 0, triangles = 0;
    measure(st, [&] {
        f.depth.clear(glm::vec4(1.0f));
        const pipeline::DrawStats s = f.renderer.draw(terrain, std::span<const scene::MeshVertex>(patches.vertices),
                                                      pipeline::IndexBuffer(std::span<const std::uint32_t>(patches.indices)),
                                                      pipeline::DrawArgs{std::uint32_t(patches.indices.size()), 0, 0},
                                                      state, f.targets);
        patches_culled = s.patches_culled;
        triangles = s.geometry_out;
        return s;
    });
    st.counters["patches_culled"] = double(patches_culled);
    st.counters["triangles"] = double(triangles);
}
BENCHMARK(BM_TerrainDraw)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

/// A 1 x 1 white RGBA8 texture (the objects' texture in the frame).
raster::Surface white_texture() {
    raster::Surface s(1, 1, raster::Format::R8G8B8A8_UNORM);
    s.clear(glm::vec4(1.0f));
    return s;
}

void light_pixels(benchmark::State& st, Frame& f) {
    const raster::Surface white = white_texture();
    const scene::DirectionalLight light0;
    const scene::PointLight light1;
    shaders::LightShader shader;
    shader.matrices.projection = scene::orthographic_pixels(width, height);
    // The quad in the plane z = 0, facing -z; the lights in front of it, both reaching every pixel.
    shader.camera.camera_position = glm::vec3(0.0f, 0.0f, -800.0f);
    shader.lights.ambient_colour = {light0.ambient, light1.ambient};
    shader.lights.diffuse_colour = {light0.diffuse, light1.diffuse};
    shader.lights.light_direction = {glm::normalize(glm::vec3(0.3f, -0.2f, 1.0f)), glm::vec3(0.0f)};
    shader.lights.light_position = {glm::vec3(0.0f), glm::vec3(100.0f, 50.0f, -300.0f)};
    shader.lights.range[1] = 2000.0f;  // light 0 is directional: no range
    shader.lights.attenuation = {glm::vec3(1, 0, 0), light1.attenuation};
    shader.texture = white;
    shader.validate();
    measure(st, [&] { return f.draw(shader); });
}

void BM_LightPixelShader(benchmark::State& st) {
    Frame f(int(st.range(0)));
    light_pixels(st, f);
}
BENCHMARK(BM_LightPixelShader)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

/// A render texture of the frame's size with varied colours.
raster::Surface scene_texture() {
    raster::Surface s(width, height, raster::Format::R32G32B32A32_FLOAT);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x)
            s.store(x, y, glm::vec4(float(x % 17) / 16.0f, float(y % 13) / 12.0f, float((x + y) % 7) / 6.0f, 1.0f));
    return s;
}

/// The scene texture and a depth map that is far everywhere (every pixel blurs: the blur's slow
/// path).
template <class Blur>
void blur_pixels(benchmark::State& st, Frame& f) {
    const raster::Surface scene = scene_texture();
    raster::Surface depth_map(width, height, raster::Format::R32_FLOAT);
    depth_map.clear(glm::vec4(1.0f));
    Blur shader;
    shader.matrices.projection = scene::orthographic_pixels(width, height);
    shader.screen.screen_size = float(Blur::direction == shaders::BlurDirection::Horizontal ? width : height);
    shader.texture = scene;
    shader.depth_map = depth_map;
    shader.validate();
    measure(st, [&] { return f.draw(shader); });
}

template <class Blur>
void blur_benchmark(benchmark::State& st) {
    Frame f(int(st.range(0)));
    blur_pixels<Blur>(st, f);
}

void BM_HorizontalBlurPixelShader(benchmark::State& st) { blur_benchmark<shaders::HorizontalBlurShader>(st); }
BENCHMARK(BM_HorizontalBlurPixelShader)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_VerticalBlurPixelShader(benchmark::State& st) { blur_benchmark<shaders::VerticalBlurShader>(st); }
BENCHMARK(BM_VerticalBlurPixelShader)->Arg(1)->Arg(2)->ArgName("threads")->Unit(benchmark::kMillisecond)->UseRealTime();

/// The quad's own vertex stage for shaders that draw it as they are (orthographic pixels).
shaders::MatrixBuffer quad_matrices() { return {glm::mat4(1.0f), glm::mat4(1.0f), scene::orthographic_pixels(width, height)}; }

void depth_pixels(benchmark::State& st, Frame& f) {
    const shaders::DepthShader depth;
    const auto shader = screen_pixels<shaders::DepthShader::PixelIn>(depth, [](const scene::MeshVertex& v) {
        return shaders::DepthShader::PixelIn{screen_clip(v), screen_clip(v)};
    });
    measure(st, [&] { return f.draw(shader); });
}

void depth_blur_pixels(benchmark::State& st, Frame& f) {
    shaders::DepthBlurShader shader;
    shader.matrices = quad_matrices();
    shader.validate();
    measure(st, [&] { return f.draw(shader); });
}

/// The snowflake (trilinear, clamp, alpha clip) stretched over the screen: magnified, about half
/// of its pixels discarded. depth: the depth pass's GeometryDepthShader.
template <class Shader>
void snow_pixels(benchmark::State& st, Frame& f) {
    const scene::Assets assets = scene::generate_assets();
    const pipeline::Texture2D snowflake = texture_of(assets.snowflake);
    Shader snow;
    snow.texture = snowflake;
    snow.validate();
    const auto shader = screen_pixels<typename Shader::PixelIn>(snow, [](const scene::MeshVertex& v) {
        return typename Shader::PixelIn{screen_clip(v), v.tex, screen_clip(v)};
    });
    measure(st, [&] { return f.draw(shader); });
}

void texture_pixels(benchmark::State& st, Frame& f) {
    const raster::Surface scene = scene_texture();
    shaders::TextureShader shader;
    shader.matrices = quad_matrices();
    shader.texture = scene;
    shader.validate();
    measure(st, [&] { return f.draw(shader); });
}

/// The cube's shader over the screen: the quad laid on the terrain's plane (world y = 2, facing
/// up, 100 units across) with the view undoing that, so that it still fills the screen, lit by
/// light 0 through a shadow map that is far everywhere (every pixel inside the light's frustum
/// compares and is lit).
void shadow_pixels(benchmark::State& st, Frame& f) {
    const raster::Surface white = white_texture();
    raster::Surface shadow_map(scene::shadow_map_size, scene::shadow_map_size, raster::Format::D32_FLOAT);
    shadow_map.clear(glm::vec4(1.0f));
    const scene::DirectionalLight light;
    shaders::ShadowShader shader;
    glm::mat4 world(0.0f);
    world[0] = glm::vec4(100.0f / float(width), 0.0f, 0.0f, 0.0f);
    world[1] = glm::vec4(0.0f, 0.0f, 100.0f / float(height), 0.0f);
    world[2] = glm::vec4(0.0f, -1.0f, 0.0f, 0.0f);
    world[3] = glm::vec4(0.0f, 2.0f, 0.0f, 1.0f);
    shader.matrices = {world, glm::inverse(world), scene::orthographic_pixels(width, height)};
    shader.light_matrices = {scene::light_view(light), scene::light_projection()};
    shader.light.ambient_colour = light.ambient;
    shader.light.diffuse_colour = light.diffuse;
    shader.light.light_direction = light.direction;
    shader.shadow.depth = shadow_map;
    shader.texture = white;
    shader.validate();
    measure(st, [&] { return f.draw(shader); });
}

/// Registers BM_PixelStage/<name>/lanes:1, /lanes:N (the native width) and, where N is 16, also
/// /lanes:8, at 1 thread: whether a shader's lane code is as fast per lane at 16 as at 8 (a
/// shader slower at 16 has met a code-generation problem of the wide kernel, as the combined
/// masks of pipeline/lanes.hpp's detail::unfoldable were).
void register_pixel_stage(const std::string& name, void (*setup)(benchmark::State&, Frame&)) {
    __builtin_cpu_init();  // before static constructors have run it: the native width is asked here
    const int native = int(pipeline::native_lane_width());
    for (const int lanes : {1, 8, native}) {
        if (lanes == 8 && native != 16) continue;  // 8 only beside 16 (registered once, as native, on AVX2)
        benchmark::RegisterBenchmark(("BM_PixelStage/" + name + "/lanes:" + std::to_string(lanes)).c_str(),
                                     [setup, lanes](benchmark::State& st) {
                                         Frame f(1, lanes);
                                         setup(st, f);
                                     })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    }
}

const bool registered = [] {
    register_pixel_stage("TessellationQuadShader", [](benchmark::State& st, Frame& f) { terrain_pixels(st, f, false); });
    register_pixel_stage("DepthShader", depth_pixels);
    register_pixel_stage("DepthBlurShader", depth_blur_pixels);
    register_pixel_stage("GeometryShader", snow_pixels<shaders::GeometryShader>);
    register_pixel_stage("GeometryDepthShader", snow_pixels<shaders::GeometryDepthShader>);
    register_pixel_stage("TextureShader", texture_pixels);
    register_pixel_stage("HorizontalBlurShader", blur_pixels<shaders::HorizontalBlurShader>);
    register_pixel_stage("VerticalBlurShader", blur_pixels<shaders::VerticalBlurShader>);
    register_pixel_stage("LightShader", light_pixels);
    register_pixel_stage("ShadowShader", shadow_pixels);
    return true;
}();

}  // namespace
