// The input assembler: topologies, strips and restarts, index formats, base vertex, the vertex
// cache, and indices out of range.
#include <catch2/catch.hpp>

#include <stdexcept>
#include <vector>

#include "pipeline/input_assembler.hpp"
#include "raster_harness.hpp"

using namespace tessera;
using pipeline::Assembly;
using pipeline::DrawArgs;
using pipeline::IndexBuffer;
using pipeline::PrimitiveTopology;
using pipeline::Topology;

namespace {

std::vector<std::uint32_t> vertices_of(const Assembly& a) {
    std::vector<std::uint32_t> v;
    for (std::uint32_t slot : a.primitives) v.push_back(a.shade[slot]);
    return v;
}

}  // namespace

TEST_CASE("triangle strips keep their winding and restart at the cut index", "[input-assembler]") {
    Assembly a;
    pipeline::assemble({Topology::TriangleStrip, 0}, IndexBuffer{}, DrawArgs{5, 0, 0}, 5, a);
    CHECK(vertices_of(a) == std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4});
    const std::vector<std::uint16_t> idx{0, 1, 2, 3, 0xFFFF, 4, 5, 6};
    pipeline::assemble({Topology::TriangleStrip, 0}, IndexBuffer{std::span<const std::uint16_t>(idx)},
                       DrawArgs{8, 0, 0}, 7, a);
    CHECK(vertices_of(a) == std::vector<std::uint32_t>{0, 1, 2, 1, 3, 2, 4, 5, 6});
    pipeline::assemble({Topology::LineStrip, 0}, IndexBuffer{}, DrawArgs{4, 0, 0}, 4, a);
    CHECK(vertices_of(a) == std::vector<std::uint32_t>{0, 1, 1, 2, 2, 3});
}

TEST_CASE("lists, points, patches, start index and base vertex", "[input-assembler]") {
    Assembly a;
    const std::vector<std::uint32_t> idx{9, 0, 1, 2, 2, 1, 3, 7};
    pipeline::assemble({Topology::TriangleList, 0}, IndexBuffer{std::span<const std::uint32_t>(idx)},
                       DrawArgs{6, 1, 10}, 20, a);
    CHECK(vertices_of(a) == std::vector<std::uint32_t>{10, 11, 12, 12, 11, 13});
    // The vertex cache: 6 indices, 4 distinct vertices shaded, each once.
    CHECK(a.shade == std::vector<std::uint32_t>{10, 11, 12, 13});
    pipeline::assemble({Topology::PointList, 0}, IndexBuffer{}, DrawArgs{3, 2, 0}, 5, a);
    CHECK(vertices_of(a) == std::vector<std::uint32_t>{2, 3, 4});
    pipeline::assemble(PrimitiveTopology::patch_list(4), IndexBuffer{}, DrawArgs{9, 0, 0}, 9, a);
    CHECK(a.vertices_per_primitive == 4);
    CHECK(a.primitives.size() == 8);  // the ninth vertex makes no whole patch
    CHECK_THROWS_AS(pipeline::assemble(PrimitiveTopology::patch_list(33), IndexBuffer{}, DrawArgs{33, 0, 0}, 33, a),
                    std::invalid_argument);
}

TEST_CASE("an index outside the vertex buffer is an error before anything is drawn", "[input-assembler]") {
    Assembly a;
    const std::vector<std::uint16_t> idx{0, 1, 5};
    try {
        pipeline::assemble({Topology::TriangleList, 0}, IndexBuffer{std::span<const std::uint16_t>(idx)},
                           DrawArgs{3, 0, 0}, 4, a);
        FAIL("no exception");
    } catch (const std::out_of_range& e) {
        CHECK(std::string(e.what()).find("index 5 at position 2") != std::string::npos);
    }
    CHECK_THROWS_AS(pipeline::assemble({Topology::TriangleList, 0}, IndexBuffer{std::span<const std::uint16_t>(idx)},
                                       DrawArgs{3, 0, -1}, 10, a),
                    std::out_of_range);  // 0 + base -1
    CHECK_THROWS_AS(pipeline::assemble({Topology::TriangleList, 0}, IndexBuffer{std::span<const std::uint16_t>(idx)},
                                       DrawArgs{3, 1, 0}, 10, a),
                    std::out_of_range);  // past the index buffer

    // Through a draw: the target stays untouched.
    raster::Surface target(4, 4, raster::Format::R32_FLOAT);
    target.clear(glm::vec4(0.0f));
    pipeline::RenderTargets targets;
    targets.color[0] = &target;
    const auto state = test::counting_state(4, 4, Topology::TriangleList);
    const std::vector<test::PositionVertex> v{{{-1, -1, 0.5f, 1}}, {{-1, 1, 0.5f, 1}}, {{1, 1, 0.5f, 1}}};
    const std::vector<std::uint16_t> good_then_bad{0, 1, 2, 0, 1, 3};
    pipeline::Renderer renderer;
    CHECK_THROWS_AS(renderer.draw(test::CountingShader{}, std::span<const test::PositionVertex>(v),
                                  IndexBuffer{std::span<const std::uint16_t>(good_then_bad)}, DrawArgs{6, 0, 0}, state,
                                  targets),
                    std::out_of_range);
    CHECK(test::read_counts(target).total() == 0);
}

TEST_CASE("indexed strips draw a quad once and shade each vertex once", "[input-assembler]") {
    auto state = test::counting_state(8, 8, Topology::TriangleStrip);
    state.rasterizer.cull = raster::CullMode::Back;
    // A strip over 4 corners: both triangles clockwise on screen, so both survive back-face culling.
    const std::vector<test::PositionVertex> v{{{-1, 1, 0.5f, 1}}, {{1, 1, 0.5f, 1}}, {{-1, -1, 0.5f, 1}},
                                              {{1, -1, 0.5f, 1}}};
    const std::vector<std::uint32_t> idx{0, 1, 2, 3};
    raster::Surface target(8, 8, raster::Format::R32_FLOAT);
    target.clear(glm::vec4(0.0f));
    pipeline::RenderTargets targets;
    targets.color[0] = &target;
    pipeline::Renderer renderer;
    const auto stats = renderer.draw(test::CountingShader{}, std::span<const test::PositionVertex>(v),
                                     IndexBuffer{std::span<const std::uint32_t>(idx)}, DrawArgs{4, 0, 0}, state, targets);
    CHECK(stats.vertices_shaded == 4);
    CHECK(stats.culled == 0);
    const test::Coverage c = test::read_counts(target);
    CHECK(c.total() == 64);
    CHECK(c.max() == 1);
    // Front-face culling removes both; FrontCounterClockwise flips what is front.
    state.rasterizer.cull = raster::CullMode::Front;
    target.clear(glm::vec4(0.0f));
    CHECK(renderer.draw(test::CountingShader{}, std::span<const test::PositionVertex>(v),
                        IndexBuffer{std::span<const std::uint32_t>(idx)}, DrawArgs{4, 0, 0}, state, targets)
              .culled == 2);
    state.rasterizer.front_counter_clockwise = true;
    CHECK(renderer.draw(test::CountingShader{}, std::span<const test::PositionVertex>(v),
                        IndexBuffer{std::span<const std::uint32_t>(idx)}, DrawArgs{4, 0, 0}, state, targets)
              .culled == 0);
}

TEST_CASE("bad targets and degenerate input get clear errors or defined results", "[input-assembler]") {
    CHECK_THROWS_AS(raster::Surface(0, 0, raster::Format::R8G8B8A8_UNORM), std::invalid_argument);
    CHECK_THROWS_AS(raster::Surface(16385, 16, raster::Format::R8G8B8A8_UNORM), std::invalid_argument);
    CHECK_NOTHROW(raster::Surface(16384, 1, raster::Format::R8_UNORM));
    raster::Surface a(8, 8, raster::Format::R8G8B8A8_UNORM), b(8, 4, raster::Format::D32_FLOAT);
    pipeline::RenderTargets targets;
    targets.color[0] = &a;
    targets.depth = &b;
    CHECK_THROWS_WITH(pipeline::validate_targets(targets), Catch::Contains("8 x 4"));
    targets.depth = nullptr;
    targets.color[1] = &b;
    CHECK_THROWS_WITH(pipeline::validate_targets(targets), Catch::Contains("depth format"));
    CHECK_THROWS_AS(pipeline::validate_targets(pipeline::RenderTargets{}), std::invalid_argument);

    // A zero-area triangle draws nothing and counts as culled.
    auto state = test::counting_state(8, 8, Topology::TriangleList);
    pipeline::DrawStats stats;
    const std::vector<glm::vec4> flat{{-1, -1, 0.5f, 1}, {0, 0, 0.5f, 1}, {1, 1, 0.5f, 1}};
    CHECK(test::cover_clip(8, 8, flat, state, &stats).total() == 0);
    CHECK(stats.culled == 1);
    // A NaN viewport is rejected before drawing.
    state.viewport.width = std::numeric_limits<float>::quiet_NaN();
    CHECK_THROWS_WITH(test::cover_clip(8, 8, flat, state), Catch::Contains("Width"));
}
