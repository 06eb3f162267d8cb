// DepthShader: the terrain's hull and domain shared with the TessellationQuadShader, z / w as
// grey, and per-pixel depth of the displaced surface drawn end to end.
#include <catch2/catch.hpp>

#include <span>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/pipeline.hpp"
#include "scene/camera.hpp"
#include "shader_harness.hpp"
#include "shaders_cpp/depth_shader.hpp"
#include "shaders_cpp/tessellation_quad_shader.hpp"

using namespace tessera;
using shaders::DepthShader;
using shaders::VertexIn;

namespace {

using Patch = shaders::TerrainTessellation::InputPatch;

Patch patch(float x0, float z0, float x1, float z1) {
    const glm::vec3 n(0, 1, 0);
    const auto uv = [](float x, float z) { return glm::vec2((x + 50.0f) / 100.0f, (z + 50.0f) / 100.0f); };
    return {{VertexIn{{x0, 0, z0}, uv(x0, z0), n}, VertexIn{{x1, 0, z0}, uv(x1, z0), n},
             VertexIn{{x1, 0, z1}, uv(x1, z1), n}, VertexIn{{x0, 0, z1}, uv(x0, z1), n}}};
}

}  // namespace

TEST_CASE("DepthShader: the same hull and domain as the TessellationQuadShader", "[shaders]") {
    const raster::Surface heights = test::r32(3, 2, {0.1f, 0.7f, 0.3f, 0.9f, 0.0f, 0.5f});
    const scene::Camera camera;
    DepthShader depth;
    shaders::TessellationQuadShader terrain;
    for (shaders::TerrainTessellation* t : {static_cast<shaders::TerrainTessellation*>(&depth),
                                            static_cast<shaders::TerrainTessellation*>(&terrain)}) {
        t->heightmap.texture = heights;
        t->matrices.view = camera.view();
        t->matrices.projection = camera.projection();
        t->tessellation.camera_position = camera.position();
    }
    for (const Patch& p : {patch(0, 0, 1, 1), patch(-3, -8, -2, -7), patch(4, 2, 5, 3), patch(0, -30, 1, -29)}) {
        const auto a = depth.patch_constants(p);
        const auto b = terrain.patch_constants(p);
        for (int i = 0; i < 4; ++i) CHECK(a.edges[i] == b.edges[i]);
        CHECK(a.inside[0] == b.inside[0]);
        CHECK(a.inside[1] == b.inside[1]);
        for (const glm::vec2 uv : {glm::vec2(0.0f), glm::vec2(0.25f, 0.75f), glm::vec2(1.0f, 0.5f)}) {
            const auto d = depth.domain(a, uv, p);
            CHECK(d.position == terrain.domain(b, uv, p).position);
            CHECK(d.depth_position == d.position);
        }
    }
    // Vertex: alters nothing.
    const VertexIn v{{1, 2, 3}, {0.5f, 0.25f}, {0, 1, 0}};
    const VertexIn out = depth.vertex(v);
    CHECK(out.position == v.position);
    CHECK(out.tex == v.tex);
    CHECK(out.normal == v.normal);
}

TEST_CASE("DepthShader pixel: z / w in x, y and z, one in w", "[shaders]") {
    DepthShader s;
    const DepthShader::PixelIn in{glm::vec4(3, 4, 0.9f, 7), glm::vec4(1, 2, 3, 4)};
    CHECK(s.pixel(in) == glm::vec4(0.75f, 0.75f, 0.75f, 1.0f));
}

TEST_CASE("DepthShader end to end: the depth of the displaced surface at every pixel", "[shaders]") {
    // A 2 x 1 heightmap 0, 1 is linear in u between its texel centres: over x in [-2, 2]
    // (u in [0.48, 0.52]) the height is (2 u - 0.5) * 8 = 4 + 0.16 x, a plane, whatever the
    // tessellation.
    const raster::Surface heights = test::r32(2, 1, {0.0f, 1.0f});
    DepthShader s;
    s.heightmap.texture = heights;
    s.matrices.view = glm::lookAt(glm::vec3(0, 10, 0), glm::vec3(0, 0, 0), glm::vec3(0, 0, 1));
    s.matrices.projection = glm::ortho(-4.0f, 4.0f, -4.0f, 4.0f, 1.0f, 20.0f);
    s.tessellation.camera_position = glm::vec3(0, 100, 0);
    s.validate();
    std::vector<VertexIn> grid;
    for (int j = -2; j < 2; ++j)
        for (int i = -2; i < 2; ++i)
            for (const VertexIn& v : patch(float(i), float(j), float(i + 1), float(j + 1)).points) grid.push_back(v);
    test::ShaderTarget t(32, 32, glm::vec4(1.0f));
    pipeline::Renderer r;
    const auto stats = r.draw(s, std::span<const VertexIn>(grid),
                              test::scene_state(32, 32, pipeline::PrimitiveTopology::patch_list(4)), t.targets);
    CHECK(stats.primitives == 16);
    int covered = 0;
    for (int y = 0; y < 32; ++y) {
        for (int x = 0; x < 32; ++x) {
            const glm::vec4 c = t.at(x, y);
            if (x < 8 || x >= 24 || y < 8 || y >= 24) {
                CHECK(c == glm::vec4(1.0f));
                continue;
            }
            ++covered;
            const float wx = -4.0f + (float(x) + 0.5f) / 4.0f;
            const float height = 4.0f + 0.16f * wx;
            INFO("pixel " << x << ", " << y);
            CHECK(c.x == Approx((10.0f - height - 1.0f) / 19.0f).epsilon(1e-5));
            CHECK(c.y == c.x);
            CHECK(c.z == c.x);
            CHECK(c.w == 1.0f);
            CHECK(t.depth.load_depth(x, y) == Approx(c.x).epsilon(1e-6));
        }
    }
    CHECK(covered == 256);
}
