// raster::setup_triangle and snapped_area2: a screen-space triangle becomes 16.8 fixed-point
// edge functions, top-left thresholds and a pixel bound; what snaps to nothing is dropped.
// SetupBuffer::add_triangles, eight at a time, against add_triangle.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <vector>

#include "raster/fixed_point.hpp"
#include "raster/primitive_setup.hpp"
#include "raster/setup_buffer.hpp"
#include "raster_harness.hpp"

using namespace tessera;
using test::Coverage;
using test::cover_screen;

namespace {

raster::ScreenVertex at(float x, float y) { return {x, y, 0.5f, 1.0f}; }

/// E_i at a point in pixels, in the 16.8 units of the setup.
std::int64_t edge(const raster::PrimitiveSetup& s, int i, float x, float y) {
    const std::int64_t px = std::int64_t(x * 256.0f), py = std::int64_t(y * 256.0f);
    return s.a[std::size_t(i)] * px + s.b[std::size_t(i)] * py + s.c[std::size_t(i)];
}

const raster::Rect clip{0, 0, 64, 64};

}  // namespace

TEST_CASE("triangle setup: twice the snapped area, positive when clockwise on screen", "[setup]") {
    // (0, 0) -> (10, 0) -> (0, 10) runs clockwise on a y-down screen.
    CHECK(raster::snapped_area2(at(0, 0), at(10, 0), at(0, 10)) == 10 * 256 * 10 * 256);
    CHECK(raster::snapped_area2(at(0, 0), at(0, 10), at(10, 0)) == -10 * 256 * 10 * 256);
    // Snapping to 1/256 pixel: a move of less than half a step changes nothing.
    CHECK(raster::snapped_area2(at(0.001f, 0), at(10, 0.001f), at(0, 10)) == 10 * 256 * 10 * 256);
    CHECK(raster::snapped_area2(at(0, 0), at(5, 5), at(10, 10)) == 0);
}

TEST_CASE("triangle setup: snapping rounds to nearest even, as nearbyint does, at every step", "[setup]") {
    // Ties (k + 1/2 subpixels) go to the even neighbour: 0.5 / 256 px to 0, 1.5 / 256 px to 2.
    CHECK(raster::snap_to_fixed(0.5f / 256.0f) == 0);
    CHECK(raster::snap_to_fixed(1.5f / 256.0f) == 2);
    CHECK(raster::snap_to_fixed(-0.5f / 256.0f) == 0);
    CHECK(raster::snap_to_fixed(-2.5f / 256.0f) == -2);
    // Every quarter subpixel over a range of either sign, and large coordinates where a float's
    // step is a whole subpixel or more.
    int mismatches = 0;
    for (int q = -40000; q <= 40000; ++q) {
        const float px = float(q) / 1024.0f;
        if (raster::snap_to_fixed(px) != std::int64_t(std::nearbyint(double(px) * 256.0))) ++mismatches;
    }
    int compared = 0;
    for (float px = 1000.0f; px < float(raster::fixed_max_pixels); px *= 1.37f) {
        for (const float v : {px, -px, std::nextafter(px, 0.0f), -std::nextafter(px, 0.0f)}) {
            ++compared;
            if (raster::snap_to_fixed(v) != std::int64_t(std::nearbyint(double(v) * 256.0))) ++mismatches;
        }
    }
    CHECK(compared > 40);
    CHECK(mismatches == 0);
}

TEST_CASE("triangle setup: a triangle snapped first sets up as from its screen vertices", "[setup]") {
    const raster::ScreenVertex v[3] = {at(1.3f, 2.7f), at(40.1f, 5.05f), at(9.9f, 50.5f)};
    const raster::SnappedTriangle t = raster::snap_triangle(v[0], v[1], v[2]);
    CHECK(t.area2 == raster::snapped_area2(v[0], v[1], v[2]));
    CHECK(t.p[1].x == raster::snap_to_fixed(40.1f));
    CHECK(t.p[2].y == raster::snap_to_fixed(50.5f));
    const auto a = raster::setup_triangle(t, clip, true);
    const auto b = raster::setup_triangle(v[0], v[1], v[2], clip, true);
    REQUIRE(a.has_value());
    REQUIRE(b.has_value());
    CHECK(a->a == b->a);
    CHECK(a->b == b->b);
    CHECK(a->c == b->c);
    CHECK(a->threshold == b->threshold);
    CHECK(a->inv_area2 == b->inv_area2);
    CHECK(a->bounds.left == b->bounds.left);
    CHECK(a->bounds.bottom == b->bounds.bottom);
}

TEST_CASE("triangle setup: edge functions are positive inside for either winding, zero on the edges", "[setup]") {
    for (const bool clockwise : {true, false}) {
        INFO((clockwise ? "clockwise" : "counter-clockwise"));
        const std::vector<raster::ScreenVertex> v =
            clockwise ? std::vector{at(0, 0), at(10, 0), at(0, 10)} : std::vector{at(0, 0), at(0, 10), at(10, 0)};
        const std::optional<raster::PrimitiveSetup> s = raster::setup_triangle(v[0], v[1], v[2], clip, clockwise);
        REQUIRE(s.has_value());
        CHECK(s->kind == raster::PrimitiveKind::Triangle);
        CHECK(s->front_face == clockwise);
        for (int i = 0; i < 3; ++i) {
            // Edge i runs from v[i + 1] to v[i + 2]: zero at both ends, positive at v[i].
            CHECK(edge(*s, i, v[std::size_t((i + 1) % 3)].x, v[std::size_t((i + 1) % 3)].y) == 0);
            CHECK(edge(*s, i, v[std::size_t((i + 2) % 3)].x, v[std::size_t((i + 2) % 3)].y) == 0);
            CHECK(edge(*s, i, v[std::size_t(i)].x, v[std::size_t(i)].y) > 0);
            CHECK(edge(*s, i, 2.5f, 2.5f) > 0);  // a centre inside
        }
        // The top edge y = 0 and the left edge x = 0 own their centres (threshold -1); the
        // hypotenuse, a bottom-right edge, does not (0). It is edge 0, opposite (0, 0).
        CHECK(s->threshold[0] == 0);
        CHECK(s->threshold[1] == -1);
        CHECK(s->threshold[2] == -1);
        CHECK(s->inv_area2 == Approx(1.0 / (10.0 * 256 * 10 * 256)));
    }
}

TEST_CASE("triangle setup: the bound is the pixel centres the triangle spans, clipped", "[setup]") {
    const auto s = raster::setup_triangle(at(0, 0), at(10, 0), at(0, 10), clip, true);
    REQUIRE(s.has_value());
    CHECK((s->bounds.left == 0 && s->bounds.top == 0 && s->bounds.right == 10 && s->bounds.bottom == 10));
    // Reaching past the clip rectangle: the bound stops at its edge.
    const auto big = raster::setup_triangle(at(-100, -100), at(200, -100), at(-100, 200), clip, true);
    REQUIRE(big.has_value());
    CHECK((big->bounds.left == 0 && big->bounds.top == 0 && big->bounds.right == 64 && big->bounds.bottom == 64));
}

TEST_CASE("triangle setup: zero area after snapping, or nothing inside the clip, gives no primitive", "[setup]") {
    CHECK_FALSE(raster::setup_triangle(at(0, 0), at(5, 5), at(10, 10), clip, true).has_value());
    CHECK_FALSE(raster::setup_triangle(at(2.5f, 2.5f), at(2.5001f, 2.5f), at(2.5f, 2.5001f), clip, true).has_value());
    CHECK_FALSE(raster::setup_triangle(at(100, 100), at(110, 100), at(100, 110), clip, true).has_value());
    // Between two rows of centres: spans no centre row.
    CHECK_FALSE(raster::setup_triangle(at(0, 1.6f), at(10, 1.6f), at(0, 1.9f), clip, true).has_value());
}

TEST_CASE("triangle setup: tiny and sliver triangles", "[setup]") {
    // Contains no pixel centre.
    CHECK(cover_screen(8, 8, std::vector<glm::vec2>{{1.6f, 1.6f}, {1.9f, 1.6f}, {1.6f, 1.9f}}).total() == 0);
    // Contains exactly the centre (2.5, 2.5).
    const Coverage one = cover_screen(8, 8, std::vector<glm::vec2>{{2.4f, 2.4f}, {2.7f, 2.45f}, {2.45f, 2.7f}});
    CHECK(one.total() == 1);
    CHECK(one.at(2, 2) == 1);
    // Smaller than a sub-pixel step: snaps to zero area.
    CHECK(cover_screen(8, 8, std::vector<glm::vec2>{{2.5f, 2.5f}, {2.5001f, 2.5f}, {2.5f, 2.5001f}}).total() == 0);
    // A sliver along the row of centres y = 3.5, thinner than a pixel: the centres on its top
    // edge belong to it.
    const Coverage sliver = cover_screen(40, 8, std::vector<glm::vec2>{{0.5f, 3.5f}, {39.5f, 3.5f}, {0.5f, 3.52f}});
    CHECK(sliver.total() == 39);
    for (int x = 0; x < 39; ++x) CHECK(sliver.at(x, 3) == 1);
    // Its mirror below the row owns nothing: the shared row is a bottom edge there.
    CHECK(cover_screen(40, 8, std::vector<glm::vec2>{{0.5f, 3.5f}, {0.5f, 3.48f}, {39.5f, 3.5f}}).total() == 0);
}

TEST_CASE("triangle setup: add_triangles sets up what add_triangle sets up one at a time", "[setup]") {
    // A pool of vertices shared by random triangles (repeated corners give zero area): inside the
    // clip, past it, far out in the guard band, on pixel centres and edges, with equal and
    // differing w; two attributes each.
    std::uint32_t seed = 12345u;
    const auto next = [&] {
        seed = seed * 1664525u + 1013904223u;
        return float(seed >> 8) / float(1u << 24);
    };
    std::vector<raster::SnappedVertex> pool;
    std::vector<float> attributes;
    for (int i = 0; i < 48; ++i) {
        raster::ScreenVertex v;
        const float span = i % 7 == 0 ? 60000.0f : (i % 3 == 0 ? 40.0f : 400.0f);
        v.x = (next() - 0.3f) * span;
        v.y = (next() - 0.3f) * span;
        if (i % 5 == 0) {  // on a pixel centre or corner
            v.x = std::floor(v.x) + (i % 2 ? 0.5f : 0.0f);
            v.y = std::floor(v.y) + 0.5f;
        }
        v.z = next();
        v.inv_w = i % 4 == 0 ? 1.0f : 0.1f + 2.0f * next();
        pool.push_back(raster::snap_vertex(v));
        attributes.push_back(next() * 10.0f);
        attributes.push_back(next() - 0.5f);
    }
    CHECK(pool[0].x == raster::snap_to_fixed(pool[0].screen.x));
    CHECK(pool[0].y == raster::snap_to_fixed(pool[0].screen.y));
    std::vector<std::uint32_t> indices;
    for (int t = 0; t < 603; ++t) {
        for (int k = 0; k < 3; ++k) indices.push_back(std::uint32_t(next() * 47.99f));
        if (t % 9 == 0) indices.back() = indices[indices.size() - 2];  // zero area
        if (t % 13 == 0) {  // the same three corners as a plain triangle, with every w equal (affine)
            indices[indices.size() - 3] = 0;
            indices[indices.size() - 2] = 4;
            indices[indices.size() - 1] = 8;
        }
    }
    for (const raster::CullMode cull : {raster::CullMode::None, raster::CullMode::Back, raster::CullMode::Front}) {
        for (const bool counter_clockwise : {false, true}) {
            for (const raster::FillMode fill : {raster::FillMode::Solid, raster::FillMode::Wireframe}) {
                for (const std::size_t count : {std::size_t(1), std::size_t(7), std::size_t(8), std::size_t(9), std::size_t(603)}) {
                    raster::RasterizerState state;
                    state.cull = cull;
                    state.front_counter_clockwise = counter_clockwise;
                    state.fill = fill;
                    state.scissor_enable = count == 9;
                    state.scissor = {3, 5, 200, 150};
                    INFO("cull " << int(cull) << ", counter-clockwise " << counter_clockwise << ", fill " << int(fill)
                                 << ", " << count << " triangles");
                    const raster::Rect clip{0, 0, 256, 192};
                    raster::SetupBuffer one, batch;
                    one.reset(2, clip, state);
                    batch.reset(2, clip, state);
                    for (std::size_t t = 0; t < count; ++t) {
                        raster::ScreenVertex v[3];
                        const float* a[3];
                        for (int k = 0; k < 3; ++k) {
                            v[k] = pool[indices[3 * t + std::size_t(k)]].screen;
                            a[k] = attributes.data() + 2 * indices[3 * t + std::size_t(k)];
                        }
                        one.add_triangle(v, {a[0], a[1], a[2]}, 77u);
                    }
                    batch.add_triangles(pool, std::span<const std::uint32_t>(indices.data(), 3 * count),
                                        attributes.data(), 2, 77u);
                    CHECK(one.stats().triangles == batch.stats().triangles);
                    CHECK(one.stats().lines == batch.stats().lines);
                    CHECK(one.stats().culled == batch.stats().culled);
                    REQUIRE(one.primitives().size() == batch.primitives().size());
                    if (count == 603) {
                        CHECK(one.primitives().size() > 100);
                        if (cull == raster::CullMode::None) CHECK(one.stats().culled > 0);  // the zero areas
                    }
                    for (std::size_t p = 0; p < one.primitives().size(); ++p) {
                        INFO("primitive " << p);
                        // No padding (PrimitiveSetup's static_assert): every field's bytes compared.
                        CHECK(std::memcmp(&one.primitives()[p], &batch.primitives()[p], sizeof(raster::PrimitiveSetup)) == 0);
                        CHECK(std::memcmp(one.planes(one.primitives()[p]), batch.planes(batch.primitives()[p]),
                                          sizeof(float) * 3 * (2 + 2)) == 0);
                    }
                }
            }
        }
    }
}
