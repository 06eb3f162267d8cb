#include "scene/frame.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include "scene/lights.hpp"
#include "scene/pixel_history.hpp"
#include "scene/snowfield.hpp"
#include "shaders_cpp/depth_blur_shader.hpp"
#include "shaders_cpp/depth_shader.hpp"
#include "shaders_cpp/geometry_shader.hpp"
#include "shaders_cpp/horizontal_blur_shader.hpp"
#include "shaders_cpp/light_shader.hpp"
#include "shaders_cpp/shadow_map.hpp"
#include "shaders_cpp/shadow_shader.hpp"
#include "shaders_cpp/tessellation_quad_shader.hpp"
#include "shaders_cpp/texture_shader.hpp"
#include "shaders_cpp/vertical_blur_shader.hpp"

namespace tessera::scene {

namespace {

using Clock = std::chrono::steady_clock;

pipeline::Texture2D make_texture(const Image8& image, bool mips) {
    pipeline::Texture2D texture(std::span<const std::uint8_t>(image.pixels), image.width, image.height, image.channels);
    if (mips) texture.generate_mips();
    return texture;
}

template <class Shader>
pipeline::DrawStats draw_mesh(pipeline::Renderer& renderer, const Shader& shader, const Mesh& mesh,
                              const pipeline::PipelineState& state, const pipeline::RenderTargets& targets) {
    const std::span<const std::uint32_t> indices(mesh.indices);
    return renderer.draw(shader, std::span<const MeshVertex>(mesh.vertices), pipeline::IndexBuffer{indices},
                         pipeline::DrawArgs{std::uint32_t(indices.size()), 0, 0}, state, targets);
}

/// Times one pass and appends its stats; `body` returns the pass's PassStats (without the name
/// and time).
template <class Body>
void run_pass(FrameStats* stats, FrameCapture* capture, const char* name, Body&& body) {
    if (capture) capture->begin_pass(name);
    const Clock::time_point start = Clock::now();
    PassStats pass = body();
    const std::chrono::duration<double, std::milli> elapsed = Clock::now() - start;
    if (capture) capture->end_pass();
    if (stats) {
        pass.name = name;  // short names: within std::string's small buffer, no allocation
        pass.milliseconds = elapsed.count();
        stats->passes.push_back(std::move(pass));
    }
}

/// The DepthShader's vertex, hull and domain stages with no pixel stage, as D3D11 runs them for
/// a depth-only target with a null pixel shader: the shadow map is D32, and the pixel stage's
/// z / w colour would go nowhere. The tessellation constants and the stages before the domain
/// are the terrain's own (TerrainTessellation); the positions are exactly the DepthShader's.
struct TerrainDepthOnly : shaders::TerrainTessellation {
    static constexpr const char* name = "DepthShader (depth only)";
    template <class F>
    struct OutT {
        pipeline::Vec4<F> position;  ///< SV_Position
    };
    using Out = OutT<float>;
    template <pipeline::LaneVector<2> UV>
    OutT<pipeline::LaneOf<UV>> domain(const shaders::TessellationFactors&, const UV& uv, const OutputPatch& patch) const {
        return {surface_point(uv, patch).clip};
    }
};

/// The DepthBlurShader's vertex stage with no pixel stage (see TerrainDepthOnly).
struct ObjectDepthOnly {
    static constexpr const char* name = "DepthBlurShader (depth only)";
    struct Out {
        glm::vec4 position;
    };
    const shaders::DepthBlurShader* shader;
    template <class V>
    Out vertex(const V& in) const {
        return {shader->vertex(in).position};
    }
};

template <class Value>
std::string describe(const char* what, Value value, const char* requirement) {
    return std::string("frame settings: ") + what + " is " + std::to_string(value) + ", " + requirement;
}

}  // namespace

void FrameSettings::validate() const {
    const auto size_ok = [](int v) { return v >= 1 && v <= raster::max_surface_dimension; };
    if (!size_ok(width)) throw std::invalid_argument(describe("the width", width, "must be in 1 .. 16384"));
    if (!size_ok(height)) throw std::invalid_argument(describe("the height", height, "must be in 1 .. 16384"));
    if (!std::isfinite(time)) throw std::invalid_argument(describe("the time", time, "must be finite"));
    if (!(tessellation_distance >= 0.0f) || !std::isfinite(tessellation_distance))
        throw std::invalid_argument(
            describe("the tessellation distance", tessellation_distance, "must be finite and >= 0"));
    for (const float f : {near_factor, far_factor}) {
        if (!(f >= 1.0f && f <= 64.0f))
            throw std::invalid_argument(describe("a tessellation factor", f, "must be in [1, 64]"));
    }
}

double FrameStats::total_milliseconds() const {
    double ms = 0.0;
    for (const auto& p : passes) ms += p.milliseconds;
    return ms;
}

pipeline::DrawStats FrameStats::total() const {
    pipeline::DrawStats t;
    for (const auto& p : passes) t += p.draws;
    return t;
}

const PassStats* FrameStats::find(const std::string& name) const {
    for (const auto& p : passes)
        if (p.name == name) return &p;
    return nullptr;
}

std::filesystem::path source_assets_dir() {
    // __FILE__ is this source file's absolute path as CMake passes it to the compiler.
    return std::filesystem::path(__FILE__).parent_path().parent_path() / "assets";
}

Assets default_assets() {
    const std::filesystem::path dir = source_assets_dir();
    std::error_code error;
    if (std::filesystem::is_directory(dir, error)) return load_assets(dir);
    return generate_assets();
}

FrameRenderer::FrameRenderer(int threads, const std::filesystem::path& assets_dir, int lanes)
    : FrameRenderer(threads, assets_dir.empty() ? default_assets() : load_assets(assets_dir), lanes) {}

FrameRenderer::FrameRenderer(int threads, const Assets& assets, int lanes)
    : renderer_({threads, raster::TileBins::default_tile_size, lanes}),
      heightmap_(make_texture(assets.heightmap, false)),  // sampled at level 0 only
      normal_map_(make_texture(assets.normalmap, true)),
      terrain_texture_(make_texture(assets.terrain, true)),
      snowflake_(make_texture(assets.snowflake, true)),
      terrain_(terrain_patches()),
      sphere_(sphere()),
      cube_(cube()),
      sphere_centre_(scene::sphere_centre(assets.heightmap)),
      cube_centre_(scene::cube_centre(assets.heightmap)) {
    const std::uint8_t white[4] = {255, 255, 255, 255};
    white_ = pipeline::Texture2D(std::span<const std::uint8_t>(white, 4), 1, 1, 4);

    // The snow's generator, as snow_points() runs it; the fall is applied per frame.
    snow_seeds_.reserve(snow_point_count);
    std::uint32_t state = snow_seed;
    const auto draw = [&state] {
        state = xorshift32(state);
        return double(state) / 4294967296.0;
    };
    for (int i = 0; i < snow_point_count; ++i) {
        const double x = -25.0 + 50.0 * draw();
        const double y0 = double(snow_height) * draw();
        const double z = -25.0 + 50.0 * draw();
        snow_seeds_.push_back({float(x), float(z), y0});
    }
    snow_.resize(snow_seeds_.size());
    shadow_map_ = raster::Surface(shadow_map_size, shadow_map_size, raster::Format::D32_FLOAT);
}

void FrameRenderer::update_snow(float time) {
    if (snow_valid_ && time == snow_time_) return;
    // The same arithmetic as snow_points(time), without its allocation.
    const double period = snow_height;
    for (std::size_t i = 0; i < snow_seeds_.size(); ++i) {
        double y = snow_seeds_[i].y0 - double(snow_fall_speed) * double(time);
        y -= period * std::floor(y / period);
        float yf = float(y);
        if (!(yf < snow_height)) yf = 0.0f;
        snow_[i] = {{snow_seeds_[i].x, yf, snow_seeds_[i].z}, {0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
    }
    snow_time_ = time;
    snow_valid_ = true;
}

std::span<const MeshVertex> FrameRenderer::snow_at(float time) {
    if (!std::isfinite(time)) throw std::invalid_argument(describe("the snow time", time, "must be finite"));
    update_snow(time);
    return snow_;
}

void FrameRenderer::resize(int width, int height) {
    if (width == width_ && height == height_) return;
    depth_buffer_ = raster::Surface(width, height, raster::Format::D32_FLOAT);
    depth_texture_ = raster::Surface(width, height, depth_texture_format);
    scene_texture_ = raster::Surface(width, height, render_texture_format);
    blur_h_ = raster::Surface(width, height, render_texture_format);
    blur_v_ = raster::Surface(width, height, render_texture_format);
    back_buffer_ = raster::Surface(width, height, raster::Format::R8G8B8A8_UNORM);
    full_screen_ = fullscreen_triangle(width, height);
    width_ = width;
    height_ = height;
}

/// Every shader of one frame with its constants (the render targets they sample are bound by
/// the passes, after resize()).
struct FrameRenderer::Shaders {
    shaders::DepthShader terrain_shadow, terrain_depth;
    shaders::DepthBlurShader sphere_shadow, cube_shadow, sphere_depth, cube_depth;
    shaders::GeometryDepthShader snow_depth;
    shaders::TessellationQuadShader terrain;
    shaders::LightShader sphere;
    shaders::ShadowShader cube;
    shaders::GeometryShader snow;
    shaders::HorizontalBlurShader horizontal;
    shaders::VerticalBlurShader vertical;
    shaders::TextureShader present;

    void validate() const {
        terrain_shadow.validate();
        sphere_shadow.validate();
        cube_shadow.validate();
        terrain_depth.validate();
        sphere_depth.validate();
        cube_depth.validate();
        snow_depth.validate();
        terrain.validate();
        sphere.validate();
        cube.validate();
        snow.validate();
        horizontal.validate();
        vertical.validate();
        present.validate();
    }
};

/// The states of the frame's draws (docs/scene.md: back faces culled for the terrain and the
/// objects, none for the snow and the quad; depth LESS with writes except for the quad), all
/// at one viewport.
struct FrameRenderer::States {
    pipeline::PipelineState solid, patches, points, quad;

    explicit States(const raster::Viewport& viewport) {
        solid.topology = pipeline::PrimitiveTopology{pipeline::Topology::TriangleList, 0};
        solid.rasterizer.cull = raster::CullMode::Back;
        solid.viewport = viewport;
        patches = solid;
        patches.topology = pipeline::PrimitiveTopology::patch_list(shaders::TerrainTessellation::input_control_points);
        points = solid;
        points.topology = pipeline::PrimitiveTopology{pipeline::Topology::PointList, 0};
        points.rasterizer.cull = raster::CullMode::None;
        quad = solid;
        quad.rasterizer.cull = raster::CullMode::None;
        quad.depth.enable = false;
        quad.depth.write = false;
    }
};

FrameRenderer::Shaders FrameRenderer::shaders_for(const FrameSettings& settings) const {
    const Camera& camera = settings.camera;
    const glm::vec3 eye = camera.position();
    const glm::mat4 view = camera.view();
    const glm::mat4 projection = camera.projection(float(settings.width) / float(settings.height));

    const DirectionalLight light0;
    const PointLight light1;
    const glm::mat4 light_view_matrix = light_view(light0);
    const glm::mat4 light_projection_matrix = light_projection();
    const glm::vec3 light0_position = -glm::normalize(light0.direction) * shadow_distance;

    const glm::mat4 sphere_world = glm::translate(glm::mat4(1.0f), sphere_centre_);
    const glm::mat4 cube_world = glm::translate(glm::mat4(1.0f), cube_centre_);

    Shaders s;
    shaders::TessellationBuffer tessellation;
    tessellation.camera_position = eye;  // the viewer's camera, also in the shadow pass
    tessellation.distance = settings.tessellation_distance;
    tessellation.near_factor = settings.near_factor;
    tessellation.far_factor = settings.far_factor;
    shaders::HeightMap heightmap;
    heightmap.texture = heightmap_;
    heightmap.scale = height_scale;

    s.terrain_shadow.matrices = {glm::mat4(1.0f), light_view_matrix, light_projection_matrix};
    s.terrain_shadow.tessellation = tessellation;
    s.terrain_shadow.heightmap = heightmap;
    s.sphere_shadow.matrices = {sphere_world, light_view_matrix, light_projection_matrix};
    s.cube_shadow.matrices = {cube_world, light_view_matrix, light_projection_matrix};

    s.terrain_depth = s.terrain_shadow;
    s.terrain_depth.matrices = {glm::mat4(1.0f), view, projection};
    s.sphere_depth.matrices = {sphere_world, view, projection};
    s.cube_depth.matrices = {cube_world, view, projection};
    s.snow_depth.matrices = {glm::mat4(1.0f), view, projection};
    s.snow_depth.camera.camera_position = eye;
    s.snow_depth.texture = snowflake_;

    shaders::ShadowMap shadow;
    if (settings.shadows) shadow.depth = shadow_map_;
    shadow.sampler = settings.pcf ? shaders::shadow_pcf_sampler() : shaders::shadow_point_sampler();
    shadow.bias = shadow_depth_bias;
    const shaders::LightMatrixBuffer light_matrices{light_view_matrix, light_projection_matrix};

    shaders::TessellationQuadShader& terrain = s.terrain;
    terrain.matrices = {glm::mat4(1.0f), view, projection};
    terrain.tessellation = tessellation;
    terrain.heightmap = heightmap;
    terrain.light_matrices = light_matrices;
    terrain.tangent_rule = settings.tangent_rule;
    if (settings.terrain_light == TerrainLight::Directional) {
        terrain.light.ambient_colour = light0.ambient;
        terrain.light.diffuse_colour = light0.diffuse;
        terrain.light.light_position = light0_position;
        terrain.light.light_direction = light0.direction;
        terrain.shadow = shadow;
    } else {  // light 1: a point light, which has no shadow map
        terrain.light.ambient_colour = light1.ambient;
        terrain.light.diffuse_colour = light1.diffuse;
        terrain.light.light_position = light1.position;
        terrain.light.light_direction = glm::vec3(0.0f);  // (0, 0, 0): a point light
        terrain.light.range = light1.range;
        terrain.light.attenuation = light1.attenuation;
    }
    terrain.normal_map = normal_map_;
    terrain.texture = terrain_texture_;

    s.sphere.matrices = {sphere_world, view, projection};
    s.sphere.camera.camera_position = eye;
    auto& lights = s.sphere.lights;
    lights.ambient_colour = {light0.ambient, light1.ambient};
    lights.diffuse_colour = {light0.diffuse, light1.diffuse};
    lights.light_position = {light0_position, light1.position};
    lights.light_direction = {light0.direction, glm::vec3(0.0f)};  // (0, 0, 0): a point light
    lights.range[1] = light1.range;
    lights.attenuation[1] = light1.attenuation;
    s.sphere.texture = white_;

    s.cube.matrices = {cube_world, view, projection};
    s.cube.light_matrices = light_matrices;
    s.cube.light_position.light_position = light0_position;
    s.cube.light.ambient_colour = light0.ambient;
    s.cube.light.diffuse_colour = light0.diffuse;
    s.cube.light.light_direction = light0.direction;
    s.cube.shadow = shadow;
    s.cube.texture = white_;

    s.snow.matrices = s.snow_depth.matrices;
    s.snow.camera = s.snow_depth.camera;
    s.snow.texture = snowflake_;

    const shaders::MatrixBuffer quad_matrices{glm::mat4(1.0f), glm::mat4(1.0f),
                                              orthographic_pixels(settings.width, settings.height)};
    s.horizontal.matrices = quad_matrices;
    s.horizontal.screen.screen_size = float(settings.width);
    s.vertical.matrices = quad_matrices;
    s.vertical.screen.screen_size = float(settings.height);
    s.present.matrices = quad_matrices;

    s.validate();
    return s;
}

const raster::Surface& FrameRenderer::render(const FrameSettings& settings, FrameStats* stats) {
    settings.validate();
    const Shaders shaders = shaders_for(settings);
    // The targets (kept between frames of one size) and the snow at this time.
    resize(settings.width, settings.height);
    update_snow(settings.time);
    const States states(pipeline::full_viewport(settings.width, settings.height));
    if (stats) stats->passes.clear();
    renderer_.set_capture(capture_ ? &capture_->pixel : nullptr);

    if (settings.shadows) shadow_pass(shaders, stats);
    if (settings.depth_of_field) depth_pass(shaders, states, stats);
    scene_pass(shaders, states, settings.wireframe, stats);
    if (settings.depth_of_field) {
        horizontal_blur_pass(shaders, states, stats);
        vertical_blur_pass(shaders, states, stats);
    }
    back_buffer_pass(shaders, states, settings.depth_of_field, stats);
    renderer_.set_capture(nullptr);
    return back_buffer_;
}

shaders::TessellationQuadShader FrameRenderer::terrain_shader(const FrameSettings& settings) const {
    settings.validate();
    return shaders_for(settings).terrain;
}

/// 1. Shadow: light 0's depth of the terrain and the objects, no pixel stage.
void FrameRenderer::shadow_pass(const Shaders& shaders, FrameStats* stats) {
    run_pass(stats, capture_, "shadow", [&] {
        pipeline::RenderTargets targets;
        targets.depth = &shadow_map_;
        targets.clear_depth = 1.0f;  // by the first draw, tile by tile (RenderTargets::clear_depth)
        const States states(pipeline::full_viewport(shadow_map_size, shadow_map_size));
        const TerrainDepthOnly terrain{shaders.terrain_shadow};
        PassStats pass;
        const pipeline::DrawStats t = draw_mesh(renderer_, terrain, terrain_, states.patches, targets);
        targets.clear_depth.reset();
        pass.patches = t.primitives;
        pass.draws += t;
        pass.draws += draw_mesh(renderer_, ObjectDepthOnly{&shaders.sphere_shadow}, sphere_, states.solid, targets);
        pass.draws += draw_mesh(renderer_, ObjectDepthOnly{&shaders.cube_shadow}, cube_, states.solid, targets);
        return pass;
    });
}

template <class Terrain, class Sphere, class Cube, class Snow>
PassStats FrameRenderer::draw_view(const Terrain& terrain, const Sphere& sphere, const Cube& cube, const Snow& snow,
                                   const States& states, raster::Surface& colour, const glm::vec4& clear,
                                   bool wireframe) {
    pipeline::RenderTargets targets;
    targets.color[0] = &colour;
    targets.depth = &depth_buffer_;
    // Cleared by the first draw, tile by tile (RenderTargets::clear_color).
    targets.clear_color[0] = clear;
    targets.clear_depth = 1.0f;
    pipeline::PipelineState patches = states.patches;
    if (wireframe) patches.rasterizer.fill = raster::FillMode::Wireframe;
    PassStats pass;
    const pipeline::DrawStats t = draw_mesh(renderer_, terrain, terrain_, patches, targets);
    targets.clear_color[0].reset();
    targets.clear_depth.reset();
    pass.patches = t.primitives;
    pass.draws += t;
    pass.draws += draw_mesh(renderer_, sphere, sphere_, states.solid, targets);
    pass.draws += draw_mesh(renderer_, cube, cube_, states.solid, targets);
    pass.draws += renderer_.draw(snow, std::span<const MeshVertex>(snow_), states.points, targets);
    return pass;
}

/// 2. Depth: z / w of everything the camera sees, for the blur's mask. Wireframe is the scene
/// pass's alone, so that the mask does not change with it.
void FrameRenderer::depth_pass(const Shaders& shaders, const States& states, FrameStats* stats) {
    run_pass(stats, capture_, "depth", [&] {
        return draw_view(shaders.terrain_depth, shaders.sphere_depth, shaders.cube_depth, shaders.snow_depth, states,
                         depth_texture_, glm::vec4(1.0f), false);
    });
}

/// 3. Scene: the lit, shadowed frame into the scene texture.
void FrameRenderer::scene_pass(const Shaders& shaders, const States& states, bool wireframe, FrameStats* stats) {
    run_pass(stats, capture_, "scene", [&] {
        return draw_view(shaders.terrain, shaders.sphere, shaders.cube, shaders.snow, states, scene_texture_,
                         clear_colour, wireframe);
    });
}

template <class Shader>
PassStats FrameRenderer::draw_full_screen(const Shader& shader, const States& states, raster::Surface& target) {
    pipeline::RenderTargets targets;
    targets.color[0] = &target;
    PassStats pass;
    pass.draws = draw_mesh(renderer_, shader, full_screen_, states.quad, targets);
    return pass;
}

/// 4. The depth-of-field blur along x, of the scene texture.
void FrameRenderer::horizontal_blur_pass(const Shaders& shaders, const States& states, FrameStats* stats) {
    shaders::HorizontalBlurShader shader = shaders.horizontal;
    shader.texture = scene_texture_;
    shader.depth_map = depth_texture_;
    run_pass(stats, capture_, "horizontal blur", [&] { return draw_full_screen(shader, states, blur_h_); });
}

/// 5. The blur along y, of the horizontal blur's result.
void FrameRenderer::vertical_blur_pass(const Shaders& shaders, const States& states, FrameStats* stats) {
    shaders::VerticalBlurShader shader = shaders.vertical;
    shader.texture = blur_h_;
    shader.depth_map = depth_texture_;
    run_pass(stats, capture_, "vertical blur", [&] { return draw_full_screen(shader, states, blur_v_); });
}

/// 6. The result (blurred, or the scene texture without depth of field) into the back buffer.
void FrameRenderer::back_buffer_pass(const Shaders& shaders, const States& states, bool depth_of_field,
                                     FrameStats* stats) {
    shaders::TextureShader shader = shaders.present;
    shader.texture = depth_of_field ? blur_v_ : scene_texture_;
    // No clear: the full-screen triangle writes every pixel, opaque, so a clear would be
    // overwritten whole (a full pass over the target for nothing).
    run_pass(stats, capture_, "back buffer", [&] { return draw_full_screen(shader, states, back_buffer_); });
}

}  // namespace tessera::scene
