// LightShader: two lights (directional and point with range and attenuation), ambient only when
// facing away, the Blinn-Phong specular that stays white, and a lit sphere drawn end to end.
#include <catch2/catch.hpp>

#include <cmath>
#include <span>
#include <stdexcept>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/pipeline.hpp"
#include "scene/meshes.hpp"
#include "shader_harness.hpp"
#include "shaders_cpp/light_shader.hpp"

using namespace tessera;
using shaders::LightShader;

namespace {

/// A pixel at world position p with normal n, seen from view_direction v (not normalised).
LightShader::PixelIn at(glm::vec3 p, glm::vec3 n = {0, 1, 0}, glm::vec3 v = {0, 1, 0}) {
    return {glm::vec4(0.0f), {0.5f, 0.5f}, n, p, v};
}

/// Light 0 and light 1 off (black), white texture, no specular.
struct Lights {
    raster::Surface white = test::solid_rgba(1, 1, glm::vec4(1.0f));
    LightShader shader;
    Lights() {
        shader.texture = white;
        shader.lights.specular_colour = glm::vec3(0.0f);
    }
    LightShader::LightBuffer& l() { return shader.lights; }
    glm::vec3 rgb(const LightShader::PixelIn& in) const { return glm::vec3(test::call_pixel(shader, in)); }
};

void check_rgb(glm::vec3 actual, glm::vec3 expected, double eps = 1e-6) {
    CHECK(actual.x == Approx(expected.x).margin(eps));
    CHECK(actual.y == Approx(expected.y).margin(eps));
    CHECK(actual.z == Approx(expected.z).margin(eps));
}

}  // namespace

TEST_CASE("LightShader vertex: world position, world normal and view direction", "[shaders]") {
    LightShader s;
    s.matrices.world = glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3)) *
                       glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), glm::vec3(0, 0, 1));
    s.camera.camera_position = glm::vec3(0, 0, -10);
    const auto out = s.vertex(shaders::VertexIn{{1, 0, 0}, {0.25f, 0.75f}, {2, 0, 0}});
    // Rotated 90 degrees about z: (1, 0, 0) -> (0, 1, 0), then translated.
    CHECK(out.world_position.x == Approx(1.0f));
    CHECK(out.world_position.y == Approx(3.0f));
    CHECK(out.world_position.z == Approx(3.0f));
    CHECK(out.normal.x == Approx(0.0f).margin(1e-7));
    CHECK(out.normal.y == Approx(1.0f));  // normalised
    CHECK(out.view_direction.x == Approx(-1.0f));
    CHECK(out.view_direction.y == Approx(-3.0f));
    CHECK(out.view_direction.z == Approx(-13.0f));
    CHECK(out.tex == glm::vec2(0.25f, 0.75f));
    CHECK(out.position == glm::vec4(out.world_position, 1.0f));  // identity view and projection
}

TEST_CASE("LightShader: a directional light against a point light at known positions", "[shaders]") {
    Lights t;
    // Light 0 directional from straight above, light 1 a point light at (0, 4, 0).
    t.l().diffuse_colour = {glm::vec3(1.0f, 0.5f, 0.25f), glm::vec3(0.5f, 0.25f, 1.0f)};
    t.l().light_direction = {glm::vec3(0, -1, 0), glm::vec3(0.0f)};
    t.l().light_position = {glm::vec3(100.0f), glm::vec3(0, 4, 0)};  // light 0's position is unused
    t.l().range = {0.0f, 25.0f};  // range and attenuation do not apply to the directional light
    t.l().attenuation = {glm::vec3(5.0f, 5.0f, 5.0f), glm::vec3(1.0f, 0.125f, 0.0f)};

    SECTION("the directional light alone: N . -direction, anywhere, unattenuated") {
        t.l().diffuse_colour[1] = glm::vec3(0.0f);
        check_rgb(t.rgb(at({3, 0, 0})), {1.0f, 0.5f, 0.25f});
        check_rgb(t.rgb(at({300, -50, 70})), {1.0f, 0.5f, 0.25f});
        // A surface tilted 60 degrees from the light: cos 60.
        check_rgb(t.rgb(at({3, 0, 0}, {std::sqrt(3.0f) / 2.0f, 0.5f, 0})), {0.5f, 0.25f, 0.125f});
    }
    SECTION("the point light alone: from its position, attenuated 1 / (1 + 0.125 d)") {
        t.l().diffuse_colour[0] = glm::vec3(0.0f);
        // At (3, 0, 0): d = 5, to the light (-3, 4, 0) / 5, intensity 0.8, attenuation 1 / 1.625.
        const float k = 0.8f / 1.625f;
        check_rgb(t.rgb(at({3, 0, 0})), glm::vec3(0.5f, 0.25f, 1.0f) * k);
        // Facing the light squarely at (0, 0, 0): d = 4, intensity 1, attenuation 1 / 1.5.
        check_rgb(t.rgb(at({0, 0, 0})), glm::vec3(0.5f, 0.25f, 1.0f) / 1.5f);
    }
    SECTION("both lights add, and the sum saturates before the texture") {
        const float k = 0.8f / 1.625f;
        check_rgb(t.rgb(at({3, 0, 0})), {1.0f, 0.5f + 0.25f * k, std::min(1.0f, 0.25f + 1.0f * k)});
    }
}

TEST_CASE("LightShader: attenuation with distance, nothing beyond the range", "[shaders]") {
    Lights t;
    t.l().diffuse_colour = {glm::vec3(0.0f), glm::vec3(1.0f)};
    t.l().light_direction = {glm::vec3(0, -1, 0), glm::vec3(0.0f)};
    t.l().light_position[1] = glm::vec3(0, 0, 0);
    t.l().range[1] = 25.0f;
    t.l().attenuation[1] = glm::vec3(1.0f, 0.125f, 0.0f);
    // Points straight below the light, facing it: intensity 1, so the value is the attenuation.
    float previous = 2.0f;
    for (const float d : {0.5f, 2.0f, 10.0f, 24.9f, 25.0f}) {
        INFO("distance " << d);
        const float value = t.rgb(at({0, -d, 0})).x;
        CHECK(value == Approx(1.0f / (1.0f + 0.125f * d)).epsilon(1e-6));
        CHECK(value < previous);
        previous = value;
    }
    CHECK(t.rgb(at({0, -25.01f, 0})) == glm::vec3(0.0f));  // beyond the range
    // The quadratic term.
    t.l().attenuation[1] = glm::vec3(0.5f, 0.0f, 0.25f);
    CHECK(t.rgb(at({0, -4, 0})).x == Approx(1.0f / (0.5f + 0.25f * 16.0f)));
    // Ambient stays beyond the range.
    t.l().ambient_colour = {glm::vec3(0.1f), glm::vec3(0.05f)};
    check_rgb(t.rgb(at({0, -30, 0})), glm::vec3(0.15f));
}

TEST_CASE("LightShader: ambient only when facing away from both lights", "[shaders]") {
    Lights t;
    t.shader.lights.specular_colour = glm::vec3(1.0f);  // the specular is off there too
    const raster::Surface tex = test::solid_rgba(1, 1, glm::vec4(0.5f, 1.0f, 0.25f, 1.0f));
    t.shader.texture = tex;
    t.l().ambient_colour = {glm::vec3(0.2f, 0.2f, 0.25f), glm::vec3(0.1f, 0.0f, 0.0f)};
    t.l().diffuse_colour = {glm::vec3(1.0f), glm::vec3(1.0f)};
    t.l().light_direction = {glm::vec3(0, -1, 0), glm::vec3(0.0f)};
    t.l().light_position[1] = glm::vec3(0, 5, 0);
    // Normal down, below both lights, seen from below.
    const glm::vec4 c = test::call_pixel(t.shader, at({1, 0, 1}, {0, -1, 0}, {0, -3, 0}));
    CHECK(c == glm::vec4(0.3f * 0.5f, 0.2f * 1.0f, 0.25f * 0.25f, 1.0f));
}

TEST_CASE("LightShader: the Blinn-Phong specular (power 32) is white under a white light", "[shaders]") {
    const double pi = 3.14159265358979;
    Lights t;
    const raster::Surface red = test::solid_rgba(1, 1, glm::vec4(1.0f, 0.0f, 0.0f, 1.0f));
    t.shader.texture = red;  // the seed's sphere turned red: a red texture must not tint the highlight
    t.l() = {};
    t.l().diffuse_colour = {glm::vec3(0.5f), glm::vec3(0.0f)};
    // Light 1 off: a point light with range 0 (a black light would still add its highlight).
    t.l().light_direction = {glm::vec3(0, -1, 0), glm::vec3(0.0f)};
    t.l().range[1] = 0.0f;
    CHECK(t.l().specular_colour == glm::vec3(1.0f));
    CHECK(t.l().specular_power == 32.0f);
    // Seen from straight along the reflection: N . H = 1, full white highlight.
    CHECK(test::call_pixel(t.shader, at({0, 0, 0}, {0, 1, 0}, {0, 7, 0})) == glm::vec4(1.0f));
    for (const double angle_deg : {10.0, 20.0, 35.0}) {
        INFO("view " << angle_deg << " degrees from the normal");
        const double a = angle_deg * pi / 180.0;
        const glm::vec4 c =
            test::call_pixel(t.shader, at({0, 0, 0}, {0, 1, 0}, {float(std::sin(a)) * 4.0f, float(std::cos(a)) * 4.0f, 0}));
        // H is halfway between L = up and V: a / 2 from the normal.
        const double spec = std::pow(std::cos(a / 2.0), 32.0);
        CHECK(c.y == c.z);  // white: the same in every channel not covered by the texture
        CHECK(c.y == Approx(spec).epsilon(1e-4));
        CHECK(c.x == Approx(std::min(1.0, 0.5 + spec)).epsilon(1e-4));
    }
    // Under an orange light the highlight is still the specular colour's.
    t.l().diffuse_colour[0] = glm::vec3(1.0f, 0.6f, 0.3f);
    const glm::vec4 c = test::call_pixel(t.shader, at({0, 0, 0}, {0, 1, 0}, {0.5f, 3.0f, 0}));
    CHECK(c.y == c.z);
    CHECK(c.y > 0.5f);
    // Light from behind: no highlight.
    t.l().light_direction[0] = glm::vec3(0, 1, 0);
    CHECK(test::call_pixel(t.shader, at({0, 0, 0}, {0, 1, 0}, {0, 7, 0})) == glm::vec4(0, 0, 0, 1));
}

TEST_CASE("LightShader: validate names the bad value", "[shaders]") {
    LightShader s;
    CHECK_NOTHROW(s.validate());
    s.lights.attenuation[1] = glm::vec3(0.0f, 0.125f, 0.0f);
    CHECK_THROWS_WITH(s.validate(), Catch::Contains("LightShader") && Catch::Contains("attenuation"));
    s.lights.attenuation[1] = glm::vec3(1.0f, 0.0f, 0.0f);
    s.lights.range[0] = std::nanf("");
    CHECK_THROWS_WITH(s.validate(), Catch::Contains("range") && Catch::Contains("nan"));
}

TEST_CASE("LightShader end to end: a sphere lit from the camera's side, white highlight at its centre", "[shaders]") {
    const scene::Mesh sphere = scene::sphere();
    const raster::Surface white = test::solid_rgba(1, 1, glm::vec4(1.0f));
    LightShader s;
    s.texture = white;
    s.matrices.view = glm::lookAt(glm::vec3(0, 0, -5), glm::vec3(0, 0, 0), glm::vec3(0, 1, 0));
    s.matrices.projection = glm::perspective(glm::pi<float>() / 4.0f, 1.0f, 1.0f, 100.0f);
    s.camera.camera_position = glm::vec3(0, 0, -5);
    s.lights.ambient_colour = {glm::vec3(0.1f), glm::vec3(0.0f)};
    s.lights.diffuse_colour = {glm::vec3(0.6f), glm::vec3(0.0f)};
    s.lights.light_direction = {glm::vec3(0, 0, 1), glm::vec3(0, 0, 1)};  // travelling away from the camera
    s.validate();
    test::ShaderTarget t(33, 33, glm::vec4(0, 0, 0, 0));
    pipeline::Renderer r;
    const auto stats = r.draw(s, std::span<const scene::MeshVertex>(sphere.vertices),
                              pipeline::IndexBuffer(std::span<const std::uint32_t>(sphere.indices)),
                              pipeline::DrawArgs{std::uint32_t(sphere.indices.size()), 0, 0},
                              test::scene_state(33, 33, {pipeline::Topology::TriangleList, 0}), t.targets);
    CHECK(stats.culled > 0);  // the far half faces away
    // The centre sees N = L = V: saturate(0.1 + 0.6) + 1 -> white.
    const glm::vec4 centre = t.at(16, 16);
    CHECK(centre.x == Approx(1.0f).margin(1e-3));
    CHECK(centre.y == centre.x);
    CHECK(centre.z == centre.x);
    // The sphere covers a disc of radius 16.5 tan(asin 0.2) / tan(pi / 8) = 8.1 pixels.
    for (int y = 0; y < 33; ++y) {
        for (int x = 0; x < 33; ++x) {
            const float r2 = float((x - 16) * (x - 16) + (y - 16) * (y - 16));
            const glm::vec4 c = t.at(x, y);
            INFO("pixel " << x << ", " << y);
            if (r2 < 6.5f * 6.5f) {
                CHECK(c.w == Approx(1.0f));  // bilinear weights of the 1 x 1 texture sum to 1 within rounding
                CHECK(c.x >= 0.1f);          // at least the ambient
                CHECK(c.x == c.y);           // white light on white: grey levels only
                CHECK(c.x <= centre.x);      // nothing brighter than the highlight
            }
            if (r2 > 9.5f * 9.5f) CHECK(c == glm::vec4(0.0f));
        }
    }
    // Towards the rim the light falls off.
    CHECK(t.at(16 + 7, 16).x < t.at(16 + 3, 16).x);
}
