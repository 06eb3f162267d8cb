// ShadowShader and the shared shadow-map test: occluded points get ambient only, lit points
// diffuse, outside the map counts as lit, the bias, PCF; and end to end, a shadow map rendered
// with the DepthBlurShader from light 0 puts the floor under a cube in shadow without acne.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/pipeline.hpp"
#include "scene/lights.hpp"
#include "scene/meshes.hpp"
#include "shader_harness.hpp"
#include "shaders_cpp/depth_blur_shader.hpp"
#include "shaders_cpp/shadow_shader.hpp"

using namespace tessera;
using shaders::ShadowShader;

namespace {

ShadowShader::PixelIn at(glm::vec4 light_clip, glm::vec3 normal = {0, 1, 0}) {
    return {glm::vec4(0.0f), {0.5f, 0.5f}, normal, light_clip, glm::vec3(0.0f)};
}

struct Lit {
    raster::Surface white = test::solid_rgba(1, 1, glm::vec4(1.0f));
    raster::Surface map = test::r32(2, 2, {0.25f, 0.5f, 0.75f, 1.0f});  // depths of 4 texels
    ShadowShader shader;
    Lit() {
        shader.texture = white;
        shader.shadow.depth = map;
        shader.light.ambient_colour = glm::vec3(0.2f, 0.2f, 0.25f);
        shader.light.diffuse_colour = glm::vec3(0.5f, 0.25f, 0.125f);
        shader.light.light_direction = glm::vec3(0, -1, 0);
    }
    glm::vec3 rgb(const ShadowShader::PixelIn& in) const { return glm::vec3(test::call_pixel(shader, in)); }
    /// Light-clip position of the centre of texel (i, j) of the 2 x 2 map at depth z.
    static glm::vec4 texel(int i, int j, float z) { return {-0.5f + float(i), 0.5f - float(j), z, 1.0f}; }
};

const glm::vec3 ambient(0.2f, 0.2f, 0.25f);
const glm::vec3 lit_colour = glm::vec3(0.2f, 0.2f, 0.25f) + glm::vec3(0.5f, 0.25f, 0.125f);

}  // namespace

TEST_CASE("ShadowShader vertex: light-clip position and the vector to the light", "[shaders]") {
    ShadowShader s;
    s.matrices.world = glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3));
    s.light_matrices.light_view = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 10));
    s.light_matrices.light_projection = glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
    s.light_position.light_position = glm::vec3(0, 10, 0);
    const auto out = s.vertex(shaders::VertexIn{{1, 1, 1}, {0.25f, 0.5f}, {0, 0, -3}});
    CHECK(out.position == glm::vec4(2, 3, 4, 1));
    CHECK(out.light_view_position == glm::vec4(1.0f, 1.5f, 7.0f, 1.0f));
    CHECK(out.normal == glm::vec3(0, 0, -1));
    CHECK(out.light_pos == glm::vec3(-2, 7, -4));
    CHECK(out.tex == glm::vec2(0.25f, 0.5f));
}

TEST_CASE("ShadowShader: an occluded point gets ambient only, a lit point diffuse too", "[shaders]") {
    Lit t;
    // Texel (0, 0) holds 0.25: at depth 0.5 the point is behind it, at 0.2 in front.
    CHECK(t.rgb(at(Lit::texel(0, 0, 0.5f))) == ambient);
    CHECK(t.rgb(at(Lit::texel(0, 0, 0.2f))) == lit_colour);
    // Texel (1, 1) holds 1.0 (nothing there): lit up to depth 1 - bias.
    CHECK(t.rgb(at(Lit::texel(1, 1, 0.99f))) == lit_colour);
    // Lit, but facing away: ambient.
    CHECK(t.rgb(at(Lit::texel(1, 1, 0.5f), {0, -1, 0})) == ambient);
    // Lit at 60 degrees: cos 60 of the diffuse.
    const glm::vec3 c = t.rgb(at(Lit::texel(0, 0, 0.2f), {std::sqrt(3.0f) / 2.0f, 0.5f, 0.0f}));
    CHECK(c.x == Approx(0.2f + 0.25f));
    CHECK(c.z == Approx(0.25f + 0.0625f));
    // The texture multiplies the result.
    const raster::Surface half = test::solid_rgba(1, 1, glm::vec4(0.5f));
    t.shader.texture = half;
    CHECK(test::call_pixel(t.shader, at(Lit::texel(0, 0, 0.5f))) == glm::vec4(ambient * 0.5f, 0.5f));
}

TEST_CASE("ShadowShader: outside the shadow map counts as lit", "[shaders]") {
    Lit t;
    const raster::Surface all_near = test::r32(1, 1, {0.0f});  // an occluder in front of everything
    t.shader.shadow.depth = all_near;
    CHECK(t.rgb(at({0.0f, 0.0f, 0.5f, 1.0f})) == ambient);      // inside: shadowed
    CHECK(t.rgb(at({1.5f, 0.0f, 0.5f, 1.0f})) == lit_colour);   // right of the map
    CHECK(t.rgb(at({0.0f, -2.0f, 0.5f, 1.0f})) == lit_colour);  // below it
    CHECK(t.rgb(at({0.0f, 0.0f, 1.5f, 1.0f})) == lit_colour);   // beyond its far plane
    CHECK(t.rgb(at({0.0f, 0.0f, -0.5f, 1.0f})) == lit_colour);  // before its near plane
    CHECK(t.rgb(at({2.0f, 0.0f, 1.0f, 2.0f})) == ambient);      // the projection divides by w: inside
    // No shadow map bound: everything lit.
    t.shader.shadow.depth = {};
    CHECK(t.rgb(at({0.0f, 0.0f, 0.5f, 1.0f})) == lit_colour);
}

TEST_CASE("ShadowShader: the bias is taken from the compared depth", "[shaders]") {
    Lit t;
    CHECK(t.shader.shadow.bias == 0.005f);
    // Texel (0, 0) holds 0.25: 0.254 - 0.005 < 0.25 lit, 0.256 - 0.005 not.
    CHECK(t.rgb(at(Lit::texel(0, 0, 0.254f))) == lit_colour);
    CHECK(t.rgb(at(Lit::texel(0, 0, 0.256f))) == ambient);
    t.shader.shadow.bias = 0.0f;  // without bias the surface that wrote 0.25 shadows itself
    CHECK(t.rgb(at(Lit::texel(0, 0, 0.25f))) == ambient);
    CHECK(t.rgb(at(Lit::texel(0, 0, 0.2499f))) == lit_colour);
}

TEST_CASE("ShadowShader: the 2 x 2 percentage-closer filter weighs the four nearest compares", "[shaders]") {
    Lit t;
    t.shader.shadow.sampler = shaders::shadow_pcf_sampler();
    t.shader.validate();
    // Midway between all four texels at depth 0.6: lit against 0.75 and 1.0, not 0.25 and 0.5.
    const glm::vec3 half = t.rgb(at({0.0f, 0.0f, 0.6f, 1.0f}));
    CHECK(half == ambient + glm::vec3(0.5f, 0.25f, 0.125f) * 0.5f);
    // A quarter of the way from texel column 0 to 1 in the top row, depth 0.3 (only 0.25 occludes):
    // bilinear weights 0.75 / 0.25 along u in row 0 -> lit 0.25.
    const glm::vec3 quarter = t.rgb(at({-0.25f, 0.5f, 0.3f, 1.0f}));
    CHECK(quarter.x == Approx(0.2f + 0.5f * 0.25f));
    // At a texel's centre PCF is that texel's compare.
    CHECK(t.rgb(at(Lit::texel(0, 0, 0.5f))) == ambient);
}

TEST_CASE("ShadowShader: validate names the bad value", "[shaders]") {
    ShadowShader s;
    CHECK_NOTHROW(s.validate());
    s.shadow.sampler = shaders::point_clamp_sampler();
    CHECK_THROWS_WITH(s.validate(), Catch::Contains("ShadowShader") && Catch::Contains("comparison"));
    s.shadow.sampler = shaders::shadow_point_sampler();
    const raster::Surface rgba = test::solid_rgba(1, 1, glm::vec4(1.0f));
    s.shadow.depth = rgba;
    CHECK_THROWS_WITH(s.validate(), Catch::Contains("R32G32B32A32_FLOAT"));
}

namespace {

/// Whether the ray from p towards the light (against `direction`) hits the axis-aligned box.
bool ray_hits_box(glm::dvec3 p, glm::dvec3 towards_light, glm::dvec3 lo, glm::dvec3 hi) {
    double t0 = 0.0, t1 = 1e30;
    for (int a = 0; a < 3; ++a) {
        if (std::abs(towards_light[a]) < 1e-12) {
            if (p[a] < lo[a] || p[a] > hi[a]) return false;
            continue;
        }
        double ta = (lo[a] - p[a]) / towards_light[a], tb = (hi[a] - p[a]) / towards_light[a];
        if (ta > tb) std::swap(ta, tb);
        t0 = std::max(t0, ta);
        t1 = std::min(t1, tb);
    }
    return t0 <= t1;
}

/// The floor: 10 x 10 at y = 0, two triangles clockwise from above.
std::vector<shaders::VertexIn> floor_quad() {
    const glm::vec3 n(0, 1, 0);
    const shaders::VertexIn a{{-5, 0, -5}, {0, 1}, n}, b{{-5, 0, 5}, {0, 0}, n}, c{{5, 0, 5}, {1, 0}, n},
        d{{5, 0, -5}, {1, 1}, n};
    return {a, b, c, a, c, d};
}

struct ShadowScene {
    static constexpr int map_size = 256;
    static constexpr int size = 64;  // the camera's target: 10 x 10 units from above
    scene::DirectionalLight light;
    glm::mat4 light_view = scene::light_view(light);
    glm::mat4 light_projection = glm::ortho(-8.0f, 8.0f, -8.0f, 8.0f, 1.0f, 150.0f);
    glm::vec3 cube_centre{0.5f, 1.5f, -0.5f};
    raster::Surface shadow_map{map_size, map_size, raster::Format::D32_FLOAT};
    raster::Surface white = test::solid_rgba(1, 1, glm::vec4(1.0f));
    pipeline::Renderer renderer;
    scene::Mesh cube = scene::cube();
    std::vector<shaders::VertexIn> floor = floor_quad();

    /// Pass 1: the floor and the cube into the shadow map with the DepthBlurShader.
    void shadow_pass() {
        shadow_map.clear(glm::vec4(1.0f));
        pipeline::RenderTargets targets;
        targets.depth = &shadow_map;
        shaders::DepthBlurShader depth;
        depth.matrices.view = light_view;
        depth.matrices.projection = light_projection;
        const auto state = test::scene_state(map_size, map_size, {pipeline::Topology::TriangleList, 0});
        renderer.draw(depth, std::span<const shaders::VertexIn>(floor), state, targets);
        depth.matrices.world = glm::translate(glm::mat4(1.0f), cube_centre) * glm::scale(glm::mat4(1.0f), glm::vec3(0.5f));
        const auto stats = renderer.draw(depth, std::span<const scene::MeshVertex>(cube.vertices),
                                         pipeline::IndexBuffer(std::span<const std::uint32_t>(cube.indices)),
                                         pipeline::DrawArgs{std::uint32_t(cube.indices.size()), 0, 0}, state, targets);
        CHECK(stats.pixels_shaded > 0);  // the occluder is in the shadow map
    }

    /// Pass 3: the floor from above with the ShadowShader.
    test::ShaderTarget floor_pass(const shaders::ShadowMap& shadow) {
        shaders::ShadowShaderWith<pipeline::SamplerState> s;  // point sampling: exactly white
        s.matrices.view = glm::lookAt(glm::vec3(0, 10, 0), glm::vec3(0, 0, 0), glm::vec3(0, 0, 1));
        s.matrices.projection = glm::ortho(-5.0f, 5.0f, -5.0f, 5.0f, 1.0f, 20.0f);
        s.light_matrices = {light_view, light_projection};
        s.light.ambient_colour = glm::vec3(0.2f);
        s.light.diffuse_colour = glm::vec3(0.8f);
        s.light.light_direction = light.direction;
        s.shadow = shadow;
        s.texture = white;
        s.sampler = shaders::point_clamp_sampler();  // exactly white
        s.validate();
        test::ShaderTarget t(size, size);
        renderer.draw(s, std::span<const shaders::VertexIn>(floor),
                      test::scene_state(size, size, {pipeline::Topology::TriangleList, 0}), t.targets);
        return t;
    }

    /// Pixel (px, py) of the floor pass sees world (x, 0, z).
    static glm::dvec3 world(double px, double py) { return {-5.0 + (px + 0.5) * 10.0 / size, 0.0, 5.0 - (py + 0.5) * 10.0 / size}; }
    /// 1 shadowed, 0 lit, -1 within `margin` pixels of the shadow's edge (too near to say at
    /// the map's resolution: a shadow-map texel is 0.4 pixels here).
    int expected(int px, int py, double margin = 0.4) const {
        const glm::dvec3 to_light = -glm::dvec3(light.direction);
        const glm::dvec3 lo = glm::dvec3(cube_centre) - 0.5, hi = glm::dvec3(cube_centre) + 0.5;
        int hits = 0;
        for (const double dx : {-margin, 0.0, margin})
            for (const double dy : {-margin, 0.0, margin}) hits += ray_hits_box(world(px + dx, py + dy), to_light, lo, hi) ? 1 : 0;
        return hits == 9 ? 1 : hits == 0 ? 0 : -1;
    }
};

}  // namespace

TEST_CASE("ShadowShader end to end: the shadow map renders the cube, which shadows the floor without acne", "[shaders]") {
    ShadowScene scene;
    scene.shadow_pass();
    const float intensity = -scene.light.direction.y;  // N . L on the floor
    const float lit = std::min(1.0f, 0.2f + 0.8f * intensity);

    shaders::ShadowMap shadow;
    shadow.depth = scene.shadow_map;
    test::ShaderTarget t = scene.floor_pass(shadow);
    int shadowed = 0, open = 0;
    for (int y = 0; y < ShadowScene::size; ++y) {
        for (int x = 0; x < ShadowScene::size; ++x) {
            const int e = scene.expected(x, y);
            if (e < 0) continue;
            INFO("pixel " << x << ", " << y);
            const float c = t.at(x, y).x;
            if (e == 1) {
                ++shadowed;
                CHECK(c == 0.2f);  // ambient only
            } else {
                ++open;
                CHECK(c == Approx(lit).epsilon(1e-5));  // the bias keeps the lit floor free of acne
            }
        }
    }
    CHECK(shadowed > 40);
    CHECK(open > 3000);

    // Without the bias the floor shadows itself in places (acne).
    shadow.bias = 0.0f;
    test::ShaderTarget acne = scene.floor_pass(shadow);
    int self_shadowed = 0;
    for (int y = 0; y < ShadowScene::size; ++y)
        for (int x = 0; x < ShadowScene::size; ++x) self_shadowed += scene.expected(x, y) == 0 && acne.at(x, y).x == 0.2f;
    CHECK(self_shadowed > 100);

    // With PCF the pixels further than the filter's reach from the edge are the same, and the
    // shadow's edge gets values between.
    shadow.bias = 0.005f;
    shadow.sampler = shaders::shadow_pcf_sampler();
    test::ShaderTarget soft = scene.floor_pass(shadow);
    int between = 0;
    for (int y = 0; y < ShadowScene::size; ++y) {
        for (int x = 0; x < ShadowScene::size; ++x) {
            const int e = scene.expected(x, y, 0.9);
            const float c = soft.at(x, y).x;
            if (e == 1) CHECK(c == 0.2f);
            if (e == 0) CHECK(c == Approx(lit).epsilon(1e-5));
            between += c > 0.2f + 1e-3f && c < lit - 1e-3f;
        }
    }
    CHECK(between > 0);
}
