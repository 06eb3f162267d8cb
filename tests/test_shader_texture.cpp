// TextureShader: the vertex stage's outputs, and a render texture drawn 1:1 on the full-screen
// orthographic quad reproduces every texel exactly.
#include <catch2/catch.hpp>

#include <span>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/pipeline.hpp"
#include "scene/meshes.hpp"
#include "shader_harness.hpp"
#include "shaders_cpp/texture_shader.hpp"

using namespace tessera;
using shaders::TextureShader;

TEST_CASE("TextureShader vertex: position, texture coordinate, world normal normalised", "[shaders]") {
    TextureShader s;
    s.matrices.world = glm::translate(glm::mat4(1.0f), glm::vec3(0, 0, 2)) * glm::scale(glm::mat4(1.0f), glm::vec3(3.0f));
    const auto out = s.vertex(shaders::VertexIn{{1, 1, 0}, {0.25f, 0.5f}, {0, 0, -1}});
    CHECK(out.position == glm::vec4(3, 3, 2, 1));
    CHECK(out.tex == glm::vec2(0.25f, 0.5f));
    CHECK(out.normal == glm::vec3(0, 0, -1));
    // The pixel stage returns the texture's colour.
    const raster::Surface tex = test::solid_rgba(1, 1, glm::vec4(0.1f, 0.2f, 0.3f, 0.4f));
    s.texture = tex;
    CHECK(test::call_pixel(s, out) == glm::vec4(0.1f, 0.2f, 0.3f, 0.4f));
}

TEST_CASE("TextureShader end to end: the full-screen quad and triangle show each texel at its pixel", "[shaders]") {
    const bool triangle = GENERATE(false, true);
    for (const auto& [w, h] : {std::pair{16, 9}, std::pair{37, 21}, std::pair{1280, 720}}) {
        INFO(w << " x " << h << (triangle ? ", the triangle" : ", the quad"));
        raster::Surface tex(w, h, raster::Format::R32G32B32A32_FLOAT);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) tex.store(x, y, glm::vec4(float(x), float(y), float(x * y) / 7.0f, 1.0f));
        const scene::Mesh quad = triangle ? scene::fullscreen_triangle(w, h) : scene::fullscreen_quad(w, h);
        TextureShader s;
        s.matrices.projection = scene::orthographic_pixels(w, h);
        s.texture = tex;
        s.validate();
        test::ShaderTarget t(w, h, glm::vec4(-1.0f));
        pipeline::Renderer r;
        r.draw(s, std::span<const scene::MeshVertex>(quad.vertices),
               pipeline::IndexBuffer(std::span<const std::uint32_t>(quad.indices)), pipeline::DrawArgs{std::uint32_t(quad.indices.size()), 0, 0},
               test::scene_state(w, h, {pipeline::Topology::TriangleList, 0}, raster::CullMode::None), t.targets);
        int wrong = 0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) wrong += t.at(x, y) != tex.load(x, y);
        CHECK(wrong == 0);
    }
}
