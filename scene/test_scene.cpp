#include "scene/test_scene.hpp"

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat4x4.hpp>

#include "scene/meshes.hpp"

namespace tessera::scene {

namespace {

/// Lambert lighting of a checkered surface, in world space.
struct CheckerLitShader {
    struct PixelIn {
        glm::vec4 position;  // SV_Position
        glm::vec2 tex;
        glm::vec3 normal;
    };
    glm::mat4 world{1.0f}, view{1.0f}, projection{1.0f};
    glm::vec3 light_direction{0.0f, -1.0f, 0.0f};
    glm::vec3 albedo{1.0f};
    float checks = 4.0f;

    PixelIn vertex(const MeshVertex& v) const {
        return {projection * view * world * glm::vec4(v.position, 1.0f), v.tex,
                glm::vec3(world * glm::vec4(v.normal, 0.0f))};
    }
    glm::vec4 pixel(const PixelIn& in) const {
        const glm::vec2 cell = glm::floor(in.tex * checks);
        const float check = (int(cell.x + cell.y) & 1) ? 1.0f : 0.6f;
        const float diffuse = std::max(0.0f, glm::dot(glm::normalize(in.normal), -light_direction));
        const glm::vec3 colour = albedo * check * (0.25f + 0.75f * diffuse);
        return {colour, 1.0f};
    }
};

Mesh ground_plane(float half) {
    Mesh m;
    const glm::vec3 up{0.0f, 1.0f, 0.0f};
    m.vertices = {{{-half, 0.0f, -half}, {0.0f, 1.0f}, up},
                  {{-half, 0.0f, half}, {0.0f, 0.0f}, up},
                  {{half, 0.0f, half}, {1.0f, 0.0f}, up},
                  {{half, 0.0f, -half}, {1.0f, 1.0f}, up}};
    m.indices = {0, 1, 2, 0, 2, 3};  // clockwise seen from above
    return m;
}

}  // namespace

raster::Surface render_test_scene(const TestSceneOptions& options, pipeline::Renderer& renderer,
                                  pipeline::DrawStats* stats) {
    raster::Surface colour(options.width, options.height, raster::Format::R8G8B8A8_UNORM);
    raster::Surface depth(options.width, options.height, raster::Format::D32_FLOAT);
    colour.clear({0.39f, 0.58f, 0.93f, 1.0f});
    depth.clear(glm::vec4(1.0f));

    pipeline::RenderTargets targets;
    targets.color[0] = &colour;
    targets.depth = &depth;
    pipeline::PipelineState state;
    state.viewport = pipeline::full_viewport(options.width, options.height);
    state.rasterizer.fill = options.wireframe ? raster::FillMode::Wireframe : raster::FillMode::Solid;

    CheckerLitShader shader;
    shader.view = glm::lookAt(options.eye, options.eye + options.forward, glm::vec3(0.0f, 1.0f, 0.0f));
    shader.projection =
        glm::perspective(glm::pi<float>() / 4.0f, float(options.width) / float(options.height), 1.0f, 100.0f);
    shader.light_direction = glm::normalize(glm::vec3(0.6f, -1.0f, 0.4f));

    pipeline::DrawStats total;
    const auto draw = [&](const Mesh& mesh, const glm::mat4& world, glm::vec3 albedo, float checks) {
        shader.world = world;
        shader.albedo = albedo;
        shader.checks = checks;
        const std::span<const std::uint32_t> indices(mesh.indices);
        total += renderer.draw(shader, std::span<const MeshVertex>(mesh.vertices), pipeline::IndexBuffer{indices},
                               pipeline::DrawArgs{std::uint32_t(indices.size()), 0, 0}, state, targets);
    };
    draw(ground_plane(6.0f), glm::mat4(1.0f), {0.9f, 0.9f, 0.85f}, 12.0f);
    const Mesh box = cube();
    draw(box, glm::translate(glm::mat4(1.0f), glm::vec3(-1.6f, 1.0f, 0.5f)), {0.9f, 0.45f, 0.3f}, 2.0f);
    const Mesh ball = sphere();
    draw(ball, glm::translate(glm::mat4(1.0f), glm::vec3(1.5f, 1.0f, -0.5f)), {0.35f, 0.55f, 0.9f}, 8.0f);
    if (stats) *stats = total;
    return colour;
}

}  // namespace tessera::scene
