// Triangle coverage exactly as D3D11 specifies it: 16.8 snapping, pixel centres, top-left rule.
#include <catch2/catch.hpp>

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include <glm/geometric.hpp>

#include "raster_harness.hpp"
#include "raster/fixed_point.hpp"
#include "raster/primitive_setup.hpp"
#include "raster/rasterize.hpp"

using namespace tessera;
using test::Coverage;
using test::cover_screen;

namespace {

/// A random triangle with its corners drawn from `coord`, on the pixel grid where `grid` (x at a
/// pixel centre, y as drawn rounded; or both at centres with `grid_y_centre`, so that edges run
/// through centres and the top-left rule decides), set up clockwise in `clip`.
template <class Rng, class Dist>
std::optional<raster::PrimitiveSetup> random_setup(Rng& rng, Dist& coord, bool grid, bool grid_y_centre,
                                                   const raster::Rect& clip) {
    const auto at = [&] {
        const float x = coord(rng), y = coord(rng);
        return grid ? raster::ScreenVertex{std::round(x) + 0.5f, std::round(y) + (grid_y_centre ? 0.5f : 0.0f), 0.5f, 1.0f}
                    : raster::ScreenVertex{x, y, 0.5f, 1.0f};
    };
    const raster::ScreenVertex v0 = at(), v1 = at(), v2 = at();
    const bool clockwise = raster::snapped_area2(v0, v1, v2) > 0;
    return clockwise ? raster::setup_triangle(v0, v1, v2, clip, true) : raster::setup_triangle(v0, v2, v1, clip, true);
}

std::set<std::pair<int, int>> covered_set(const Coverage& c) {
    std::set<std::pair<int, int>> s;
    for (int y = 0; y < c.height; ++y)
        for (int x = 0; x < c.width; ++x)
            if (c.at(x, y)) s.insert({x, y});
    return s;
}

/// An independent reading of the spec's words: a sample is inside when it is strictly inside
/// every edge, or on an edge that is a top edge (exactly horizontal, the third vertex below it)
/// or a left edge (not horizontal, the triangle's interior to its right).
int reference_coverage(const std::array<glm::vec2, 3>& v, int x, int y) {
    std::int64_t px[3], py[3];
    for (int i = 0; i < 3; ++i) {
        px[i] = std::llround(double(v[std::size_t(i)].x) * 256.0);
        py[i] = std::llround(double(v[std::size_t(i)].y) * 256.0);
    }
    const std::int64_t area = (px[1] - px[0]) * (py[2] - py[0]) - (py[1] - py[0]) * (px[2] - px[0]);
    if (area == 0) return 0;
    const std::int64_t cx = x * 256 + 128, cy = y * 256 + 128;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        const std::int64_t dx = px[j] - px[i], dy = py[j] - py[i];
        std::int64_t w = dx * (cy - py[i]) - dy * (cx - px[i]);
        if (area < 0) w = -w;
        if (w > 0) continue;
        if (w < 0) return 0;
        const bool top = dy == 0 && py[k] > py[i];
        const bool left = dy != 0 && (area > 0 ? -dy : dy) > 0;
        if (!top && !left) return 0;
    }
    return 1;
}

}  // namespace

TEST_CASE("edges through pixel centres: top and left edges own them, bottom and right do not", "[raster]") {
    // Upper-left half of the square [0.5, 4.5]^2: the top edge y = 0.5 and left edge x = 0.5 pass
    // through centres and own them; the hypotenuse x + y = 5 is a bottom-right edge.
    const std::vector<glm::vec2> upper_left{{0.5f, 0.5f}, {4.5f, 0.5f}, {0.5f, 4.5f}};
    const Coverage a = cover_screen(8, 8, upper_left);
    std::set<std::pair<int, int>> expected_a;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i + j <= 3; ++i) expected_a.insert({i, j});
    CHECK(covered_set(a) == expected_a);

    // The same triangle wound the other way covers the same pixels.
    const std::vector<glm::vec2> reversed{{0.5f, 0.5f}, {0.5f, 4.5f}, {4.5f, 0.5f}};
    CHECK(covered_set(cover_screen(8, 8, reversed)) == expected_a);

    // The lower-right half: its right edge x = 4.5 and bottom edge y = 4.5 own no centre, its
    // hypotenuse (now a left edge) owns those on it.
    const std::vector<glm::vec2> lower_right{{4.5f, 0.5f}, {4.5f, 4.5f}, {0.5f, 4.5f}};
    const std::set<std::pair<int, int>> expected_b{{3, 1}, {2, 2}, {3, 2}, {1, 3}, {2, 3}, {3, 3}};
    CHECK(covered_set(cover_screen(8, 8, lower_right)) == expected_b);

    // Together: the 4 x 4 square, every pixel exactly once.
    std::vector<glm::vec2> both = upper_left;
    both.insert(both.end(), lower_right.begin(), lower_right.end());
    const Coverage square = cover_screen(8, 8, both);
    CHECK(square.max() == 1);
    CHECK(square.total() == 16);
    for (int y = 0; y < 4; ++y)
        for (int x = 0; x < 4; ++x) CHECK(square.at(x, y) == 1);
}

TEST_CASE("a horizontal top edge owns its centres, a horizontal bottom edge does not", "[raster]") {
    // A rectangle [1.5, 5.5] x [2.5, 4.5] as two triangles: rows 2 and 3 are inside (y centre
    // 2.5 lies on the top edge, 4.5 on the bottom edge); columns 1 .. 4.
    const std::vector<glm::vec2> rect{{1.5f, 2.5f}, {5.5f, 2.5f}, {5.5f, 4.5f},
                                      {1.5f, 2.5f}, {5.5f, 4.5f}, {1.5f, 4.5f}};
    const Coverage c = cover_screen(8, 8, rect);
    std::set<std::pair<int, int>> expected;
    for (int y = 2; y <= 3; ++y)
        for (int x = 1; x <= 4; ++x) expected.insert({x, y});
    CHECK(covered_set(c) == expected);
    CHECK(c.max() == 1);
}

TEST_CASE("a fan around a sub-pixel point covers every pixel exactly once", "[raster]") {
    for (const glm::vec2 centre : {glm::vec2(10.3f, 10.7f), glm::vec2(10.5f, 10.5f), glm::vec2(9.0f, 11.0f)}) {
        std::vector<glm::vec2> fan;
        const int n = 19;
        for (int k = 0; k < n; ++k) {
            const float a0 = 6.2831853f * float(k) / float(n), a1 = 6.2831853f * float(k + 1) / float(n);
            fan.push_back(centre);
            fan.push_back(centre + 7.3f * glm::vec2(std::cos(a0), std::sin(a0)));
            fan.push_back(centre + 7.3f * glm::vec2(std::cos(a1), std::sin(a1)));
        }
        const Coverage c = cover_screen(24, 24, fan);
        INFO("centre " << centre.x << ", " << centre.y);
        CHECK(c.max() == 1);
        // Every pixel whose centre lies well inside the polygon is covered.
        for (int y = 0; y < 24; ++y) {
            for (int x = 0; x < 24; ++x) {
                const glm::vec2 p(float(x) + 0.5f, float(y) + 0.5f);
                if (glm::length(p - centre) < 6.5f) CHECK(c.at(x, y) == 1);
            }
        }
        // The pixel whose centre is the shared vertex is owned by exactly one triangle.
        if (centre == glm::vec2(10.5f, 10.5f)) CHECK(c.at(10, 10) == 1);
    }
}

TEST_CASE("a grid of jittered quads covers its interior exactly once", "[raster]") {
    const int n = 8;
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> jitter(-0.9f, 0.9f);
    std::vector<glm::vec2> grid((n + 1) * (n + 1));
    for (int j = 0; j <= n; ++j) {
        for (int i = 0; i <= n; ++i) {
            glm::vec2 p(2.0f + 3.25f * float(i), 2.0f + 3.25f * float(j));
            if (i > 0 && i < n && j > 0 && j < n) p += glm::vec2(jitter(rng), jitter(rng));
            grid[std::size_t(j * (n + 1) + i)] = p;
        }
    }
    std::vector<glm::vec2> triangles;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const auto at = [&](int a, int b) { return grid[std::size_t(b * (n + 1) + a)]; };
            triangles.insert(triangles.end(), {at(i, j), at(i + 1, j), at(i + 1, j + 1)});
            triangles.insert(triangles.end(), {at(i, j), at(i + 1, j + 1), at(i, j + 1)});
        }
    }
    const Coverage c = cover_screen(32, 32, triangles);
    CHECK(c.max() == 1);
    // The outer square [2, 28] x [2, 28] holds centres 2.5 .. 27.5: 26 x 26 pixels.
    CHECK(c.total() == 26 * 26);
}

TEST_CASE("coverage matches an independent reading of the rules for random triangles", "[raster]") {
    std::mt19937 rng(1234);
    std::uniform_int_distribution<int> coord(0, 20 * 256);  // on the 1/256 grid, often on centres
    std::uniform_int_distribution<int> centre(0, 19);
    for (int trial = 0; trial < 300; ++trial) {
        std::array<glm::vec2, 3> v;
        for (auto& p : v) {
            if (trial % 3 == 0) p = {float(centre(rng)) + 0.5f, float(centre(rng)) + 0.5f};  // on centres
            else p = {float(coord(rng)) / 256.0f, float(coord(rng)) / 256.0f};
        }
        const Coverage c = cover_screen(21, 21, std::vector<glm::vec2>(v.begin(), v.end()));
        for (int y = 0; y < 21; ++y) {
            for (int x = 0; x < 21; ++x) {
                INFO("trial " << trial << " pixel " << x << ", " << y);
                REQUIRE(c.at(x, y) == reference_coverage(v, x, y));
            }
        }
    }
}

TEST_CASE("moving a vertex by less than half of 1/256 pixel changes nothing", "[raster]") {
    const std::vector<glm::vec2> base{{1.25f, 0.5f}, {9.5f, 3.0f}, {2.0f, 9.5f}};
    const Coverage reference = cover_screen(12, 12, base);
    const float nudge = 0.45f / 256.0f;
    for (const glm::vec2 d : {glm::vec2(nudge, 0), glm::vec2(-nudge, 0), glm::vec2(0, nudge), glm::vec2(nudge, -nudge)}) {
        for (int k = 0; k < 3; ++k) {
            std::vector<glm::vec2> moved = base;
            moved[std::size_t(k)] += d;
            CHECK(cover_screen(12, 12, moved).counts == reference.counts);
        }
    }
    // A whole sub-pixel step does change it: the test can fail.
    std::vector<glm::vec2> stepped = base;
    stepped[0].x += 1.0f / 256.0f;  // off the centre line x = 1.25 + ... into pixel 1's column
    stepped[0].y -= 0.0f;
    const std::vector<glm::vec2> on_centre{{0.5f, 0.5f}, {4.5f, 0.5f}, {0.5f, 4.5f}};
    std::vector<glm::vec2> off_centre = on_centre;
    for (auto& p : off_centre) p.x += 1.0f / 256.0f;
    CHECK(cover_screen(8, 8, off_centre).counts != cover_screen(8, 8, on_centre).counts);
}

TEST_CASE("huge triangles far outside the target cover it exactly once", "[raster]") {
    const int w = 37, h = 23;
    const auto state = test::counting_state(w, h, pipeline::Topology::TriangleList);
    // Clip space: corners at +-1e6 w, beyond the guard band, so x and y get clipped.
    const std::vector<glm::vec4> quad{{-1e6f, -1e6f, 0.5f, 1.0f}, {-1e6f, 1e6f, 0.5f, 1.0f}, {1e6f, 1e6f, 0.5f, 1.0f},
                                      {-1e6f, -1e6f, 0.5f, 1.0f}, {1e6f, 1e6f, 0.5f, 1.0f}, {1e6f, -1e6f, 0.5f, 1.0f}};
    pipeline::DrawStats stats;
    const Coverage c = test::cover_clip(w, h, quad, state, &stats);
    CHECK(c.max() == 1);
    CHECK(c.total() == w * h);
    // In screen space, reaching 30000 pixels outside (within the fixed-point range).
    const Coverage s = cover_screen(w, h, std::vector<glm::vec2>{{-30000.0f, -30000.0f}, {30000.0f, -30000.0f}, {0.0f, 30000.0f}});
    CHECK(s.total() == w * h);
}

TEST_CASE("triangles straddling tile borders and the target's edge", "[raster]") {
    // Two triangles sharing a diagonal that crosses the 64-pixel tile borders, reaching past the
    // right and bottom edges of a 150 x 130 target.
    const std::vector<glm::vec2> t{{10.3f, 5.7f}, {170.0f, 20.2f}, {40.1f, 150.9f},
                                   {170.0f, 20.2f}, {160.4f, 140.6f}, {40.1f, 150.9f}};
    const Coverage c = cover_screen(150, 130, t);
    CHECK(c.max() == 1);
    int expected = 0;
    for (int y = 0; y < 130; ++y) {
        for (int x = 0; x < 150; ++x) {
            expected += reference_coverage({t[0], t[1], t[2]}, x, y) + reference_coverage({t[3], t[4], t[5]}, x, y);
        }
    }
    CHECK(c.total() == expected);
    CHECK(expected > 10000);
}

TEST_CASE("rows of eight cover the pixels of the quads, with the quads' weights bit for bit", "[raster]") {
    // rasterize_rows (the depth-only path) against rasterize's quads, on random triangles of
    // every size, clipped to tiles and to a target edge that is not a multiple of 8.
    std::mt19937 rng(77);
    std::uniform_real_distribution<float> coord(-40.0f, 240.0f);
    const raster::Rect clips[] = {{0, 0, 203, 117}, {64, 0, 128, 64}, {8, 40, 16, 48}};
    int compared = 0;
    for (int trial = 0; trial < 400; ++trial) {
        const auto at = [&] { return raster::ScreenVertex{coord(rng), coord(rng) * 0.5f, 0.5f, 1.0f}; };
        const raster::ScreenVertex v0 = at(), v1 = at(), v2 = at();
        const bool clockwise = raster::snapped_area2(v0, v1, v2) > 0;
        for (const raster::Rect& clip : clips) {
            const auto s = clockwise ? raster::setup_triangle(v0, v1, v2, clip, true)
                                     : raster::setup_triangle(v0, v2, v1, clip, true);
            if (!s) continue;
            // Per pixel: covered, and its two weights' bits.
            std::map<std::pair<int, int>, std::pair<float, float>> quads, rows;
            raster::rasterize(*s, clip, [&](const raster::QuadFragment& q) {
                for (int lane = 0; lane < 4; ++lane) {
                    if (q.mask & (1u << lane)) {
                        quads[{q.x + (lane & 1), q.y + (lane >> 1)}] = {q.l1[std::size_t(lane)], q.l2[std::size_t(lane)]};
                    }
                }
            });
            raster::rasterize_rows(*s, clip, [&](const raster::RowFragment& f) {
                REQUIRE(f.x % 8 == 0);
                REQUIRE(f.mask != 0u);
                REQUIRE(f.mask < 256u);
                for (int i = 0; i < 8; ++i) {
                    if (f.mask & (1u << i)) {
                        const bool fresh = rows.emplace(std::pair{f.x + i, f.y}, std::pair{f.l1[std::size_t(i)], f.l2[std::size_t(i)]}).second;
                        REQUIRE(fresh);  // each pixel once
                    }
                }
            });
            INFO("trial " << trial << " clip " << clip.left << ", " << clip.top);
            REQUIRE(rows.size() == quads.size());
            for (const auto& [pixel, weights] : quads) {
                const auto it = rows.find(pixel);
                REQUIRE(it != rows.end());
                CHECK(std::bit_cast<std::uint32_t>(it->second.first) == std::bit_cast<std::uint32_t>(weights.first));
                CHECK(std::bit_cast<std::uint32_t>(it->second.second) == std::bit_cast<std::uint32_t>(weights.second));
            }
            compared += int(quads.size());
        }
    }
    CHECK(compared > 100000);
}

TEST_CASE("the small-triangle paths give the block paths' quads and rows, bit for bit", "[raster]") {
    // The pixel-by-pixel paths (taken for a triangle's part of a tile up to small_triangle_pixels
    // across) run here on large triangles, which rasterize and rasterize_rows take by 8 x 8
    // blocks: the same quads in the same order with the same masks and weights, the same rows.
    std::mt19937 rng(91);
    std::uniform_real_distribution<float> coord(-20.0f, 120.0f);
    const raster::Rect clip{0, 0, 101, 93};
    int quads_compared = 0, rows_compared = 0;
    for (int trial = 0; trial < 300; ++trial) {
        // Half the trials on the pixel grid (edges through centres: the top-left rule decides).
        const auto s = random_setup(rng, coord, trial % 2 == 0, false, clip);
        if (!s) continue;
        const raster::Rect r = raster::intersect(s->bounds, clip);
        if (raster::detail::small_triangle(r)) continue;
        std::vector<raster::QuadFragment> blocks, pixels;
        raster::rasterize(*s, clip, [&](const raster::QuadFragment& q) { blocks.push_back(q); });
        auto keep_pixel = [&](const raster::QuadFragment& q) { pixels.push_back(q); };
        raster::detail::small_triangle_quads(*s, r, keep_pixel);
        INFO("trial " << trial);
        REQUIRE(pixels.size() == blocks.size());
        for (std::size_t i = 0; i < blocks.size(); ++i) {
            CHECK(pixels[i].x == blocks[i].x);
            CHECK(pixels[i].y == blocks[i].y);
            CHECK(pixels[i].mask == blocks[i].mask);
            CHECK(std::memcmp(pixels[i].l1.data(), blocks[i].l1.data(), sizeof(float) * 4) == 0);
            CHECK(std::memcmp(pixels[i].l2.data(), blocks[i].l2.data(), sizeof(float) * 4) == 0);
        }
        quads_compared += int(blocks.size());
        std::map<std::pair<int, int>, std::tuple<unsigned, std::array<float, 8>, std::array<float, 8>>> block_rows;
        raster::rasterize_rows(*s, clip, [&](const raster::RowFragment& f) { block_rows[{f.x, f.y}] = {f.mask, f.l1, f.l2}; });
        int rows = 0;
        auto compare_row = [&](const raster::RowFragment& f) {
            const auto it = block_rows.find({f.x, f.y});
            REQUIRE(it != block_rows.end());
            CHECK(std::get<0>(it->second) == f.mask);
            CHECK(std::memcmp(std::get<1>(it->second).data(), f.l1.data(), sizeof f.l1) == 0);
            CHECK(std::memcmp(std::get<2>(it->second).data(), f.l2.data(), sizeof f.l2) == 0);
            ++rows;
        };
        raster::detail::small_triangle_rows(*s, r, compare_row);
        CHECK(rows == int(block_rows.size()));
        rows_compared += rows;
    }
    CHECK(quads_compared > 20000);
    CHECK(rows_compared > 5000);
}

TEST_CASE("covers_rect says exactly when a triangle covers a whole rectangle, and rasterize_covered_rect gives rasterize's quads bit for bit", "[raster]") {
    // Large triangles against small rectangles (even left and top, as tiles; odd widths and
    // heights too), half of them with edges through pixel centres, where the top-left rule
    // decides a corner.
    std::mt19937 rng(17);
    std::uniform_real_distribution<float> coord(-60.0f, 160.0f);
    std::uniform_int_distribution<int> corner(0, 40), extent(1, 21);
    const raster::Rect clip{0, 0, 101, 93};
    int covered = 0, not_covered = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const auto s = random_setup(rng, coord, trial % 2 == 0, true, clip);
        if (!s) continue;
        const int left = 2 * corner(rng), top = 2 * corner(rng);
        const raster::Rect rect{left, top, left + extent(rng), top + extent(rng)};
        std::map<std::pair<int, int>, raster::QuadFragment> quads;
        int pixels = 0;
        raster::rasterize(*s, rect, [&](const raster::QuadFragment& q) {
            quads[{q.x, q.y}] = q;
            pixels += std::popcount(q.mask);
        });
        const bool whole = pixels == (rect.right - rect.left) * (rect.bottom - rect.top);
        INFO("trial " << trial);
        REQUIRE(raster::covers_rect(*s, rect) == whole);
        if (!whole) {
            ++not_covered;
            continue;
        }
        ++covered;
        std::size_t seen = 0;
        raster::rasterize_covered_rect(*s, rect, [&](const raster::QuadFragment& q) {
            const auto it = quads.find({q.x, q.y});
            REQUIRE(it != quads.end());
            CHECK(q.mask == it->second.mask);
            CHECK(std::memcmp(q.l1.data(), it->second.l1.data(), sizeof q.l1) == 0);
            CHECK(std::memcmp(q.l2.data(), it->second.l2.data(), sizeof q.l2) == 0);
            ++seen;
        });
        CHECK(seen == quads.size());
    }
    CHECK(covered > 300);
    CHECK(not_covered > 300);
}

TEST_CASE("points cover the one pixel whose centre lies in their square", "[raster]") {
    auto state = test::counting_state(8, 8, pipeline::Topology::PointList);
    const std::vector<glm::vec2> points{{2.5f, 2.5f}, {4.0f, 4.0f}, {6.99f, 1.01f}};
    const Coverage c = cover_screen(8, 8, points, 1, state, false);
    CHECK(c.total() == 3);
    CHECK(c.at(2, 2) == 1);
    CHECK(c.at(3, 3) == 1);  // on the corner of four pixels: the square's top-left edges own (3.5, 3.5)
    CHECK(c.at(6, 1) == 1);  // square [6.49, 7.49) x [0.51, 1.51) holds the centre (6.5, 1.5)
}

TEST_CASE("aliased lines follow the diamond-exit rule", "[raster]") {
    auto state = test::counting_state(10, 10, pipeline::Topology::LineList);
    SECTION("x-major along a row of centres: the end diamond is not left, the start one is not touched") {
        const Coverage c = cover_screen(10, 10, std::vector<glm::vec2>{{1.0f, 2.5f}, {6.0f, 2.5f}}, 2, state, false);
        CHECK(covered_set(c) == std::set<std::pair<int, int>>{{1, 2}, {2, 2}, {3, 2}, {4, 2}, {5, 2}});
    }
    SECTION("y-major along a column: the start on a diamond's bottom corner covers it") {
        const Coverage c = cover_screen(10, 10, std::vector<glm::vec2>{{2.5f, 1.0f}, {2.5f, 6.0f}}, 2, state, false);
        CHECK(covered_set(c) == std::set<std::pair<int, int>>{{2, 0}, {2, 1}, {2, 2}, {2, 3}, {2, 4}});
    }
    SECTION("a line ending inside a diamond does not cover that pixel") {
        const Coverage c = cover_screen(10, 10, std::vector<glm::vec2>{{0.5f, 0.5f}, {3.5f, 0.5f}}, 2, state, false);
        CHECK(covered_set(c) == std::set<std::pair<int, int>>{{0, 0}, {1, 0}, {2, 0}});
    }
    SECTION("a diagonal covers one pixel per column") {
        const Coverage c = cover_screen(10, 10, std::vector<glm::vec2>{{0.5f, 0.7f}, {8.5f, 8.2f}}, 2, state, false);
        CHECK(c.total() == 8);
        CHECK(c.max() == 1);
        for (int x = 0; x < 8; ++x) {
            int in_column = 0;
            for (int y = 0; y < 10; ++y) in_column += c.at(x, y);
            CHECK(in_column == 1);
        }
    }
    SECTION("a line strip draws each segment, its shared vertex once") {
        state.topology.kind = pipeline::Topology::LineStrip;
        const std::vector<glm::vec2> strip{{0.5f, 1.5f}, {5.5f, 1.5f}, {5.5f, 7.5f}};
        raster::Surface target(10, 10, raster::Format::R32_FLOAT);
        target.clear(glm::vec4(0.0f));
        pipeline::RenderTargets targets;
        targets.color[0] = &target;
        // Through the clip path: a strip of three vertices is two lines.
        std::vector<test::PositionVertex> v;
        for (auto p : strip) v.push_back({{p.x / 5.0f - 1.0f, 1.0f - p.y / 5.0f, 0.5f, 1.0f}});
        pipeline::Renderer renderer;
        const auto stats = renderer.draw(test::CountingShader{}, std::span<const test::PositionVertex>(v), state, targets);
        CHECK(stats.primitives == 2);
        const Coverage c = test::read_counts(target);
        CHECK(c.max() == 1);
        CHECK(c.total() == 5 + 6);
    }
}

TEST_CASE("the viewport maps NDC onto its own rectangle and clips to it", "[raster]") {
    // TopLeftX 2, TopLeftY 3, 4 x 5 pixels inside a 10 x 10 target: a quad covering all of NDC
    // (and beyond it, so that the viewport, not the primitive, bounds the pixels) covers exactly
    // columns 2 .. 5 and rows 3 .. 7.
    auto state = test::counting_state(10, 10, pipeline::Topology::TriangleList);
    state.viewport = {2.0f, 3.0f, 4.0f, 5.0f, 0.0f, 1.0f};
    const std::vector<glm::vec4> quad{{-1.5f, -1.5f, 0.5f, 1.0f}, {-1.5f, 1.5f, 0.5f, 1.0f}, {1.5f, 1.5f, 0.5f, 1.0f},
                                      {-1.5f, -1.5f, 0.5f, 1.0f}, {1.5f, 1.5f, 0.5f, 1.0f}, {1.5f, -1.5f, 0.5f, 1.0f}};
    const Coverage c = test::cover_clip(10, 10, quad, state);
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 10; ++x) CHECK(c.at(x, y) == ((x >= 2 && x < 6 && y >= 3 && y < 8) ? 1 : 0));
    // NDC (0, 0) lands on the viewport's centre (4, 5.5): a point's square there,
    // [3.5, 4.5) x [5, 6), holds exactly the centre (3.5, 5.5) of pixel (3, 5).
    state.topology.kind = pipeline::Topology::PointList;
    const std::vector<glm::vec4> centre{{0.0f, 0.0f, 0.5f, 1.0f}};
    const Coverage p = test::cover_clip(10, 10, centre, state);
    CHECK(p.total() == 1);
    CHECK(p.at(3, 5) == 1);
}
