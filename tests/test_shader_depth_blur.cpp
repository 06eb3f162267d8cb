// DepthBlurShader: position through world, view and projection, z / w as grey; a drawn object's
// grey equals its depth buffer.
#include <catch2/catch.hpp>

#include <cmath>
#include <span>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/pipeline.hpp"
#include "scene/meshes.hpp"
#include "shader_harness.hpp"
#include "shaders_cpp/depth_blur_shader.hpp"

using namespace tessera;
using shaders::DepthBlurShader;

TEST_CASE("DepthBlurShader vertex and pixel", "[shaders]") {
    DepthBlurShader s;
    s.matrices.world = glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3));
    s.matrices.view = glm::scale(glm::mat4(1.0f), glm::vec3(2.0f));
    s.matrices.projection = glm::mat4(1.0f);
    s.matrices.projection[2][3] = 1.0f;  // w = z
    const auto out = s.vertex(shaders::VertexIn{{1, 0, 1}, {0, 0}, {0, 1, 0}});
    // world (2, 2, 4), view (4, 4, 8), projection w = 8 + 1.
    CHECK(out.position == glm::vec4(4, 4, 8, 9));
    CHECK(out.depth_position == out.position);
    CHECK(s.pixel(out) == glm::vec4(8.0f / 9.0f, 8.0f / 9.0f, 8.0f / 9.0f, 1.0f));
    CHECK_NOTHROW(s.validate());
    s.matrices.view[1][1] = std::nanf("");
    CHECK_THROWS_WITH(s.validate(), Catch::Contains("DepthBlurShader") && Catch::Contains("view matrix"));
}

TEST_CASE("DepthBlurShader end to end: a cube's grey is its depth", "[shaders]") {
    const scene::Mesh cube = scene::cube();
    DepthBlurShader s;
    s.matrices.world = glm::rotate(glm::mat4(1.0f), 0.6f, glm::normalize(glm::vec3(1, 1, 0)));
    s.matrices.view = glm::lookAt(glm::vec3(0, 0, -5), glm::vec3(0, 0, 0), glm::vec3(0, 1, 0));
    s.matrices.projection = glm::perspective(glm::pi<float>() / 4.0f, 1.0f, 1.0f, 100.0f);
    test::ShaderTarget t(24, 24, glm::vec4(1.0f));
    pipeline::Renderer r;
    r.draw(s, std::span<const scene::MeshVertex>(cube.vertices),
           pipeline::IndexBuffer(std::span<const std::uint32_t>(cube.indices)),
           pipeline::DrawArgs{std::uint32_t(cube.indices.size()), 0, 0},
           test::scene_state(24, 24, {pipeline::Topology::TriangleList, 0}), t.targets);
    int covered = 0;
    for (int y = 0; y < 24; ++y) {
        for (int x = 0; x < 24; ++x) {
            const glm::vec4 c = t.at(x, y);
            const float depth = t.depth.load_depth(x, y);
            if (depth == 1.0f) {
                CHECK(c == glm::vec4(1.0f));
                continue;
            }
            ++covered;
            INFO("pixel " << x << ", " << y);
            CHECK(c.x == Approx(depth).epsilon(1e-5));
            CHECK(c.x > 0.0f);
            CHECK(c.w == 1.0f);
        }
    }
    CHECK(covered > 50);
    CHECK(t.at(12, 12) != glm::vec4(1.0f));  // the centre is covered
}
