// GeometryShader (the snow): camera-facing 0.2 x 0.2 billboards, the alpha clip, the depth
// variant, and the snow drawn end to end.
#include <catch2/catch.hpp>

#include <cmath>
#include <span>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/pipeline.hpp"
#include "pipeline/texture.hpp"
#include "scene/assets.hpp"
#include "scene/camera.hpp"
#include "scene/meshes.hpp"
#include "shader_harness.hpp"
#include "shaders_cpp/geometry_shader.hpp"

using namespace tessera;
using shaders::GeometryShader;
using shaders::VertexIn;

namespace {

void check_billboard(glm::vec3 point, glm::vec3 camera) {
    INFO("point (" << point.x << ", " << point.y << ", " << point.z << "), camera (" << camera.x << ", " << camera.y
                   << ", " << camera.z << ")");
    const auto quad = shaders::billboard(point, camera);
    REQUIRE(quad);
    const auto& c = quad->corners;
    const glm::vec3 forward = glm::normalize(point - camera);
    // Centred on the point, in the plane facing the camera.
    const glm::vec3 centre = (c[0] + c[1] + c[2] + c[3]) / 4.0f;
    CHECK(glm::distance(centre, point) == Approx(0.0f).margin(1e-6));
    for (const glm::vec3& corner : c) {
        CHECK(test::finite(corner));
        CHECK(glm::dot(corner - point, forward) == Approx(0.0f).margin(1e-6));
    }
    // A 0.2 x 0.2 square: top-left -> top-right and top-left -> bottom-left 0.2 long, orthogonal.
    const glm::vec3 across = c[1] - c[0], down = c[2] - c[0];
    CHECK(glm::length(across) == Approx(0.2f).epsilon(1e-5));
    CHECK(glm::length(down) == Approx(0.2f).epsilon(1e-5));
    CHECK(glm::dot(across, down) == Approx(0.0f).margin(1e-6));  // corners about 14 from the origin
    CHECK(glm::distance(c[3], c[0] + across + down) == Approx(0.0f).margin(1e-6));
    // Facing the camera: the quad's normal is along the line of sight.
    CHECK(std::abs(glm::dot(glm::normalize(glm::cross(across, down)), forward)) == Approx(1.0f).epsilon(1e-5));
}

}  // namespace

TEST_CASE("GeometryShader billboard: four corners facing the camera, a 0.2 x 0.2 quad", "[shaders]") {
    // Camera looking along +z at a point straight ahead: corner 0 is top-left on screen
    // (-x is the viewer's left in a left-handed world), corner 3 bottom-right.
    const auto quad = shaders::billboard(glm::vec3(1, 2, 5), glm::vec3(1, 2, 0));
    REQUIRE(quad);
    CHECK(quad->corners[0].x == Approx(0.9f));
    CHECK(quad->corners[0].y == Approx(2.1f));
    CHECK(quad->corners[3].x == Approx(1.1f));
    CHECK(quad->corners[3].y == Approx(1.9f));
    CHECK(quad->corners[0].z == 5.0f);
    CHECK(shaders::Billboard::tex[0] == glm::vec2(0, 0));
    CHECK(shaders::Billboard::tex[3] == glm::vec2(1, 1));

    check_billboard({1, 2, 5}, {1, 2, 0});
    check_billboard({13.846935f, 7.903454f, 7.788514f}, {0, 6, -10});  // docs/scene.md's first flake
    check_billboard({-3, 0.5f, 2}, {4, 9, -1});
    check_billboard({0, 1, 0}, {0, 1.0001f, 0.0001f});
    // Straight above or below: forward is parallel to up, still a square and no NaN.
    check_billboard({2, 0, 3}, {2, 10, 3});
    check_billboard({2, 10, 3}, {2, 0, 3});
    // The camera at the point: no quad.
    CHECK_FALSE(shaders::billboard(glm::vec3(1), glm::vec3(1)));
}

TEST_CASE("GeometryShader geometry: one point becomes two triangles through world, view and projection",
          "[shaders]") {
    GeometryShader s;
    s.camera.camera_position = glm::vec3(0, 0, -4);
    s.matrices.world = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 0));
    s.matrices.view = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 4));
    // The vertex stage alters nothing.
    const VertexIn v = s.vertex(VertexIn{{0.5f, 0.25f, 1.0f}, {0.1f, 0.2f}, {0, 1, 0}});
    CHECK(v.position == glm::vec3(0.5f, 0.25f, 1.0f));
    CHECK(v.tex == glm::vec2(0.1f, 0.2f));
    const auto out = test::run_geometry<pipeline::TriangleStream<GeometryShader::PixelIn>>(s, std::array<VertexIn, 1>{v});
    REQUIRE(out.size() == 6);
    const auto quad = shaders::billboard(v.position, s.camera.camera_position);
    // Strip (0, 1, 2), (1, 3, 2) as a list.
    const int order[6] = {0, 1, 2, 1, 3, 2};
    for (int i = 0; i < 6; ++i) {
        const int corner = order[i];
        const glm::vec4 expected = s.matrices.view * glm::vec4(quad->corners[std::size_t(corner)], 1.0f);
        CHECK(out[std::size_t(i)].position == expected);
        CHECK(out[std::size_t(i)].depth_position == expected);
        CHECK(out[std::size_t(i)].tex == shaders::Billboard::tex[std::size_t(corner)]);
    }
    // The camera at the point emits nothing.
    s.camera.camera_position = v.position;
    CHECK(test::run_geometry<pipeline::TriangleStream<GeometryShader::PixelIn>>(s, std::array<VertexIn, 1>{v}).empty());
}

TEST_CASE("GeometryShader pixel: texels with alpha below 0.5 are discarded", "[shaders]") {
    GeometryShader s;
    shaders::GeometryDepthShader d;
    const GeometryShader::PixelIn in{glm::vec4(0.0f), {0.5f, 0.5f}, glm::vec4(0, 0, 2, 8)};
    for (const float alpha : {0.0f, 0.25f, 0.499f, 0.5f, 0.75f, 1.0f}) {
        INFO("alpha " << alpha);
        const raster::Surface texel = test::solid_rgba(1, 1, glm::vec4(0.9f, 0.8f, 0.7f, alpha));
        s.texture = texel;
        d.texture = texel;
        const auto c = test::call_pixel(s, in);
        const auto z = test::call_pixel(d, in);
        if (alpha < 0.5f) {
            CHECK_FALSE(c);
            CHECK_FALSE(z);
        } else {
            REQUIRE(c);
            CHECK(*c == glm::vec4(0.9f, 0.8f, 0.7f, alpha));
            REQUIRE(z);
            CHECK(*z == glm::vec4(0.25f, 0.25f, 0.25f, 1.0f));  // the depth variant writes z / w
        }
    }
}

TEST_CASE("GeometryShader end to end: a flake's opaque middle is drawn, its clear border is not", "[shaders]") {
    // 4 x 4 snowflake, opaque white in the middle 2 x 2, transparent around.
    raster::Surface flake(4, 4, raster::Format::R32G32B32A32_FLOAT);
    flake.clear(glm::vec4(0.0f));
    for (int y = 1; y < 3; ++y)
        for (int x = 1; x < 3; ++x) flake.store(x, y, glm::vec4(1.0f));
    shaders::GeometryShaderWith<pipeline::SamplerState> s;  // point sampling: exact texels
    s.texture = flake;
    s.sampler = shaders::point_clamp_sampler();
    s.camera.camera_position = glm::vec3(0.0f);
    s.matrices.view = glm::lookAt(glm::vec3(0.0f), glm::vec3(0, 0, 1), glm::vec3(0, 1, 0));
    // Vertical field of view with tan(fov / 2) = 0.2: the quad at distance 1 spans half the target.
    s.matrices.projection = glm::perspective(2.0f * std::atan(0.2f), 1.0f, 0.1f, 100.0f);
    s.validate();
    const std::vector<VertexIn> point{VertexIn{{0, 0, 1}, {0, 0}, {0, 1, 0}}};
    test::ShaderTarget t(40, 40);
    pipeline::Renderer r;
    const auto stats = r.draw(s, std::span<const VertexIn>(point),
                              test::scene_state(40, 40, {pipeline::Topology::PointList, 0}, raster::CullMode::None),
                              t.targets);
    CHECK(stats.geometry_out == 2);
    // The quad covers pixels 10..29; its opaque middle (texels 1, 2) pixels 15..24.
    for (int y = 0; y < 40; ++y) {
        for (int x = 0; x < 40; ++x) {
            INFO("pixel " << x << ", " << y);
            const bool opaque = x >= 15 && x < 25 && y >= 15 && y < 25;
            CHECK(t.at(x, y) == (opaque ? glm::vec4(1.0f) : glm::vec4(0.0f)));
        }
    }
}

TEST_CASE("GeometryShader end to end: docs/scene.md's 10,000 flakes from the default camera produce pixels", "[shaders]") {
    const scene::Image8 image = scene::generate_snowflake();
    pipeline::Texture2D flake(std::span<const std::uint8_t>(image.pixels), image.width, image.height, image.channels);
    flake.generate_mips();
    const scene::Mesh snow = scene::snow_mesh(0.0f);
    const scene::Camera camera;
    GeometryShader s;
    s.texture = flake;
    s.camera.camera_position = camera.position();
    s.matrices.view = camera.view();
    s.matrices.projection = camera.projection(128.0f / 72.0f);
    test::ShaderTarget t(128, 72);
    pipeline::Renderer r;
    const auto stats = r.draw(s, std::span<const scene::MeshVertex>(snow.vertices),
                              test::scene_state(128, 72, {pipeline::Topology::PointList, 0}, raster::CullMode::None),
                              t.targets);
    CHECK(stats.primitives == 10000);
    CHECK(stats.geometry_out == 20000);
    CHECK(stats.pixels_shaded > 0);
    const int drawn = t.count_not(glm::vec4(0.0f));
    CHECK(drawn > 50);
    CHECK(drawn < int(stats.pixels_shaded));  // some were clipped by alpha
    // Depth variant: the same billboards write z / w in (0, 1).
    shaders::GeometryDepthShader d;
    static_cast<GeometryShader&>(d) = s;
    test::ShaderTarget z(128, 72, glm::vec4(1.0f));
    r.draw(d, std::span<const scene::MeshVertex>(snow.vertices),
           test::scene_state(128, 72, {pipeline::Topology::PointList, 0}, raster::CullMode::None), z.targets);
    CHECK(z.count_not(glm::vec4(1.0f)) == drawn);
    for (int y = 0; y < 72; ++y)
        for (int x = 0; x < 128; ++x)
            if (z.at(x, y) != glm::vec4(1.0f)) CHECK((z.at(x, y).x > 0.0f && z.at(x, y).x < 1.0f));
}
