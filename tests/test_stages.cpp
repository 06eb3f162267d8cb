// Hull, tessellator and domain stages, and the geometry stage with its streams, through draw().
#include <catch2/catch.hpp>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <glm/common.hpp>
#include <glm/vec2.hpp>

#include "pipeline/pipeline.hpp"
#include "quad_patch.hpp"
#include "raster_harness.hpp"

using namespace tessera;
using test::PositionVertex;

namespace {

pipeline::PipelineState counting(int w, int h, pipeline::PrimitiveTopology topology) {
    auto state = test::counting_state(w, h, topology.kind);
    state.topology = topology;
    return state;
}

struct Target {
    raster::Surface surface;
    pipeline::RenderTargets targets;
    explicit Target(int w, int h) : surface(w, h, raster::Format::R32_FLOAT) {
        surface.clear(glm::vec4(0.0f));
        targets.color[0] = &surface;
    }
};

/// Expands each point into a quad of 2 x 2 pixels' worth of NDC around it.
struct PointToQuad {
    static constexpr const char* name = "PointToQuad";
    static constexpr int max_vertex_count = 4;
    float half = 0.25f;  // in NDC
    PositionVertex vertex(const PositionVertex& v) const { return v; }
    void geometry(const std::array<PositionVertex, 1>& p, pipeline::TriangleStream<PositionVertex>& out) const {
        const glm::vec4 c = p[0].position;
        out.Append({c + glm::vec4(-half, half, 0, 0)});
        out.Append({c + glm::vec4(half, half, 0, 0)});
        out.Append({c + glm::vec4(-half, -half, 0, 0)});
        out.Append({c + glm::vec4(half, -half, 0, 0)});
    }
    glm::vec4 pixel(const PositionVertex&) const { return glm::vec4(1.0f); }
};

/// PointToQuad with room for 20,000 vertices a point: its list does not fit a batch of the
/// front end's geometry_batch_bytes, so each batch is one point.
struct RoomyPointToQuad : PointToQuad {
    static constexpr int max_vertex_count = 20000;
};
static_assert(pipeline::TriangleStream<PositionVertex>::capacity_for(RoomyPointToQuad::max_vertex_count) *
                  sizeof(PositionVertex) > pipeline::geometry_batch_bytes);

struct EmitsNothing {
    static constexpr int max_vertex_count = 3;
    PositionVertex vertex(const PositionVertex& v) const { return v; }
    void geometry(const std::array<PositionVertex, 3>&, pipeline::TriangleStream<PositionVertex>&) const {}
    glm::vec4 pixel(const PositionVertex&) const { return glm::vec4(1.0f); }
};

struct Overflowing {
    static constexpr const char* name = "Overflowing";
    static constexpr int max_vertex_count = 3;
    PositionVertex vertex(const PositionVertex& v) const { return v; }
    void geometry(const std::array<PositionVertex, 3>& t, pipeline::TriangleStream<PositionVertex>& out) const {
        for (int i = 0; i < 4; ++i) out.Append(t[std::size_t(i % 3)]);
    }
    glm::vec4 pixel(const PositionVertex&) const { return glm::vec4(1.0f); }
};

/// A quad patch whose corners come in the docs/scene.md order; the domain stage places points
/// bilinearly. Factors are set per patch through the patch's first corner's z... kept simple:
/// every patch gets `edge` on all edges except that edge factors can be overridden per patch
/// via the control point's w-less data below.
struct QuadPatchVertex {
    glm::vec4 position;
    float factors[6];  // edges 0..3, inside 0..1
};

struct PlainQuadShader : test::QuadPatch<> {
    struct Constants {
        float edges[4];
        float inside[2];
    };
    QuadPatchVertex vertex(const QuadPatchVertex& v) const { return v; }
    PositionVertex hull(const pipeline::InputPatch<QuadPatchVertex, 4>& patch, int id) const {
        return {patch[std::size_t(id)].position};
    }
    Constants patch_constants(const pipeline::InputPatch<QuadPatchVertex, 4>& patch) const {
        const float* f = patch[0].factors;
        return {{f[0], f[1], f[2], f[3]}, {f[4], f[5]}};
    }
    PositionVertex domain(const Constants&, const glm::vec2& uv, const pipeline::OutputPatch<PositionVertex, 4>& p) const {
        const glm::vec4 a = glm::mix(p[0].position, p[1].position, uv.x);
        const glm::vec4 b = glm::mix(p[3].position, p[2].position, uv.x);
        return {glm::mix(a, b, uv.y)};
    }
    glm::vec4 pixel(const PositionVertex&) const { return glm::vec4(1.0f); }
};

}  // namespace

TEST_CASE("a geometry stage expands points into quads", "[stages]") {
    Target t(16, 16);
    const std::vector<PositionVertex> points{{{-0.5f, 0.5f, 0.5f, 1.0f}}, {{0.5f, -0.5f, 0.5f, 1.0f}}};
    pipeline::Renderer r;
    const auto stats = r.draw(PointToQuad{}, std::span<const PositionVertex>(points),
                              counting(16, 16, {pipeline::Topology::PointList, 0}), t.targets);
    CHECK(stats.geometry_out == 4);  // a strip of 4 vertices is 2 triangles per point
    const test::Coverage c = test::read_counts(t.surface);
    // Each quad spans 0.5 NDC = 4 pixels square, centred on a pixel corner: 16 pixels once.
    CHECK(c.total() == 32);
    CHECK(c.max() == 1);
    CHECK(c.at(4, 4) == 1);   // around (4, 4) in pixels
    CHECK(c.at(12, 12) == 1);
}

TEST_CASE("a geometry stage with a large maxvertexcount draws what one with a small one does", "[stages]") {
    std::vector<PositionVertex> points;
    for (int i = 0; i < 70; ++i) {
        points.push_back({{-0.9f + 0.025f * float(i), 0.8f - 0.02f * float(i % 7), 0.5f, 1.0f}});
    }
    pipeline::Renderer r;
    Target small(64, 64), roomy(64, 64);
    const auto a = r.draw(PointToQuad{0.05f}, std::span<const PositionVertex>(points),
                          counting(64, 64, {pipeline::Topology::PointList, 0}), small.targets);
    RoomyPointToQuad big;
    big.half = 0.05f;
    const auto b = r.draw(big, std::span<const PositionVertex>(points),
                          counting(64, 64, {pipeline::Topology::PointList, 0}), roomy.targets);
    CHECK(a.geometry_out == 140);
    CHECK(b.geometry_out == 140);
    CHECK(test::read_counts(small.surface).total() > 0);
    CHECK(std::ranges::equal(small.surface.bytes(), roomy.surface.bytes()));
}

TEST_CASE("a geometry stage that emits nothing draws nothing", "[stages]") {
    Target t(8, 8);
    const std::vector<PositionVertex> tri{{{-1, -1, 0.5f, 1}}, {{-1, 1, 0.5f, 1}}, {{1, 1, 0.5f, 1}}};
    pipeline::Renderer r;
    const auto stats = r.draw(EmitsNothing{}, std::span<const PositionVertex>(tri),
                              counting(8, 8, {pipeline::Topology::TriangleList, 0}), t.targets);
    CHECK(stats.geometry_out == 0);
    CHECK(test::read_counts(t.surface).total() == 0);
}

TEST_CASE("a geometry stage beyond its maximum vertex count is an error naming it", "[stages]") {
    Target t(8, 8);
    const std::vector<PositionVertex> tri{{{-1, -1, 0.5f, 1}}, {{-1, 1, 0.5f, 1}}, {{1, 1, 0.5f, 1}}};
    pipeline::Renderer r;
    CHECK_THROWS_WITH(r.draw(Overflowing{}, std::span<const PositionVertex>(tri),
                             counting(8, 8, {pipeline::Topology::TriangleList, 0}), t.targets),
                      Catch::Contains("Overflowing") && Catch::Contains("maxvertexcount of 3"));
    // A geometry stage for points on a triangle list is an error too.
    CHECK_THROWS_AS(r.draw(PointToQuad{}, std::span<const PositionVertex>(tri),
                           counting(8, 8, {pipeline::Topology::TriangleList, 0}), t.targets),
                    std::invalid_argument);
}

TEST_CASE("tessellated patches cover the screen exactly once, also with different neighbours", "[stages]") {
    // Two patches side by side over the whole target: left [-1, 0], right [0, 1] in x. They share
    // the left patch's u = 1 edge (factor [2]) and the right patch's u = 0 edge (factor [0]).
    const auto patch = [](float x0, float x1, std::array<float, 6> f) {
        std::vector<QuadPatchVertex> v;
        // Corners (x0, z0), (x1, z0), (x1, z1), (x0, z1) with z as screen y: top is y = +1.
        for (glm::vec2 p : {glm::vec2(x0, 1), glm::vec2(x1, 1), glm::vec2(x1, -1), glm::vec2(x0, -1)}) {
            QuadPatchVertex q{{p.x, p.y, 0.5f, 1.0f}, {}};
            for (int i = 0; i < 6; ++i) q.factors[i] = f[std::size_t(i)];
            v.push_back(q);
        }
        return v;
    };
    auto vertices = patch(-1.0f, 0.0f, {3, 5, 7, 2, 4, 6});
    const auto right = patch(0.0f, 1.0f, {7, 1, 3, 9, 2, 3});  // shared edge factor 7 on both
    vertices.insert(vertices.end(), right.begin(), right.end());
    Target t(37, 29);
    auto state = counting(37, 29, pipeline::PrimitiveTopology::patch_list(4));
    state.rasterizer.cull = raster::CullMode::Back;  // triangle_cw with this corner order: clockwise on screen
    pipeline::Renderer r;
    const auto stats = r.draw(PlainQuadShader{}, std::span<const QuadPatchVertex>(vertices), state, t.targets);
    CHECK(stats.primitives == 2);
    CHECK(stats.culled == 0);
    const test::Coverage c = test::read_counts(t.surface);
    CHECK(c.max() == 1);
    CHECK(c.total() == 37 * 29);

    // A patch with an outer factor of 0 is culled; NaN too.
    auto culled = patch(-1.0f, 1.0f, {0, 3, 3, 3, 3, 3});
    auto nan = patch(-1.0f, 1.0f, {3, std::numeric_limits<float>::quiet_NaN(), 3, 3, 3, 3});
    culled.insert(culled.end(), nan.begin(), nan.end());
    Target t2(8, 8);
    const auto s2 = r.draw(PlainQuadShader{}, std::span<const QuadPatchVertex>(culled), state, t2.targets);
    CHECK(s2.patches_culled == 2);
    CHECK(test::read_counts(t2.surface).total() == 0);
    // The topology must be the shader's patch list.
    CHECK_THROWS_AS(r.draw(PlainQuadShader{}, std::span<const QuadPatchVertex>(vertices),
                           counting(8, 8, {pipeline::Topology::TriangleList, 0}), t2.targets),
                    std::invalid_argument);
}
