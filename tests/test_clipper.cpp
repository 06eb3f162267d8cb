// Clipping in homogeneous space: near and far planes, behind the camera, the guard band.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/front_end.hpp"
#include "raster/clipper.hpp"
#include "raster_harness.hpp"

using namespace tessera;

namespace {

struct Attr {
    glm::vec4 position;
    float value;
};

struct CheckShader {
    std::vector<Attr>* out;
    Attr vertex(const Attr& v) const { return v; }
    glm::vec4 pixel(const Attr& in) const {
        out->push_back(in);
        return glm::vec4(1.0f);
    }
};

std::vector<Attr> draw(const std::vector<Attr>& tri, pipeline::DrawStats* stats = nullptr) {
    test::DrawTargets t(64, 64);
    t.state.rasterizer.cull = raster::CullMode::None;
    t.state.depth.enable = false;
    std::vector<Attr> samples;
    pipeline::Renderer renderer({1});  // the recording shader appends to one vector
    const auto s = renderer.draw(CheckShader{&samples}, std::span<const Attr>(tri), t.state, t.targets);
    if (stats) *stats = s;
    return samples;
}

}  // namespace

TEST_CASE("clip_primitive keeps the inside and interpolates every attribute", "[clip]") {
    raster::GuardBand band;
    band.x_min = band.y_min = -10.0f;
    band.x_max = band.y_max = 10.0f;
    raster::ClipBuffer out;
    const float* result[raster::max_clipped_vertices];
    // z from -1 to 1 along x: the near plane z = 0 cuts the triangle's edges at their middles.
    const float a[5] = {-0.5f, 0.0f, -1.0f, 1.0f, 0.0f};
    const float b[5] = {0.5f, 0.0f, 1.0f, 1.0f, 10.0f};
    const float c[5] = {0.5f, 0.5f, 1.0f, 1.0f, 20.0f};
    const float* tri[3] = {a, b, c};
    const int n = raster::clip_primitive(tri, 5, band, out, result);
    REQUIRE(n == 4);
    for (int i = 0; i < n; ++i) CHECK(out.vertex(i)[2] >= 0.0f);
    // The vertex on edge a-b at z = 0: halfway, value 5, x 0.
    bool found = false;
    for (int i = 0; i < n; ++i) {
        const float* v = out.vertex(i);
        if (v[2] == 0.0f && v[1] == 0.0f) {
            CHECK(v[0] == Approx(0.0f).margin(1e-6));
            CHECK(v[4] == Approx(5.0f));
            found = true;
        }
    }
    CHECK(found);
    // A line across the far plane keeps its inside part, in order.
    const float l0[5] = {0.0f, 0.0f, 0.5f, 1.0f, 0.0f};
    const float l1[5] = {0.0f, 0.0f, 1.5f, 1.0f, 1.0f};
    const float* line[2] = {l0, l1};
    REQUIRE(raster::clip_primitive(line, 5, band, out, result) == 2);
    CHECK(out.vertex(0)[2] == 0.5f);
    CHECK(out.vertex(1)[2] == Approx(1.0f));
    CHECK(out.vertex(1)[4] == Approx(0.5f));
}

TEST_CASE("shared clipped edges produce the same vertex from both sides", "[clip]") {
    raster::GuardBand band{-10, 10, -10, 10};
    raster::ClipBuffer out1, out2;
    const float* r1[raster::max_clipped_vertices];
    const float* r2[raster::max_clipped_vertices];
    const float p[4] = {0.1f, 0.3f, -0.7f, 1.3f};
    const float q[4] = {0.9f, -0.2f, 0.8f, 2.1f};
    const float r[4] = {0.4f, 0.9f, 0.5f, 1.1f};
    const float s[4] = {-0.4f, 0.2f, 0.6f, 1.7f};
    const float* t1[3] = {p, q, r};
    const float* t2[3] = {q, p, s};  // shares edge p-q, in the other direction
    const int n1 = raster::clip_primitive(t1, 4, band, out1, r1), n2 = raster::clip_primitive(t2, 4, band, out2, r2);
    int shared = 0;
    for (int i = 0; i < n1; ++i) {
        for (int j = 0; j < n2; ++j) {
            if (out1.vertex(i)[2] == 0.0f && out2.vertex(j)[2] == 0.0f &&
                std::memcmp(out1.vertex(i), out2.vertex(j), 4 * sizeof(float)) == 0) {
                ++shared;
            }
        }
    }
    // Each has two new vertices on the near plane; exactly the one on p-q is bit-identical.
    CHECK(shared == 1);
}

TEST_CASE("triangles across the near plane, behind the camera and across the far plane", "[clip]") {
    const glm::mat4 proj = glm::perspective(glm::radians(90.0f), 1.0f, 1.0f, 10.0f);
    const auto at = [&](glm::vec3 p, float value) { return Attr{proj * glm::vec4(p, 1.0f), value}; };

    SECTION("across the near plane: only the part in front is drawn, no NaN") {
        // A floor triangle from behind the camera (z = -5) to in front (z = 8).
        const std::vector<Attr> tri{at({-3, -1, -5}, 0.0f), at({3, -1, -5}, 0.0f), at({0, -1, 8}, 13.0f)};
        pipeline::DrawStats stats;
        const auto samples = draw(tri, &stats);
        REQUIRE(!samples.empty());
        for (const Attr& a : samples) {
            REQUIRE(std::isfinite(a.value));
            CHECK(a.position.z >= 0.0f);
            CHECK(a.position.z <= 1.0f);
            CHECK(a.position.w >= 1.0f - 1e-4f);  // nothing nearer than the near plane
            // value = z_world + 5 along the floor, so in front of the near plane at least 6.
            CHECK(a.value >= 6.0f - 1e-3f);
            CHECK(a.value <= 13.0f + 1e-3f);
        }
    }
    SECTION("wholly behind the camera: nothing") {
        const std::vector<Attr> tri{at({-3, -1, -5}, 0), at({3, -1, -5}, 0), at({0, 1, -2}, 0)};
        pipeline::DrawStats stats;
        CHECK(draw(tri, &stats).empty());
        CHECK(stats.clipped_away == 1);
    }
    SECTION("w = 0 and negative w mixed: no NaN") {
        const std::vector<Attr> tri{{{0.0f, 0.0f, 0.0f, 0.0f}, 1.0f}, {{1.0f, 1.0f, -1.0f, -1.0f}, 2.0f},
                                    {{0.5f, -0.5f, 0.5f, 1.0f}, 3.0f}};
        for (const Attr& a : draw(tri)) REQUIRE(std::isfinite(a.value));
    }
    SECTION("across the far plane: depth never exceeds 1") {
        const std::vector<Attr> tri{at({-2, -1, 5}, 0), at({2, -1, 5}, 0), at({0, -1, 30}, 0)};
        const auto samples = draw(tri);
        REQUIRE(!samples.empty());
        for (const Attr& a : samples) CHECK(a.position.z <= 1.0f);
    }
}

TEST_CASE("NaN or infinite positions drop the primitive", "[clip]") {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    for (const glm::vec4 bad : {glm::vec4(nan, 0, 0.5f, 1), glm::vec4(0, inf, 0.5f, 1), glm::vec4(0, 0, 0.5f, nan)}) {
        const std::vector<Attr> tri{{bad, 0.0f}, {{1, 0, 0.5f, 1}, 0.0f}, {{0, 1, 0.5f, 1}, 0.0f}};
        pipeline::DrawStats stats;
        CHECK(draw(tri, &stats).empty());
        CHECK(stats.non_finite == 1);
    }
}

TEST_CASE("clip_and_setup_prepared and clip_and_setup_triangle set up what clip_and_setup sets up, counters included",
          "[clipper]") {
    // Clip-space triangles of 4 + 2 floats sharing a pool of vertices: inside, past each plane
    // (the guard band's too), behind the camera, at w = 0, and NaN or infinite.
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    std::vector<std::array<float, 6>> pool = {
        {0.1f, 0.2f, 0.5f, 1.0f, 1.0f, 2.0f},   {-0.5f, 0.4f, 0.2f, 1.0f, 3.0f, 4.0f},
        {0.3f, -0.6f, 0.9f, 2.0f, 5.0f, 6.0f},  {0.0f, 0.0f, -0.5f, 1.0f, 7.0f, 8.0f},   // before the near plane
        {0.2f, 0.1f, 3.0f, 2.0f, 9.0f, 1.0f},   {1.0e6f, 0.0f, 0.5f, 1.0f, 2.0f, 3.0f},  // past far; past the guard band
        {0.1f, 0.1f, 0.5f, -1.0f, 4.0f, 5.0f},  {0.0f, 0.0f, 0.0f, 0.0f, 6.0f, 7.0f},    // behind the camera; w = 0
        {nan, 0.0f, 0.5f, 1.0f, 8.0f, 9.0f},    {0.0f, inf, 0.5f, 1.0f, 1.0f, 1.0f},
        {-0.9f, -0.9f, 0.1f, 1.0f, 2.0f, 2.0f}, {0.9f, 0.8f, 0.99f, 1.0f, 3.0f, 3.0f}};
    const raster::Viewport viewport{0.0f, 0.0f, 64.0f, 48.0f, 0.0f, 1.0f};
    const raster::GuardBand band = raster::guard_band(viewport);
    raster::RasterizerState state;
    state.cull = raster::CullMode::None;
    raster::SetupBuffer plain, prepared, triangle;
    plain.reset(2, raster::viewport_rect(viewport, 64, 48), state);
    prepared.reset(2, raster::viewport_rect(viewport, 64, 48), state);
    triangle.reset(2, raster::viewport_rect(viewport, 64, 48), state);
    pipeline::FrontEndCounters plain_counts, prepared_counts, triangle_counts;
    raster::ClipBuffer scratch;
    std::vector<pipeline::PreparedVertex> ready;
    for (const auto& v : pool) ready.push_back(pipeline::prepare_vertex(v.data(), viewport, band));
    CHECK(ready[0].accepted);
    CHECK_FALSE(ready[3].accepted);
    CHECK_FALSE(ready[5].accepted);
    CHECK_FALSE(ready[7].accepted);
    CHECK_FALSE(ready[8].accepted);
    std::uint32_t id = 0;
    for (std::size_t i = 0; i < pool.size(); ++i) {
        for (std::size_t j = 0; j < pool.size(); ++j) {
            for (std::size_t k = 0; k < pool.size(); k += 3) {
                const float* const corners[3] = {pool[i].data(), pool[j].data(), pool[k].data()};
                const pipeline::PreparedVertex* const prepared_corners[3] = {&ready[i], &ready[j], &ready[k]};
                pipeline::clip_and_setup(std::span<const float* const>(corners), 6, id, viewport, band, scratch, plain,
                                         plain_counts);
                pipeline::clip_and_setup_prepared(corners, prepared_corners, 6, id, viewport, band, scratch, prepared,
                                                  prepared_counts);
                pipeline::clip_and_setup_triangle(corners, 6, id, viewport, band, scratch, triangle, triangle_counts);
                ++id;
            }
        }
    }
    CHECK(plain_counts.non_finite > 0);
    CHECK(plain_counts.clipped_away > 0);
    REQUIRE(plain.primitives().size() > 100);
    const auto check_same = [&](const raster::SetupBuffer& other, const pipeline::FrontEndCounters& counts) {
        CHECK(plain_counts.non_finite == counts.non_finite);
        CHECK(plain_counts.clipped_away == counts.clipped_away);
        REQUIRE(plain.primitives().size() == other.primitives().size());
        CHECK(plain.stats().culled == other.stats().culled);
        for (std::size_t p = 0; p < plain.primitives().size(); ++p) {
            const raster::PrimitiveSetup& a = plain.primitives()[p];
            const raster::PrimitiveSetup& b = other.primitives()[p];
            INFO("primitive " << p << ", id " << a.primitive_id);
            CHECK(a.primitive_id == b.primitive_id);
            CHECK((a.a == b.a && a.b == b.b && a.c == b.c && a.threshold == b.threshold));
            CHECK((a.bounds.left == b.bounds.left && a.bounds.top == b.bounds.top && a.bounds.right == b.bounds.right &&
                   a.bounds.bottom == b.bounds.bottom));
            CHECK(std::memcmp(plain.planes(a), other.planes(b), sizeof(float) * 3 * (2 + 2)) == 0);
        }
    };
    check_same(prepared, prepared_counts);
    check_same(triangle, triangle_counts);
}

TEST_CASE("set_up_prepared_triangles sets up what clip_and_setup sets up, in order, counters included", "[clipper]") {
    // Indexed triangles over a pool of clip-space vertices of 4 + 2 floats: runs of triangles no
    // plane cuts, long (set up in lanes) and short (one by one), between triangles that are
    // clipped, clipped away or not finite, in solid and wireframe fill.
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const std::vector<std::array<float, 6>> pool = {
        {0.1f, 0.2f, 0.5f, 1.0f, 1.0f, 2.0f},    {-0.5f, 0.4f, 0.2f, 1.0f, 3.0f, 4.0f},
        {0.3f, -0.6f, 0.9f, 2.0f, 5.0f, 6.0f},   {-0.9f, -0.9f, 0.1f, 1.0f, 2.0f, 2.0f},
        {0.9f, 0.8f, 0.99f, 1.0f, 3.0f, 3.0f},   {0.0f, 0.0f, -0.5f, 1.0f, 7.0f, 8.0f},  // 5: before the near plane
        {0.1f, 0.1f, 0.5f, -1.0f, 4.0f, 5.0f},   {nan, 0.0f, 0.5f, 1.0f, 8.0f, 9.0f},  // 6: behind; 7: NaN
        {-0.3f, 0.1f, -0.4f, 1.0f, 1.0f, 5.0f},  {0.4f, -0.2f, -0.1f, 1.0f, 6.0f, 2.0f}};  // before the near plane
    std::vector<std::uint32_t> indices;
    for (std::uint32_t t = 0; t < 240; ++t) {  // runs of 0 to 6 between, then 20 at the end
        const std::uint32_t a = t % 5, b = (t / 5 + 1) % 5, c = (t / 25 + 2) % 5;
        if (t < 220 && t % 11 == 10) {
            indices.insert(indices.end(), {5, 8, 9});  // wholly before the near plane
        } else {
            indices.insert(indices.end(), {a, t < 220 && t % 7 == 6 ? 5 + t % 3 : b, c});
        }
    }
    const raster::Viewport viewport{0.0f, 0.0f, 64.0f, 48.0f, 0.0f, 1.0f};
    const raster::GuardBand band = raster::guard_band(viewport);
    std::vector<pipeline::PreparedVertex> ready;
    std::vector<raster::SnappedVertex> snapped;
    for (const auto& v : pool) {
        ready.push_back(pipeline::prepare_vertex(v.data(), viewport, band));
        snapped.push_back(raster::snap_vertex(ready.back().screen));
    }
    for (const raster::FillMode fill : {raster::FillMode::Solid, raster::FillMode::Wireframe}) {
        INFO("wireframe " << (fill == raster::FillMode::Wireframe));
        raster::RasterizerState state;
        state.cull = raster::CullMode::None;
        state.fill = fill;
        raster::SetupBuffer plain, batched;
        plain.reset(2, raster::viewport_rect(viewport, 64, 48), state);
        batched.reset(2, raster::viewport_rect(viewport, 64, 48), state);
        pipeline::FrontEndCounters plain_counts, batched_counts;
        raster::ClipBuffer scratch;
        for (std::size_t i = 0; i < indices.size(); i += 3) {
            const float* const corners[3] = {pool[indices[i]].data(), pool[indices[i + 1]].data(),
                                             pool[indices[i + 2]].data()};
            pipeline::clip_and_setup(std::span<const float* const>(corners), 6, 9u, viewport, band, scratch, plain,
                                     plain_counts);
        }
        pipeline::set_up_prepared_triangles(indices, pool[0].data(), 6, ready.data(), snapped, 9u, viewport, band,
                                            scratch, batched, batched_counts);
        CHECK(plain_counts.non_finite > 0);
        CHECK(plain_counts.clipped_away > 0);
        CHECK(plain_counts.non_finite == batched_counts.non_finite);
        CHECK(plain_counts.clipped_away == batched_counts.clipped_away);
        REQUIRE(plain.primitives().size() > 100);
        REQUIRE(plain.primitives().size() == batched.primitives().size());
        CHECK(plain.stats().culled == batched.stats().culled);
        for (std::size_t p = 0; p < plain.primitives().size(); ++p) {
            const raster::PrimitiveSetup& a = plain.primitives()[p];
            const raster::PrimitiveSetup& b = batched.primitives()[p];
            INFO("primitive " << p);
            CHECK(b.primitive_id == 9u);
            CHECK(a.kind == b.kind);
            CHECK((a.a == b.a && a.b == b.b && a.c == b.c && a.threshold == b.threshold));
            CHECK((a.bounds.left == b.bounds.left && a.bounds.top == b.bounds.top && a.bounds.right == b.bounds.right &&
                   a.bounds.bottom == b.bounds.bottom));
            CHECK(std::memcmp(plain.planes(a), batched.planes(b), sizeof(float) * 3 * (2 + 2)) == 0);
        }
    }
}
