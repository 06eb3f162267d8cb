// Tests of the fixed-function tessellator (pipeline/tessellator.hpp).
//
// Where the expected numbers come from:
// - The exact point and triangle lists of the "by hand" cases were worked out by stepping
//   through the reference algorithm (CHWTessellator) on paper; the derivation is in comments.
// - The count table was produced by Microsoft's reference tessellator as compiled into Mesa
//   22.3 (llvmpipe runs CHWTessellator for GL tessellation): a patch was drawn through GL
//   transform feedback with each factor set, and the points (point mode) and primitives
//   written were counted. The same harness compared every coordinate of ~21 million primitives
//   bit for bit against this implementation (random and swept factors, all domains and
//   partitionings); it is not part of the build since it needs a GL driver.
// - The rest are properties D3D11 guarantees (watertight shared edges, winding, symmetry).
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "pipeline/tessellator.hpp"

using namespace tessera::pipeline;

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

constexpr std::array<Partitioning, 4> all_partitionings = {
    Partitioning::Integer, Partitioning::Pow2, Partitioning::FractionalOdd,
    Partitioning::FractionalEven};

OutputTopology default_topology(Domain d) {
    return d == Domain::Isoline ? OutputTopology::Line : OutputTopology::TriangleCW;
}

// Coordinates are multiples of 2^-16: compare them as exact integers.
std::int64_t fixed(float f) {
    const float scaled = f * 65536.0f;
    REQUIRE(scaled == std::floor(scaled));
    return static_cast<std::int64_t>(scaled);
}

using Key = std::pair<std::int64_t, std::int64_t>;
Key key(const glm::vec3& p) { return {fixed(p.x), fixed(p.y)}; }

std::set<Key> point_set(const TessellatorOutput& out) {
    std::set<Key> keys;
    for (const auto& p : out.points) keys.insert(key(p));
    return keys;
}

// The reference's "clockwise": positive (b - a) x (c - a) in (u, v), i.e. clockwise when
// drawn with u to the right and v pointing down. Computed exactly in 64-bit integers.
std::int64_t cross(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c) {
    const std::int64_t bu = fixed(b.x) - fixed(a.x), bv = fixed(b.y) - fixed(a.y);
    const std::int64_t cu = fixed(c.x) - fixed(a.x), cv = fixed(c.y) - fixed(a.y);
    return bu * cv - bv * cu;
}

std::vector<std::int64_t> sorted_coordinate_on(const TessellatorOutput& out, int fixed_axis,
                                               float fixed_value) {
    std::vector<std::int64_t> values;
    for (const auto& p : out.points) {
        if (p[fixed_axis] == fixed_value) values.push_back(fixed(p[1 - fixed_axis]));
    }
    std::sort(values.begin(), values.end());
    return values;
}

// Every index in range, every point a finite multiple of 2^-16 inside the domain; returns a
// description of the first problem, or an empty string.
std::string problem_in(const TessellatorOutput& out, Domain domain, OutputTopology topology) {
    if (out.indices.size() % indices_per_primitive(topology) != 0) return "index count";
    for (std::uint32_t i : out.indices) {
        if (i >= out.points.size()) return "index " + std::to_string(i) + " out of range";
    }
    for (const auto& p : out.points) {
        const bool bad =
            !std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z) || p.x < 0.0f ||
            p.x > 1.0f || p.y < 0.0f || p.y > 1.0f || p.x * 65536.0f != std::floor(p.x * 65536.0f) ||
            p.y * 65536.0f != std::floor(p.y * 65536.0f) ||
            (domain == Domain::Tri ? (p.z < 0.0f || p.z != 1.0f - p.x - p.y) : p.z != 0.0f);
        if (bad) {
            return "point (" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " +
                   std::to_string(p.z) + ")";
        }
    }
    return {};
}

std::vector<glm::vec3> vec3s(std::initializer_list<std::array<float, 2>> uvs) {
    std::vector<glm::vec3> points;
    for (const auto& uv : uvs) points.emplace_back(uv[0], uv[1], 0.0f);
    return points;
}

}  // namespace

TEST_CASE("tessellator: wrong factor counts and topologies throw std::invalid_argument",
          "[tessellator]") {
    const std::vector<float> three = {1, 1, 1}, four = {1, 1, 1, 1}, two = {2, 2}, one = {2};
    TessellatorOutput out;
    out.points.emplace_back(0.25f, 0.25f, 0.0f);  // must survive a rejected call
    CHECK_THROWS_WITH(tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW,
                                 three, two, out),
                      Catch::Contains("quad domain takes 4 outer factors, got 3"));
    CHECK_THROWS_WITH(tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW,
                                 four, one, out),
                      Catch::Contains("quad domain takes 2 inner factors, got 1"));
    CHECK_THROWS_WITH(tessellate(Domain::Tri, Partitioning::Integer, OutputTopology::TriangleCW,
                                 four, one, out),
                      Catch::Contains("tri domain takes 3 outer factors, got 4"));
    CHECK_THROWS_WITH(tessellate(Domain::Tri, Partitioning::Integer, OutputTopology::TriangleCW,
                                 three, std::vector<float>{}, out),
                      Catch::Contains("tri domain takes 1 inner factors, got 0"));
    CHECK_THROWS_WITH(tessellate(Domain::Isoline, Partitioning::Integer, OutputTopology::Line,
                                 two, one, out),
                      Catch::Contains("isoline domain takes 0 inner factors, got 1"));
    CHECK_THROWS_WITH(tessellate(Domain::Isoline, Partitioning::Integer, OutputTopology::Line,
                                 three, std::vector<float>{}, out),
                      Catch::Contains("isoline domain takes 2 outer factors, got 3"));
    CHECK_THROWS_WITH(tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::Line, four,
                                 two, out),
                      Catch::Contains("'line' is not valid for the quad domain"));
    CHECK_THROWS_WITH(tessellate(Domain::Isoline, Partitioning::Integer,
                                 OutputTopology::TriangleCCW, two, std::vector<float>{}, out),
                      Catch::Contains("'triangle_ccw' is not valid for the isoline domain"));
    CHECK_THROWS_AS(tessellate(static_cast<Domain>(7), Partitioning::Integer,
                               OutputTopology::Point, four, two, out),
                    std::invalid_argument);
    CHECK_THROWS_WITH(tessellate(Domain::Quad, static_cast<Partitioning>(9),
                                 OutputTopology::Point, four, two, out),
                      Catch::Contains("invalid Partitioning value 9"));
    REQUIRE(out.points.size() == 1);  // untouched
    CHECK(out.points[0].x == 0.25f);
}

TEST_CASE("tessellator: names round-trip", "[tessellator]") {
    for (Domain d : {Domain::Quad, Domain::Tri, Domain::Isoline}) {
        CHECK(parse_domain(to_string(d)) == d);
    }
    for (Partitioning p : all_partitionings) CHECK(parse_partitioning(to_string(p)) == p);
    for (OutputTopology t : {OutputTopology::Point, OutputTopology::Line,
                             OutputTopology::TriangleCW, OutputTopology::TriangleCCW}) {
        CHECK(parse_output_topology(to_string(t)) == t);
    }
    CHECK(to_string(Partitioning::FractionalOdd) == "fractional_odd");
    CHECK(to_string(OutputTopology::TriangleCCW) == "triangle_ccw");
    CHECK_FALSE(parse_domain("Quad").has_value());
    CHECK_FALSE(parse_partitioning("odd").has_value());
    CHECK_FALSE(parse_output_topology("triangle").has_value());
}

TEST_CASE("tessellator: integer quad 1,1,1,1 / 2,2 exactly (worked by hand)", "[tessellator]") {
    // Outer factor 1 is odd: 2 points per edge at 0 and 1. Inside 2 is even: 3 points at 0,
    // 1/2, 1, so there is no inner ring, only the degenerate centre "row" of one point.
    // The outer ring runs clockwise from (0, 1): the u = 0 edge reversed (v = 1), v = 0
    // (u = 0), u = 1 (v = 0), v = 1 reversed (u = 1). The centre point comes last. Stitching
    // each outer edge (odd, half count 0) to the centre (even, half count 1) makes a single
    // "triangle pointing inside" (centre, outer p, outer p + 1); on edge 3 the wrapped index
    // 4 is patched back to 0.
    const auto out = tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW,
                                std::vector<float>{1, 1, 1, 1}, std::vector<float>{2, 2});
    CHECK_FALSE(out.culled);
    CHECK(out.points == vec3s({{0, 1}, {0, 0}, {1, 0}, {1, 1}, {0.5f, 0.5f}}));
    CHECK(out.indices == std::vector<std::uint32_t>{4, 0, 1, 4, 1, 2, 4, 2, 3, 4, 3, 0});

    const auto ccw = tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCCW,
                                std::vector<float>{1, 1, 1, 1}, std::vector<float>{2, 2});
    CHECK(ccw.points == out.points);
    CHECK(ccw.indices == std::vector<std::uint32_t>{4, 1, 0, 4, 2, 1, 4, 3, 2, 4, 0, 3});

    const auto points = tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::Point,
                                   std::vector<float>{1, 1, 1, 1}, std::vector<float>{2, 2});
    CHECK(points.points == out.points);
    CHECK(points.indices == std::vector<std::uint32_t>{0, 1, 2, 3, 4});
}

TEST_CASE("tessellator: integer quad 3,1,2,4 / 3,2 exactly (worked by hand)", "[tessellator]") {
    // Edge points: factor 3 (odd) at 0, 0x5555, 0xaaab, 1 (1/3 and 2/3 rounded in 16.16:
    // 0.3333282470703125 and 0.6666717529296875); 1 at 0, 1; 2 (even) at 0, 1/2, 1; 4 at
    // multiples of 1/4. Inside u = 3: 4 points like edge factor 3; inside v = 2: 3 points.
    // Outer ring: u = 0 edge reversed (v = 1, 2/3, 1/3), v = 0 edge (u = 0), u = 1 edge
    // (v = 0, 1/2), v = 1 edge reversed (u = 1, 3/4, 1/2, 1/4): 10 points. No inner ring
    // (min(4, 3) / 2 = 1); inside v is even so the centre is a row along u at v = 1/2:
    // u = 1/3, 2/3 (points 10, 11).
    // Stitching ring 1 (edge: inside row, half counts after the odd -1):
    //   edge 0 (in 1 even, out 1 odd): outside (0,1,10), inside-pointing (10,1,2), outside
    //     (2,3,10).
    //   edge 1 (in 1 odd, out 0 odd): a quad in the middle: (10,3,11), (11,3,4).
    //   edge 2 (in 1 even, out 1 even): outside (4,5,11), (5,6,11).
    //   edge 3 is the degenerate ring (inverted indices 12 -> 11, 13 -> 10, corner 10 -> 0):
    //     (6,7,11), loop entry 1 advances outside (7,8,11), outside-pointing middle
    //     (11,8,10), (8,9,10), and the wrap-around (9,0,10).
    const auto out = tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW,
                                std::vector<float>{3, 1, 2, 4}, std::vector<float>{3, 2});
    const float third = 0.3333282470703125f, two_thirds = 0.6666717529296875f;
    CHECK(out.points == vec3s({{0, 1},
                               {0, two_thirds},
                               {0, third},
                               {0, 0},
                               {1, 0},
                               {1, 0.5f},
                               {1, 1},
                               {0.75f, 1},
                               {0.5f, 1},
                               {0.25f, 1},
                               {third, 0.5f},
                               {two_thirds, 0.5f}}));
    CHECK(out.indices == std::vector<std::uint32_t>{0, 1, 10, 10, 1, 2, 2,  3, 10, 10, 3, 11,
                                                    11, 3, 4, 4, 5, 11, 5,  6, 11, 6,  7, 11,
                                                    7, 8, 11, 11, 8, 10, 8, 9, 10, 9,  0, 10});
    // Edge point counts follow the (integer) edge factors: factor + 1 points on each edge.
    CHECK(sorted_coordinate_on(out, 0, 0.0f).size() == 4);  // u = 0 edge, factor 3
    CHECK(sorted_coordinate_on(out, 1, 0.0f).size() == 2);  // v = 0 edge, factor 1
    CHECK(sorted_coordinate_on(out, 0, 1.0f).size() == 3);  // u = 1 edge, factor 2
    CHECK(sorted_coordinate_on(out, 1, 1.0f).size() == 5);  // v = 1 edge, factor 4
}

TEST_CASE("tessellator: minimum patches and an isoline exactly", "[tessellator]") {
    // All factors 1 (integer, pow2 or fractional_odd): the reference's special case.
    for (Partitioning p : {Partitioning::Integer, Partitioning::Pow2, Partitioning::FractionalOdd}) {
        const auto quad = tessellate(Domain::Quad, p, OutputTopology::TriangleCW,
                                     std::vector<float>{1, 1, 1, 1}, std::vector<float>{1, 1});
        CHECK(quad.points == vec3s({{0, 0}, {1, 0}, {1, 1}, {0, 1}}));
        CHECK(quad.indices == std::vector<std::uint32_t>{0, 1, 3, 1, 2, 3});
        const auto tri = tessellate(Domain::Tri, p, OutputTopology::TriangleCCW,
                                    std::vector<float>{1, 1, 1}, std::vector<float>{1});
        CHECK(tri.points == std::vector<glm::vec3>{{0, 1, 0}, {0, 0, 1}, {1, 0, 0}});
        CHECK(tri.indices == std::vector<std::uint32_t>{0, 2, 1});
    }
    // Isoline: density 2 gives lines at v = 0 and 1/2 (none at v = 1); detail 4 gives 5
    // points per line at multiples of 1/4; lines join consecutive points.
    const auto iso = tessellate(Domain::Isoline, Partitioning::Integer, OutputTopology::Line,
                                std::vector<float>{2, 4}, std::vector<float>{});
    CHECK(iso.points == vec3s({{0, 0}, {0.25f, 0}, {0.5f, 0}, {0.75f, 0}, {1, 0},
                               {0, 0.5f}, {0.25f, 0.5f}, {0.5f, 0.5f}, {0.75f, 0.5f}, {1, 0.5f}}));
    CHECK(iso.indices ==
          std::vector<std::uint32_t>{0, 1, 1, 2, 2, 3, 3, 4, 5, 6, 6, 7, 7, 8, 8, 9});
}

TEST_CASE("tessellator: integer quad with all factors N has (N+1)^2 points, 2 N^2 triangles",
          "[tessellator]") {
    TessellatorOutput out;
    for (int n = 1; n <= 64; ++n) {
        const float f = static_cast<float>(n);
        for (Partitioning p : {Partitioning::Integer, Partitioning::Pow2}) {
            tessellate(Domain::Quad, p, OutputTopology::TriangleCW,
                       std::vector<float>{f, f, f, f}, std::vector<float>{f, f}, out);
            INFO("N = " << n);
            CHECK(out.points.size() == static_cast<std::size_t>((n + 1) * (n + 1)));
            CHECK(out.indices.size() == static_cast<std::size_t>(3 * 2 * n * n));
            // A regular grid: every point is (i / N, j / N) rounded to 16.16, i.e. the point
            // set has N + 1 distinct u and N + 1 distinct v values.
            std::set<std::int64_t> us, vs;
            for (const auto& pt : out.points) {
                us.insert(fixed(pt.x));
                vs.insert(fixed(pt.y));
            }
            CHECK(us.size() == static_cast<std::size_t>(n + 1));
            CHECK(vs.size() == static_cast<std::size_t>(n + 1));
        }
        // Integer tri with all factors N: concentric rings of 3N, 3(N - 2), ... points, down
        // to a centre point (N even) or a centre triangle (N odd). A ring whose edges have m
        // segments is stitched to the next with 3 (2m - 2) triangles.
        tessellate(Domain::Tri, Partitioning::Integer, OutputTopology::TriangleCW,
                   std::vector<float>{f, f, f}, std::vector<float>{f}, out);
        const int h = n / 2;
        const int tri_points = n % 2 == 0 ? 1 + 3 * h * (h + 1) : 3 * (h + 1) * (h + 1);
        const int tri_triangles = n % 2 == 0 ? 6 * h * h : 6 * h * (h + 1) + 1;
        CHECK(out.points.size() == static_cast<std::size_t>(tri_points));
        CHECK(out.indices.size() == static_cast<std::size_t>(3 * tri_triangles));
    }
}

TEST_CASE("tessellator: point and primitive counts match the reference", "[tessellator]") {
    struct Row {
        Domain domain;
        Partitioning partitioning;
        std::vector<float> outer, inner;
        std::size_t points, primitives;  // primitives: triangles, or lines for the isoline
    };
    // From Mesa 22.3's build of Microsoft's reference tessellator (see the top of the file).
    const std::vector<Row> rows = {
        {Domain::Quad, Partitioning::Integer, {1, 1, 1, 1}, {1, 1}, 4, 2},
        {Domain::Quad, Partitioning::Pow2, {1, 1, 1, 1}, {1, 1}, 4, 2},
        {Domain::Quad, Partitioning::FractionalOdd, {1, 1, 1, 1}, {1, 1}, 4, 2},
        {Domain::Quad, Partitioning::FractionalEven, {1, 1, 1, 1}, {1, 1}, 9, 8},
        {Domain::Quad, Partitioning::Integer, {1, 1, 1, 1}, {2, 2}, 5, 4},
        {Domain::Quad, Partitioning::FractionalOdd, {1, 1, 1, 1}, {2, 2}, 8, 10},
        {Domain::Quad, Partitioning::FractionalEven, {1, 1, 1, 1}, {2, 2}, 9, 8},
        {Domain::Quad, Partitioning::Integer, {3, 1, 2, 4}, {3, 2}, 12, 12},
        {Domain::Quad, Partitioning::Pow2, {3, 1, 2, 4}, {3, 2}, 12, 12},
        {Domain::Quad, Partitioning::FractionalOdd, {3, 1, 2, 4}, {3, 2}, 16, 18},
        {Domain::Quad, Partitioning::FractionalEven, {3, 1, 2, 4}, {3, 2}, 15, 16},
        {Domain::Quad, Partitioning::Integer, {4, 4, 4, 4}, {1, 1}, 17, 16},
        {Domain::Quad, Partitioning::FractionalOdd, {4, 4, 4, 4}, {1, 1}, 24, 26},
        {Domain::Quad, Partitioning::FractionalEven, {4, 4, 4, 4}, {1, 1}, 17, 16},
        {Domain::Quad, Partitioning::Integer, {1, 1, 1, 1}, {5, 3}, 12, 18},
        {Domain::Quad, Partitioning::FractionalOdd, {1, 1, 1, 1}, {5, 3}, 12, 18},
        {Domain::Quad, Partitioning::FractionalEven, {1, 1, 1, 1}, {5, 3}, 23, 36},
        {Domain::Quad, Partitioning::Integer, {1.5f, 1.5f, 1.5f, 1.5f}, {1.5f, 1.5f}, 9, 8},
        {Domain::Quad, Partitioning::FractionalOdd, {1.5f, 1.5f, 1.5f, 1.5f}, {1.5f, 1.5f}, 16, 18},
        {Domain::Quad, Partitioning::FractionalEven, {1.5f, 1.5f, 1.5f, 1.5f}, {1.5f, 1.5f}, 9, 8},
        {Domain::Quad, Partitioning::Integer, {2.3f, 2.3f, 2.3f, 2.3f}, {2.3f, 2.3f}, 16, 18},
        {Domain::Quad, Partitioning::Pow2, {2.3f, 2.3f, 2.3f, 2.3f}, {2.3f, 2.3f}, 16, 18},
        {Domain::Quad, Partitioning::FractionalOdd, {2.3f, 2.3f, 2.3f, 2.3f}, {2.3f, 2.3f}, 16, 18},
        {Domain::Quad, Partitioning::FractionalEven, {2.3f, 2.3f, 2.3f, 2.3f}, {2.3f, 2.3f}, 25, 32},
        {Domain::Quad, Partitioning::Integer, {2.3f, 5.5f, 1, 7.25f}, {3.7f, 4.1f}, 30, 40},
        {Domain::Quad, Partitioning::FractionalOdd, {2.3f, 5.5f, 1, 7.25f}, {3.7f, 4.1f}, 36, 50},
        {Domain::Quad, Partitioning::FractionalEven, {2.3f, 5.5f, 1, 7.25f}, {3.7f, 4.1f}, 35, 48},
        {Domain::Quad, Partitioning::Integer, {63.9f, 63.9f, 63.9f, 63.9f}, {63.9f, 63.9f}, 4225, 8192},
        {Domain::Quad, Partitioning::FractionalOdd, {63.9f, 63.9f, 63.9f, 63.9f}, {63.9f, 63.9f}, 4096, 7938},
        {Domain::Quad, Partitioning::FractionalEven, {63.9f, 63.9f, 63.9f, 63.9f}, {63.9f, 63.9f}, 4225, 8192},
        {Domain::Quad, Partitioning::Integer, {64, 64, 64, 64}, {64, 64}, 4225, 8192},
        {Domain::Quad, Partitioning::FractionalOdd, {64, 64, 64, 64}, {64, 64}, 4096, 7938},
        {Domain::Quad, Partitioning::FractionalEven, {64, 64, 64, 64}, {64, 64}, 4225, 8192},
        {Domain::Quad, Partitioning::Integer, {100, 100, 100, 100}, {100, 100}, 4225, 8192},
        {Domain::Quad, Partitioning::Pow2, {100, 100, 100, 100}, {100, 100}, 4225, 8192},
        {Domain::Quad, Partitioning::FractionalOdd, {100, 100, 100, 100}, {100, 100}, 4096, 7938},
        {Domain::Quad, Partitioning::FractionalEven, {100, 100, 100, 100}, {100, 100}, 4225, 8192},
        {Domain::Quad, Partitioning::Integer, {kInf, 2, 3, 4}, {kInf, 5}, 325, 575},
        {Domain::Quad, Partitioning::FractionalOdd, {kInf, 2, 3, 4}, {kInf, 5}, 322, 568},
        {Domain::Quad, Partitioning::FractionalEven, {kInf, 2, 3, 4}, {kInf, 5}, 389, 702},
        {Domain::Quad, Partitioning::Integer, {5, 6, 7, 8}, {kNaN, kNaN}, 27, 26},
        {Domain::Quad, Partitioning::FractionalOdd, {5, 6, 7, 8}, {kNaN, kNaN}, 32, 34},
        {Domain::Quad, Partitioning::FractionalEven, {5, 6, 7, 8}, {kNaN, kNaN}, 29, 28},
        {Domain::Quad, Partitioning::Integer, {0.25f, 0.5f, 0.75f, 0.9f}, {-3, 0}, 4, 2},
        {Domain::Quad, Partitioning::FractionalOdd, {0.25f, 0.5f, 0.75f, 0.9f}, {-3, 0}, 4, 2},
        {Domain::Quad, Partitioning::FractionalEven, {0.25f, 0.5f, 0.75f, 0.9f}, {-3, 0}, 9, 8},
        {Domain::Tri, Partitioning::Integer, {1, 1, 1}, {1}, 3, 1},
        {Domain::Tri, Partitioning::FractionalOdd, {1, 1, 1}, {1}, 3, 1},
        {Domain::Tri, Partitioning::FractionalEven, {1, 1, 1}, {1}, 7, 6},
        {Domain::Tri, Partitioning::Integer, {3, 1, 2}, {3}, 9, 10},
        {Domain::Tri, Partitioning::FractionalOdd, {3, 1, 2}, {3}, 10, 11},
        {Domain::Tri, Partitioning::FractionalEven, {3, 1, 2}, {3}, 15, 20},
        {Domain::Tri, Partitioning::Integer, {1, 1, 1}, {2}, 4, 3},
        {Domain::Tri, Partitioning::FractionalOdd, {1, 1, 1}, {2}, 6, 7},
        {Domain::Tri, Partitioning::FractionalEven, {1, 1, 1}, {2}, 7, 6},
        {Domain::Tri, Partitioning::Integer, {4, 4, 4}, {1}, 13, 12},
        {Domain::Tri, Partitioning::FractionalOdd, {4, 4, 4}, {1}, 18, 19},
        {Domain::Tri, Partitioning::FractionalEven, {4, 4, 4}, {1}, 13, 12},
        {Domain::Tri, Partitioning::Integer, {1.5f, 1.5f, 1.5f}, {1.5f}, 7, 6},
        {Domain::Tri, Partitioning::FractionalOdd, {1.5f, 1.5f, 1.5f}, {1.5f}, 12, 13},
        {Domain::Tri, Partitioning::FractionalEven, {1.5f, 1.5f, 1.5f}, {1.5f}, 7, 6},
        {Domain::Tri, Partitioning::Integer, {2.3f, 2.3f, 2.3f}, {2.3f}, 12, 13},
        {Domain::Tri, Partitioning::FractionalOdd, {2.3f, 2.3f, 2.3f}, {2.3f}, 12, 13},
        {Domain::Tri, Partitioning::FractionalEven, {2.3f, 2.3f, 2.3f}, {2.3f}, 19, 24},
        {Domain::Tri, Partitioning::Integer, {2.3f, 5.5f, 1}, {3.7f}, 17, 22},
        {Domain::Tri, Partitioning::FractionalOdd, {2.3f, 5.5f, 1}, {3.7f}, 23, 33},
        {Domain::Tri, Partitioning::FractionalEven, {2.3f, 5.5f, 1}, {3.7f}, 19, 24},
        {Domain::Tri, Partitioning::Integer, {63.9f, 63.9f, 63.9f}, {63.9f}, 3169, 6144},
        {Domain::Tri, Partitioning::FractionalOdd, {63.9f, 63.9f, 63.9f}, {63.9f}, 3072, 5953},
        {Domain::Tri, Partitioning::FractionalEven, {63.9f, 63.9f, 63.9f}, {63.9f}, 3169, 6144},
        {Domain::Tri, Partitioning::Integer, {64, 64, 64}, {64}, 3169, 6144},
        {Domain::Tri, Partitioning::FractionalOdd, {64, 64, 64}, {64}, 3072, 5953},
        {Domain::Tri, Partitioning::FractionalEven, {64, 64, 64}, {64}, 3169, 6144},
        {Domain::Tri, Partitioning::Integer, {100, 100, 100}, {100}, 3169, 6144},
        {Domain::Tri, Partitioning::FractionalOdd, {100, 100, 100}, {100}, 3072, 5953},
        {Domain::Tri, Partitioning::FractionalEven, {100, 100, 100}, {100}, 3169, 6144},
        {Domain::Tri, Partitioning::Integer, {kInf, 7, 2}, {kNaN}, 74, 73},
        {Domain::Tri, Partitioning::FractionalOdd, {kInf, 7, 2}, {kNaN}, 76, 77},
        {Domain::Tri, Partitioning::FractionalEven, {kInf, 7, 2}, {kNaN}, 75, 74},
        {Domain::Isoline, Partitioning::Integer, {1, 1}, {}, 2, 1},
        {Domain::Isoline, Partitioning::FractionalOdd, {1, 1}, {}, 2, 1},
        {Domain::Isoline, Partitioning::FractionalEven, {1, 1}, {}, 3, 2},
        {Domain::Isoline, Partitioning::Integer, {3, 5}, {}, 18, 15},
        {Domain::Isoline, Partitioning::FractionalOdd, {3, 5}, {}, 18, 15},
        {Domain::Isoline, Partitioning::FractionalEven, {3, 5}, {}, 21, 18},
        {Domain::Isoline, Partitioning::Integer, {2.3f, 7.5f}, {}, 27, 24},
        {Domain::Isoline, Partitioning::FractionalOdd, {2.3f, 7.5f}, {}, 30, 27},
        {Domain::Isoline, Partitioning::FractionalEven, {2.3f, 7.5f}, {}, 27, 24},
        {Domain::Isoline, Partitioning::Integer, {1.5f, 63.9f}, {}, 130, 128},
        {Domain::Isoline, Partitioning::FractionalOdd, {1.5f, 63.9f}, {}, 128, 126},
        {Domain::Isoline, Partitioning::FractionalEven, {1.5f, 63.9f}, {}, 130, 128},
        {Domain::Isoline, Partitioning::Integer, {64, 64}, {}, 4160, 4096},
        {Domain::Isoline, Partitioning::FractionalOdd, {64, 64}, {}, 4096, 4032},
        {Domain::Isoline, Partitioning::FractionalEven, {64, 64}, {}, 4160, 4096},
        {Domain::Isoline, Partitioning::Integer, {100, kInf}, {}, 4160, 4096},
        {Domain::Isoline, Partitioning::Pow2, {100, kInf}, {}, 4160, 4096},
        {Domain::Isoline, Partitioning::FractionalOdd, {100, kInf}, {}, 4096, 4032},
        {Domain::Isoline, Partitioning::FractionalEven, {100, kInf}, {}, 4160, 4096},
    };
    TessellatorOutput out;
    for (const Row& row : rows) {
        INFO(to_string(row.domain) << " " << to_string(row.partitioning) << " outer "
                                   << Catch::Detail::stringify(row.outer) << " inner "
                                   << Catch::Detail::stringify(row.inner));
        const OutputTopology topology = default_topology(row.domain);
        tessellate(row.domain, row.partitioning, topology, row.outer, row.inner, out);
        CHECK_FALSE(out.culled);
        CHECK(out.points.size() == row.points);
        CHECK(out.indices.size() == row.primitives * indices_per_primitive(topology));
        CHECK(problem_in(out, row.domain, topology).empty());
        tessellate(row.domain, row.partitioning, OutputTopology::Point, row.outer, row.inner, out);
        CHECK(out.indices.size() == row.points);
    }
}

namespace {
// FNV-1a (64 bit) over the bit patterns of every vertex's coordinates, in primitive order:
// u, v for quad and isoline, u, v, w for tri.
std::uint64_t fingerprint(const TessellatorOutput& out, Domain domain) {
    std::uint64_t h = 1469598103934665603ull;
    const int components = domain == Domain::Tri ? 3 : 2;
    for (std::uint32_t index : out.indices) {
        for (int c = 0; c < components; ++c) {
            std::uint32_t bits = 0;
            std::memcpy(&bits, &out.points[index][c], sizeof bits);
            for (int byte = 0; byte < 4; ++byte) {
                h ^= (bits >> (8 * byte)) & 0xffu;
                h *= 1099511628211ull;
            }
        }
    }
    return h;
}
}  // namespace

TEST_CASE("tessellator: every coordinate matches the reference (fingerprints)", "[tessellator]") {
    struct Row {
        Domain domain;
        Partitioning partitioning;
        OutputTopology topology;
        std::vector<float> outer, inner;
        std::size_t primitives;
        std::uint64_t fingerprint;
    };
    // Computed from Mesa 22.3's build of Microsoft's reference tessellator (see the top of the
    // file) over the vertices it streamed out, primitive by primitive: a match means the same
    // points, in the same primitives, in the same order, with the same winding.
    const std::vector<Row> rows = {
{Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW, {5, 5, 5, 5}, {5, 5}, 50, 0xa589184d4708774full},
        {Domain::Quad, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {5, 5, 5, 5}, {5, 5}, 50, 0xa589184d4708774full},
        {Domain::Quad, Partitioning::FractionalEven, OutputTopology::TriangleCW, {5, 5, 5, 5}, {5, 5}, 72, 0xb5a4ca218954de6full},
        {Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW, {9, 9, 9, 9}, {9, 9}, 162, 0x16b161294ff4dbdbull},
        {Domain::Quad, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {9, 9, 9, 9}, {9, 9}, 162, 0x16b161294ff4dbdbull},
        {Domain::Quad, Partitioning::FractionalEven, OutputTopology::TriangleCW, {9, 9, 9, 9}, {9, 9}, 200, 0x3e26b627e8450537ull},
        {Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW, {3, 7, 11, 13}, {17, 19}, 608, 0x7a1473b1799a2d0dull},
        {Domain::Quad, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {3, 7, 11, 13}, {17, 19}, 608, 0x7a1473b1799a2d0dull},
        {Domain::Quad, Partitioning::FractionalEven, OutputTopology::TriangleCW, {3, 7, 11, 13}, {17, 19}, 682, 0x0a76ce19fb1c2f1cull},
        {Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCCW, {64, 33, 2, 9}, {47, 5}, 474, 0xf71a2c1860cf24e4ull},
        {Domain::Quad, Partitioning::FractionalOdd, OutputTopology::TriangleCCW, {64, 33, 2, 9}, {47, 5}, 474, 0x907508c5a8da1206ull},
        {Domain::Quad, Partitioning::FractionalEven, OutputTopology::TriangleCCW, {64, 33, 2, 9}, {47, 5}, 578, 0xd038ba59291dea4aull},
        {Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW, {1.0000076f, 1, 1, 1}, {1, 1}, 5, 0x44fea3191ed62bd3ull},
        {Domain::Quad, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {1.0000076f, 1, 1, 1}, {1, 1}, 2, 0xd4f207d2e084e393ull},
        {Domain::Quad, Partitioning::FractionalEven, OutputTopology::TriangleCW, {1.0000076f, 1, 1, 1}, {1, 1}, 8, 0xe0904040b098b163ull},
        {Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW, {1.2f, 1, 1, 1}, {1, 1}, 5, 0x44fea3191ed62bd3ull},
        {Domain::Quad, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {1.2f, 1, 1, 1}, {1, 1}, 12, 0xe96433c6f9737d3cull},
        {Domain::Quad, Partitioning::FractionalEven, OutputTopology::TriangleCW, {1.2f, 1, 1, 1}, {1, 1}, 8, 0xe0904040b098b163ull},
        {Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW, {2.3f, 2.3f, 2.3f, 2.3f}, {2.3f, 2.3f}, 18, 0xa6e8194d2c9d6bdbull},
        {Domain::Quad, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {2.3f, 2.3f, 2.3f, 2.3f}, {2.3f, 2.3f}, 18, 0x95493d79071ed45bull},
        {Domain::Quad, Partitioning::FractionalEven, OutputTopology::TriangleCW, {2.3f, 2.3f, 2.3f, 2.3f}, {2.3f, 2.3f}, 32, 0x7bf32b1c54b577c3ull},
        {Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW, {9.7f, 9.7f, 9.7f, 9.7f}, {9.7f, 9.7f}, 200, 0xac20f7c389612217ull},
        {Domain::Quad, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {9.7f, 9.7f, 9.7f, 9.7f}, {9.7f, 9.7f}, 242, 0x1db48151cd613b0full},
        {Domain::Quad, Partitioning::FractionalEven, OutputTopology::TriangleCW, {9.7f, 9.7f, 9.7f, 9.7f}, {9.7f, 9.7f}, 200, 0xb7be9b0e712653bfull},
        {Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW, {5.5f, 17.25f, 3.1f, 40.9f}, {12.6f, 7.3f}, 235, 0xdfcbb1851fca2e00ull},
        {Domain::Quad, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {5.5f, 17.25f, 3.1f, 40.9f}, {12.6f, 7.3f}, 262, 0x558351ac32e1cff6ull},
        {Domain::Quad, Partitioning::FractionalEven, OutputTopology::TriangleCW, {5.5f, 17.25f, 3.1f, 40.9f}, {12.6f, 7.3f}, 250, 0x0e2e947331e5ebd9ull},
        {Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCCW, {4.4f, 6.1f, 26.6f, 11.9f}, {3.2f, 21.5f}, 175, 0x3ac18a0145a0ab29ull},
        {Domain::Quad, Partitioning::FractionalOdd, OutputTopology::TriangleCCW, {4.4f, 6.1f, 26.6f, 11.9f}, {3.2f, 21.5f}, 226, 0x56055a03236d8aa3ull},
        {Domain::Quad, Partitioning::FractionalEven, OutputTopology::TriangleCCW, {4.4f, 6.1f, 26.6f, 11.9f}, {3.2f, 21.5f}, 178, 0x1a6a59177144ccbeull},
        {Domain::Quad, Partitioning::Integer, OutputTopology::Point, {13.3f, 2.2f, 7.7f, 30.1f}, {19.9f, 8.8f}, 208, 0xb51bae4f61f96b99ull},
        {Domain::Quad, Partitioning::FractionalOdd, OutputTopology::Point, {13.3f, 2.2f, 7.7f, 30.1f}, {19.9f, 8.8f}, 218, 0x72086431ac5eb293ull},
        {Domain::Quad, Partitioning::FractionalEven, OutputTopology::Point, {13.3f, 2.2f, 7.7f, 30.1f}, {19.9f, 8.8f}, 229, 0x4ca8936e7cf20b5cull},
        {Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW, {63, 63, 63, 63}, {63, 63}, 7938, 0xf7de0b59b28c0b7full},
        {Domain::Quad, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {63, 63, 63, 63}, {63, 63}, 7938, 0xf7de0b59b28c0b7full},
        {Domain::Quad, Partitioning::FractionalEven, OutputTopology::TriangleCW, {63, 63, 63, 63}, {63, 63}, 8192, 0x38f23b7fcd79636full},
        {Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW, {64, 64, 64, 64}, {64, 64}, 8192, 0x6407ba5912a0cd3bull},
        {Domain::Quad, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {64, 64, 64, 64}, {64, 64}, 7938, 0xf7de0b59b28c0b7full},
        {Domain::Quad, Partitioning::FractionalEven, OutputTopology::TriangleCW, {64, 64, 64, 64}, {64, 64}, 8192, 0x6407ba5912a0cd3bull},
        {Domain::Tri, Partitioning::Integer, OutputTopology::TriangleCW, {5, 5, 5}, {5}, 37, 0x5bd02aecd44910dfull},
        {Domain::Tri, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {5, 5, 5}, {5}, 37, 0x5bd02aecd44910dfull},
        {Domain::Tri, Partitioning::FractionalEven, OutputTopology::TriangleCW, {5, 5, 5}, {5}, 54, 0x4c2f9bc7590b9c23ull},
        {Domain::Tri, Partitioning::Integer, OutputTopology::TriangleCW, {9, 9, 9}, {9}, 121, 0xfaf79186bce28061ull},
        {Domain::Tri, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {9, 9, 9}, {9}, 121, 0xfaf79186bce28061ull},
        {Domain::Tri, Partitioning::FractionalEven, OutputTopology::TriangleCW, {9, 9, 9}, {9}, 150, 0x2fc48ff7c78c2e47ull},
        {Domain::Tri, Partitioning::Integer, OutputTopology::TriangleCCW, {4, 7, 12}, {6}, 59, 0x03095c427e8b451full},
        {Domain::Tri, Partitioning::FractionalOdd, OutputTopology::TriangleCCW, {4, 7, 12}, {6}, 77, 0x023b04d68131659aull},
        {Domain::Tri, Partitioning::FractionalEven, OutputTopology::TriangleCCW, {4, 7, 12}, {6}, 60, 0x90ea6b35183358cbull},
        {Domain::Tri, Partitioning::Integer, OutputTopology::TriangleCW, {9.7f, 9.7f, 9.7f}, {9.7f}, 150, 0xbace33922418a617ull},
        {Domain::Tri, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {9.7f, 9.7f, 9.7f}, {9.7f}, 181, 0x07f2b053ee34d108ull},
        {Domain::Tri, Partitioning::FractionalEven, OutputTopology::TriangleCW, {9.7f, 9.7f, 9.7f}, {9.7f}, 150, 0xb65b493ec39915f3ull},
        {Domain::Tri, Partitioning::Integer, OutputTopology::TriangleCW, {3.3f, 8.8f, 15.1f}, {6.6f}, 81, 0x3c6f14784381201dull},
        {Domain::Tri, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {3.3f, 8.8f, 15.1f}, {6.6f}, 83, 0x7a50aee922244950ull},
        {Domain::Tri, Partitioning::FractionalEven, OutputTopology::TriangleCW, {3.3f, 8.8f, 15.1f}, {6.6f}, 102, 0xfa9957ed0ba943abull},
        {Domain::Tri, Partitioning::Integer, OutputTopology::Point, {21.1f, 2.5f, 5.9f}, {12.2f}, 139, 0x5b7f2f2d185a027aull},
        {Domain::Tri, Partitioning::FractionalOdd, OutputTopology::Point, {21.1f, 2.5f, 5.9f}, {12.2f}, 141, 0xfa7bc2b2cc59bd4aull},
        {Domain::Tri, Partitioning::FractionalEven, OutputTopology::Point, {21.1f, 2.5f, 5.9f}, {12.2f}, 159, 0x4200e66e627d452aull},
        {Domain::Tri, Partitioning::Integer, OutputTopology::TriangleCW, {1.2f, 1, 1}, {1}, 4, 0x8352ef1fa2a31c87ull},
        {Domain::Tri, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {1.2f, 1, 1}, {1}, 9, 0xf1a22efbad6da4e3ull},
        {Domain::Tri, Partitioning::FractionalEven, OutputTopology::TriangleCW, {1.2f, 1, 1}, {1}, 6, 0x279e38c4d07aca3full},
        {Domain::Tri, Partitioning::Integer, OutputTopology::TriangleCW, {64, 64, 64}, {64}, 6144, 0x86911f11647f5c03ull},
        {Domain::Tri, Partitioning::FractionalOdd, OutputTopology::TriangleCW, {64, 64, 64}, {64}, 5953, 0x436e55e027b86d39ull},
        {Domain::Tri, Partitioning::FractionalEven, OutputTopology::TriangleCW, {64, 64, 64}, {64}, 6144, 0x86911f11647f5c03ull},
        {Domain::Isoline, Partitioning::Integer, OutputTopology::Line, {5, 9}, {}, 45, 0xaaf0b7d269c5b52aull},
        {Domain::Isoline, Partitioning::FractionalOdd, OutputTopology::Line, {5, 9}, {}, 45, 0xaaf0b7d269c5b52aull},
        {Domain::Isoline, Partitioning::FractionalEven, OutputTopology::Line, {5, 9}, {}, 50, 0x51cb8879bf11b9ceull},
        {Domain::Isoline, Partitioning::Integer, OutputTopology::Line, {7, 9.5f}, {}, 70, 0x4a98e8775f50310eull},
        {Domain::Isoline, Partitioning::FractionalOdd, OutputTopology::Line, {7, 9.5f}, {}, 77, 0x7173840da66989caull},
        {Domain::Isoline, Partitioning::FractionalEven, OutputTopology::Line, {7, 9.5f}, {}, 70, 0xadb7b59d041d8b4eull},
        {Domain::Isoline, Partitioning::Integer, OutputTopology::Point, {3.3f, 17.7f}, {}, 76, 0xcceab7d2770aea05ull},
        {Domain::Isoline, Partitioning::FractionalOdd, OutputTopology::Point, {3.3f, 17.7f}, {}, 80, 0xe7d6cc3f616d0743ull},
        {Domain::Isoline, Partitioning::FractionalEven, OutputTopology::Point, {3.3f, 17.7f}, {}, 76, 0x46e8923052a990fdull},
        {Domain::Isoline, Partitioning::Integer, OutputTopology::Line, {64, 64}, {}, 4096, 0x41cb96b9fd2c4ca3ull},
        {Domain::Isoline, Partitioning::FractionalOdd, OutputTopology::Line, {64, 64}, {}, 4032, 0xfa922762d0dd9163ull},
        {Domain::Isoline, Partitioning::FractionalEven, OutputTopology::Line, {64, 64}, {}, 4096, 0x41cb96b9fd2c4ca3ull},
    };
    TessellatorOutput out;
    for (const Row& row : rows) {
        INFO(to_string(row.domain) << " " << to_string(row.partitioning) << " "
                                   << to_string(row.topology) << " outer "
                                   << Catch::Detail::stringify(row.outer) << " inner "
                                   << Catch::Detail::stringify(row.inner));
        tessellate(row.domain, row.partitioning, row.topology, row.outer, row.inner, out);
        CHECK(out.indices.size() == row.primitives * indices_per_primitive(row.topology));
        CHECK(fingerprint(out, row.domain) == row.fingerprint);
    }
}

TEST_CASE("tessellator: zero, negative and NaN outer factors cull the patch", "[tessellator]") {
    const std::vector<float> bad = {0.0f, -0.0f, -1.0f, -kInf, kNaN, -kNaN};
    TessellatorOutput out;
    for (Domain domain : {Domain::Quad, Domain::Tri, Domain::Isoline}) {
        for (Partitioning p : all_partitionings) {
            for (std::size_t position = 0; position < outer_factor_count(domain); ++position) {
                for (float b : bad) {
                    std::vector<float> outer(outer_factor_count(domain), 5.0f);
                    std::vector<float> inner(inner_factor_count(domain), 5.0f);
                    outer[position] = b;
                    // Fill `out` first so that a culled call is seen to clear it.
                    tessellate(domain, p, default_topology(domain), std::vector<float>(outer.size(), 3.0f),
                               inner, out);
                    REQUIRE_FALSE(out.points.empty());
                    tessellate(domain, p, default_topology(domain), outer, inner, out);
                    INFO(to_string(domain) << " " << to_string(p) << " outer[" << position
                                           << "] = " << b);
                    CHECK(out.culled);
                    CHECK(out.points.empty());
                    CHECK(out.indices.empty());
                }
            }
        }
    }
    // A tiny positive factor is not culled: it clamps up to the minimum.
    tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW,
               std::vector<float>{1e-30f, 1, 1, 1}, std::vector<float>{1, 1}, out);
    CHECK_FALSE(out.culled);
    CHECK(out.points.size() == 4);
}

TEST_CASE("tessellator: infinite factors clamp to the maximum, NaN inside factors to the minimum",
          "[tessellator]") {
    for (Partitioning p : all_partitionings) {
        const float max = p == Partitioning::FractionalOdd ? 63.0f : 64.0f;
        const float min = p == Partitioning::FractionalEven ? 2.0f : 1.0f;
        INFO(to_string(p));
        for (Domain d : {Domain::Quad, Domain::Tri}) {
            const std::size_t no = outer_factor_count(d), ni = inner_factor_count(d);
            const auto with_inf = tessellate(d, p, OutputTopology::TriangleCW,
                                             std::vector<float>(no, kInf), std::vector<float>(ni, kInf));
            const auto with_max = tessellate(d, p, OutputTopology::TriangleCW,
                                             std::vector<float>(no, max), std::vector<float>(ni, max));
            CHECK(with_inf.points == with_max.points);
            CHECK(with_inf.indices == with_max.indices);
            const auto with_nan = tessellate(d, p, OutputTopology::TriangleCW,
                                             std::vector<float>(no, 7.0f), std::vector<float>(ni, kNaN));
            const auto with_neg = tessellate(d, p, OutputTopology::TriangleCW,
                                             std::vector<float>(no, 7.0f), std::vector<float>(ni, -5.0f));
            const auto with_min = tessellate(d, p, OutputTopology::TriangleCW,
                                             std::vector<float>(no, 7.0f), std::vector<float>(ni, min));
            CHECK(with_nan.points == with_min.points);
            CHECK(with_nan.indices == with_min.indices);
            CHECK(with_neg.points == with_min.points);
            CHECK(with_neg.indices == with_min.indices);
        }
        // Isoline density is clamped to [1, 64] whatever the partitioning.
        const auto iso_inf = tessellate(Domain::Isoline, p, OutputTopology::Line,
                                        std::vector<float>{kInf, kInf}, std::vector<float>{});
        const auto iso_max = tessellate(Domain::Isoline, p, OutputTopology::Line,
                                        std::vector<float>{64.0f, max}, std::vector<float>{});
        CHECK(iso_inf.points == iso_max.points);
        CHECK(iso_inf.indices == iso_max.indices);
    }
}

TEST_CASE("tessellator: special factors anywhere never crash or produce bad points",
          "[tessellator]") {
    const std::vector<float> specials = {kNaN, kInf, -kInf, 0.0f, -1.0f, 1e-38f, 0.5f, 1.0f,
                                         1.0000076f, 1.5f, 2.0f, 2.3f, 63.9f, 64.0f, 1e30f};
    TessellatorOutput out;
    std::size_t runs = 0;
    for (Domain domain : {Domain::Quad, Domain::Tri, Domain::Isoline}) {
        const std::size_t no = outer_factor_count(domain), ni = inner_factor_count(domain);
        for (Partitioning p : all_partitionings) {
            for (std::size_t a = 0; a < specials.size(); ++a) {
                for (std::size_t b = 0; b < specials.size(); ++b) {
                    std::vector<float> outer(no), inner(ni);
                    for (std::size_t k = 0; k < no; ++k) outer[k] = specials[(a + 3 * k) % specials.size()];
                    for (std::size_t k = 0; k < ni; ++k) inner[k] = specials[(b + 5 * k) % specials.size()];
                    for (OutputTopology t : {OutputTopology::Point, default_topology(domain)}) {
                        tessellate(domain, p, t, outer, inner, out);
                        const std::string problem = problem_in(out, domain, t);
                        if (!problem.empty()) {
                            FAIL(to_string(domain) << " " << to_string(p) << " outer "
                                                   << Catch::Detail::stringify(outer) << " inner "
                                                   << Catch::Detail::stringify(inner) << ": " << problem);
                        }
                        ++runs;
                    }
                }
            }
        }
    }
    CHECK(runs == 3 * 4 * 15 * 15 * 2);
}

TEST_CASE("tessellator: pow2 behaves exactly like integer", "[tessellator]") {
    for (float f : {1.0f, 2.0f, 3.0f, 4.5f, 7.0f, 8.0f, 13.2f, 64.0f}) {
        const std::vector<float> outer = {f, 2.0f, 5.0f, f + 1.0f}, inner = {f, 3.0f};
        const auto a = tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW, outer, inner);
        const auto b = tessellate(Domain::Quad, Partitioning::Pow2, OutputTopology::TriangleCW, outer, inner);
        CHECK(a.points == b.points);
        CHECK(a.indices == b.indices);
    }
}

TEST_CASE("tessellator: neighbouring quads get identical points on a shared edge",
          "[tessellator]") {
    // Patch A's u = 1 edge is patch B's u = 0 edge (B lies to A's right); A's v = 1 edge is
    // patch C's v = 0 edge. Only the shared edge factor is equal; everything else differs.
    const std::vector<float> shared = {1, 2, 3, 4, 5, 7, 8, 16, 1.2f, 2.3f, 5.7f, 13.2f, 40.4f, 63.5f};
    for (Partitioning p : all_partitionings) {
        for (float s : shared) {
            INFO(to_string(p) << " shared factor " << s);
            const auto a = tessellate(Domain::Quad, p, OutputTopology::TriangleCW,
                                      std::vector<float>{3.5f, 2, s, s}, std::vector<float>{4.2f, 2.7f});
            const auto b = tessellate(Domain::Quad, p, OutputTopology::TriangleCW,
                                      std::vector<float>{s, 9, 1.5f, 2.2f}, std::vector<float>{7, 3.3f});
            const auto c = tessellate(Domain::Quad, p, OutputTopology::TriangleCW,
                                      std::vector<float>{6, s, 11, 1}, std::vector<float>{2, 9.5f});
            const auto a_right = sorted_coordinate_on(a, 0, 1.0f);  // v along A's u = 1
            const auto b_left = sorted_coordinate_on(b, 0, 0.0f);   // v along B's u = 0
            CHECK(a_right == b_left);
            const auto a_top = sorted_coordinate_on(a, 1, 1.0f);     // u along A's v = 1
            const auto c_bottom = sorted_coordinate_on(c, 1, 0.0f);  // u along C's v = 0
            CHECK(a_top == c_bottom);
            // A tri edge with the same factor gets the same points too (the tri's u = 0 edge).
            const auto t = tessellate(Domain::Tri, p, OutputTopology::TriangleCW,
                                      std::vector<float>{s, 4.4f, 9}, std::vector<float>{3});
            CHECK(sorted_coordinate_on(t, 0, 0.0f) == b_left);
            if (p == Partitioning::Integer || p == Partitioning::Pow2) {
                CHECK(b_left.size() == static_cast<std::size_t>(std::ceil(s)) + 1);
            }
            CHECK(b_left.size() >= 2);
            // Symmetric splitting: the edge's points are mirror images about its midpoint.
            for (std::size_t i = 0; i < b_left.size(); ++i) {
                CHECK(b_left[i] + b_left[b_left.size() - 1 - i] == 65536);
            }
        }
    }
}

TEST_CASE("tessellator: triangle_cw is clockwise with v down, triangle_ccw its reverse",
          "[tessellator]") {
    const std::vector<std::vector<float>> quad_sets = {
        {1, 1, 1, 1, 1, 1}, {1, 1, 1, 1, 2, 2}, {3, 1, 2, 4, 3, 2}, {4, 4, 4, 4, 1, 1},
        {2.3f, 5.5f, 1, 7.25f, 3.7f, 4.1f}, {64, 1, 64, 1, 1, 64}, {17.5f, 3, 29, 8, 11.1f, 5.9f}};
    const std::vector<std::vector<float>> tri_sets = {
        {1, 1, 1, 1}, {3, 1, 2, 3}, {4, 4, 4, 1}, {2.3f, 5.5f, 1, 3.7f}, {64, 1, 33, 12.5f}};
    std::size_t triangles = 0, positive = 0;
    const auto check_set = [&](Domain d, Partitioning p, const std::vector<float>& set) {
        const std::size_t no = outer_factor_count(d);
        const std::vector<float> outer(set.begin(), set.begin() + static_cast<std::ptrdiff_t>(no));
        const std::vector<float> inner(set.begin() + static_cast<std::ptrdiff_t>(no), set.end());
        const auto cw = tessellate(d, p, OutputTopology::TriangleCW, outer, inner);
        const auto ccw = tessellate(d, p, OutputTopology::TriangleCCW, outer, inner);
        INFO(to_string(d) << " " << to_string(p) << " " << Catch::Detail::stringify(set));
        REQUIRE(cw.points == ccw.points);
        REQUIRE(cw.indices.size() == ccw.indices.size());
        for (std::size_t i = 0; i < cw.indices.size(); i += 3) {
            const auto& a = cw.points[cw.indices[i]];
            const auto& b = cw.points[cw.indices[i + 1]];
            const auto& c = cw.points[cw.indices[i + 2]];
            // Clockwise in D3D's domain (u right, v down). Fractional_odd forces an inside
            // factor of 1 up to 1 + 2^-16 (the "picture frame"), which puts a ring of points a
            // hair inside the edges: the reference then makes triangles that are collinear in
            // 16.16, and so do we; every other triangle has a positive area.
            const std::int64_t z = cross(a, b, c);
            CHECK(z >= 0);
            if (p != Partitioning::FractionalOdd) CHECK(z > 0);
            if (z > 0) ++positive;
            CHECK(ccw.indices[i] == cw.indices[i]);
            CHECK(ccw.indices[i + 1] == cw.indices[i + 2]);
            CHECK(ccw.indices[i + 2] == cw.indices[i + 1]);
            ++triangles;
        }
    };
    for (Partitioning p : all_partitionings) {
        for (const auto& set : quad_sets) check_set(Domain::Quad, p, set);
        for (const auto& set : tri_sets) check_set(Domain::Tri, p, set);
    }
    CHECK(triangles > 1000);
    CHECK(positive > triangles * 9 / 10);
}

TEST_CASE("tessellator: the triangles tile the domain exactly", "[tessellator]") {
    // Twice the signed area of all triangles, in 2^-32 units, sums to the domain's: 2 for the
    // unit quad, 1 for the tri (computed exactly in integers, so no gap or overlap hides).
    for (Partitioning p : all_partitionings) {
        for (float f : {1.0f, 1.5f, 2.3f, 3.0f, 6.6f, 17.0f, 31.9f, 64.0f}) {
            INFO(to_string(p) << " " << f);
            const auto q = tessellate(Domain::Quad, p, OutputTopology::TriangleCW,
                                      std::vector<float>{f, 2 * f, 3.5f, f + 2}, std::vector<float>{f, 4.5f});
            std::int64_t area = 0;
            for (std::size_t i = 0; i < q.indices.size(); i += 3) {
                area += cross(q.points[q.indices[i]], q.points[q.indices[i + 1]], q.points[q.indices[i + 2]]);
            }
            CHECK(area == 2 * 65536LL * 65536LL);  // the unit square: twice its area 1
            const auto t = tessellate(Domain::Tri, p, OutputTopology::TriangleCW,
                                      std::vector<float>{f, 2.5f, f + 1}, std::vector<float>{f});
            area = 0;
            for (std::size_t i = 0; i < t.indices.size(); i += 3) {
                area += cross(t.points[t.indices[i]], t.points[t.indices[i + 1]], t.points[t.indices[i + 2]]);
            }
            CHECK(area == 65536LL * 65536LL);  // the (u, v) triangle has area 1/2
        }
    }
}

TEST_CASE("tessellator: fractional points are symmetric", "[tessellator]") {
    for (Partitioning p : {Partitioning::FractionalOdd, Partitioning::FractionalEven}) {
        for (float f : {1.3f, 2.3f, 3.7f, 5.5f, 7.9f, 12.25f, 33.3f, 63.9f}) {
            INFO(to_string(p) << " " << f);
            const auto q = tessellate(Domain::Quad, p, OutputTopology::Point,
                                      std::vector<float>{f, f, f, f}, std::vector<float>{f, f});
            const std::set<Key> points = point_set(q);
            REQUIRE(points.size() == q.points.size());  // no duplicates
            std::set<Key> mirrored_u, mirrored_v, transposed;
            for (const auto& [u, v] : points) {
                mirrored_u.insert({65536 - u, v});
                mirrored_v.insert({u, 65536 - v});
                transposed.insert({v, u});
            }
            CHECK(mirrored_u == points);
            CHECK(mirrored_v == points);
            CHECK(transposed == points);
            // Along an edge with a fractional factor the segments are not all equal: the two
            // shortest ones sit symmetrically about the middle.
            const auto edge = sorted_coordinate_on(q, 0, 0.0f);
            for (std::size_t i = 0; i < edge.size(); ++i) {
                CHECK(edge[i] + edge[edge.size() - 1 - i] == 65536);
            }
        }
    }
}

TEST_CASE("tessellator: counts grow monotonically with the factor", "[tessellator]") {
    TessellatorOutput out;
    for (Partitioning p : all_partitionings) {
        for (Domain d : {Domain::Quad, Domain::Tri, Domain::Isoline}) {
            std::size_t last_points = 0, last_indices = 0;
            std::size_t distinct = 0;
            for (int step = 1; step <= 66 * 4; ++step) {
                const float f = static_cast<float>(step) / 4.0f;
                tessellate(d, p, default_topology(d), std::vector<float>(outer_factor_count(d), f),
                           std::vector<float>(inner_factor_count(d), f), out);
                INFO(to_string(d) << " " << to_string(p) << " factor " << f);
                CHECK(out.points.size() >= last_points);
                CHECK(out.indices.size() >= last_indices);
                if (out.points.size() != last_points) ++distinct;
                last_points = out.points.size();
                last_indices = out.indices.size();
            }
            // Integer and pow2 change at each integer up to 64; fractional modes at each odd
            // (up to 63) or even (up to 64) integer: 32 distinct counts. The isoline's density
            // is integer-partitioned whatever the partitioning, so it changes at each integer.
            const bool per_integer = d == Domain::Isoline || p == Partitioning::Integer ||
                                     p == Partitioning::Pow2;
            const std::size_t expected = per_integer ? 64 : 32;
            CHECK(distinct == expected);
        }
    }
}

TEST_CASE("tessellator: reusing the output allocates nothing in a steady state", "[tessellator]") {
    TessellatorOutput out;
    const std::vector<float> outer = {16, 16, 16, 16}, inner = {16, 16};
    tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW, outer, inner, out);
    const auto* points = out.points.data();
    const auto* indices = out.indices.data();
    const std::size_t point_capacity = out.points.capacity(), index_capacity = out.indices.capacity();
    for (int i = 0; i < 3; ++i) {
        tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW,
                   std::vector<float>{2, 3, 4, 5}, std::vector<float>{6, 7}, out);
        tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW, outer, inner, out);
    }
    CHECK(out.points.data() == points);
    CHECK(out.indices.data() == indices);
    CHECK(out.points.capacity() == point_capacity);
    CHECK(out.indices.capacity() == index_capacity);
    CHECK(out.points.size() == 17 * 17);
}

namespace {

// The same points (bit for bit), indices and culled flag.
bool same_output(const TessellatorOutput& a, const TessellatorOutput& b) {
    return a.culled == b.culled && a.indices == b.indices && a.points.size() == b.points.size() &&
           (a.points.empty() || std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(glm::vec3)) == 0);
}

struct FactorSet {
    Domain domain;
    Partitioning partitioning;
    OutputTopology topology;
    std::vector<float> outer, inner;
};

// Factors of every domain, partitioning and topology: random in [0.5, 70] (past both ends of
// every range), a few whole numbers, and 0 and NaN, which cull.
std::vector<FactorSet> factor_sets(int count, std::uint32_t seed) {
    std::uint32_t state = seed;
    const auto next = [&state] {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        return state;
    };
    const auto factor = [&]() -> float {
        const std::uint32_t r = next() % 64;
        if (r == 0) return 0.0f;
        if (r == 1) return kNaN;
        if (r < 20) return float(1 + next() % 20);
        return 0.5f + 69.5f * float(next() >> 8) / 16777216.0f;
    };
    std::vector<FactorSet> sets;
    for (int i = 0; i < count; ++i) {
        const Domain domain = std::array{Domain::Quad, Domain::Tri, Domain::Isoline}[next() % 3];
        const Partitioning partitioning = all_partitionings[next() % 4];
        OutputTopology topology = next() % 4 == 0 ? OutputTopology::Point : default_topology(domain);
        if (topology == OutputTopology::TriangleCW && next() % 2) topology = OutputTopology::TriangleCCW;
        FactorSet set{domain, partitioning, topology, {}, {}};
        for (std::size_t k = 0; k < outer_factor_count(domain); ++k) set.outer.push_back(factor());
        for (std::size_t k = 0; k < inner_factor_count(domain); ++k) set.inner.push_back(factor());
        sets.push_back(set);
    }
    return sets;
}

}  // namespace

TEST_CASE("tessellator: the tessellation cache gives tessellate()'s output, bit for bit", "[tessellator]") {
    // Each set twice (stored, then found), through a cache with room for all and through one
    // that fills after 8 patterns (the rest made in the scratch output).
    const std::vector<FactorSet> sets = factor_sets(600, 2024u);
    TessellationCache roomy(1024), small(8);
    TessellatorOutput scratch;
    int compared = 0;
    for (int round = 0; round < 2; ++round) {
        for (const FactorSet& f : sets) {
            const TessellatorOutput expected = tessellate(f.domain, f.partitioning, f.topology, f.outer, f.inner);
            for (TessellationCache* cache : {&roomy, &small}) {
                const TessellatorOutput& got =
                    cache->tessellate(f.domain, f.partitioning, f.topology, f.outer, f.inner, scratch);
                INFO("domain " << to_string(f.domain) << ", " << to_string(f.partitioning) << ", "
                               << to_string(f.topology) << ", round " << round);
                REQUIRE(same_output(got, expected));
                ++compared;
            }
        }
    }
    CHECK(compared == 2400);
    CHECK(small.size() == 8);
    // Fewer patterns than sets: culled sets share one, integer factors round up to whole ones.
    CHECK(roomy.size() < sets.size());
    CHECK(roomy.size() > 100);
    roomy.clear();
    CHECK(roomy.size() == 0);
    const FactorSet& f = sets.front();
    CHECK(same_output(roomy.tessellate(f.domain, f.partitioning, f.topology, f.outer, f.inner, scratch),
                      tessellate(f.domain, f.partitioning, f.topology, f.outer, f.inner)));
    CHECK(roomy.size() == 1);
}

TEST_CASE("tessellator: the cache keys a pattern by its rounded factors", "[tessellator]") {
    TessellationCache cache;
    TessellatorOutput scratch;
    const auto quad = [&](Partitioning p, std::vector<float> outer, std::vector<float> inner) -> const TessellatorOutput& {
        return cache.tessellate(Domain::Quad, p, OutputTopology::TriangleCW, outer, inner, scratch);
    };
    // Integer partitioning rounds 2.3 and 2.9 up to 3, and clamps 70 to 64: one pattern each.
    const TessellatorOutput& three = quad(Partitioning::Integer, {2.3f, 3, 3, 3}, {3, 3});
    CHECK(&quad(Partitioning::Integer, {2.9f, 3, 3, 3}, {2.01f, 3}) == &three);
    CHECK(same_output(three, tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW,
                                        std::vector<float>{3, 3, 3, 3}, std::vector<float>{3, 3})));
    CHECK(&quad(Partitioning::Integer, {64, 64, 64, 64}, {64, 64}) ==
          &quad(Partitioning::Integer, {70, 1e30f, kInf, 64}, {65, 64}));
    CHECK(cache.size() == 2);
    // Fractional partitioning keeps the fraction, the topology and the domain are part of the key.
    CHECK(&quad(Partitioning::FractionalEven, {2.3f, 3, 3, 3}, {3, 3}) !=
          &quad(Partitioning::FractionalEven, {2.9f, 3, 3, 3}, {3, 3}));
    CHECK(&cache.tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCCW,
                            std::vector<float>{3, 3, 3, 3}, std::vector<float>{3, 3}, scratch) != &three);
    CHECK(cache.size() == 5);
    // Culled patches share one empty pattern, whatever their other factors.
    const TessellatorOutput& culled = quad(Partitioning::Integer, {0, 3, 3, 3}, {3, 3});
    CHECK(culled.culled);
    CHECK(culled.points.empty());
    CHECK(&quad(Partitioning::Integer, {5, kNaN, 7, 3}, {9, 3}) == &culled);
    // A wrong factor count throws as tessellate() does, before any work.
    CHECK_THROWS_AS(cache.tessellate(Domain::Quad, Partitioning::Integer, OutputTopology::TriangleCW,
                                     std::vector<float>{3, 3, 3}, std::vector<float>{3, 3}, scratch),
                    std::invalid_argument);
    CHECK(cache.size() == 6);
}

TEST_CASE("tessellator: two threads share one tessellation cache", "[tessellator][threads]") {
    // Both store and find the same patterns at once (ThreadSanitizer runs this case too).
    const std::vector<FactorSet> sets = factor_sets(300, 77u);
    std::vector<TessellatorOutput> expected;
    for (const FactorSet& f : sets) expected.push_back(tessellate(f.domain, f.partitioning, f.topology, f.outer, f.inner));
    TessellationCache cache(64);
    std::atomic<int> mismatches{0};
    const auto work = [&](bool backwards) {
        TessellatorOutput scratch;
        for (int round = 0; round < 3; ++round) {
            for (std::size_t n = 0; n < sets.size(); ++n) {
                const std::size_t i = backwards ? sets.size() - 1 - n : n;
                const FactorSet& f = sets[i];
                if (!same_output(cache.tessellate(f.domain, f.partitioning, f.topology, f.outer, f.inner, scratch),
                                 expected[i])) {
                    ++mismatches;
                }
            }
        }
    };
    std::thread other(work, true);
    work(false);
    other.join();
    CHECK(mismatches == 0);
    CHECK(cache.size() == 64);
}

#ifdef TESSERA_BINARY
namespace {
std::pair<int, std::string> run_tessera(const std::string& arguments) {
    const std::string command = std::string("\"") + TESSERA_BINARY + "\" " + arguments + " 2>&1";
    std::FILE* pipe = popen(command.c_str(), "r");
    REQUIRE(pipe != nullptr);
    std::string output;
    char buffer[4096];
    std::size_t n = 0;
    while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
    const int status = pclose(pipe);
    return {status, output};
}
}  // namespace

TEST_CASE("tessellator: the tessellate command prints the patch", "[tessellator]") {
    const std::string help = run_tessera("--help").second;
    if (help.find("tessellate") == std::string::npos) {
        WARN("`tessera tessellate` is not wired into apps/main.cpp yet; command not tested");
        return;
    }
    {
        const auto [status, output] = run_tessera(
            "tessellate --domain quad --partitioning integer --outer 1,1,1,1 --inner 2,2");
        CHECK(status == 0);
        CHECK(output ==
              "{\"domain\":\"quad\",\"partitioning\":\"integer\",\"topology\":\"triangle_cw\","
              "\"outer\":[1.0,1.0,1.0,1.0],\"inner\":[2.0,2.0],\"culled\":false,\"triangles\":"
              "[[[0.5,0.5],[0.0,1.0],[0.0,0.0]],[[0.5,0.5],[0.0,0.0],[1.0,0.0]],"
              "[[0.5,0.5],[1.0,0.0],[1.0,1.0]],[[0.5,0.5],[1.0,1.0],[0.0,1.0]]]}\n");
    }
    {
        const auto [status, output] = run_tessera(
            "tessellate --domain tri --partitioning integer --outer 1,1,1 --inner 1 "
            "--topology triangle_ccw --format text");
        CHECK(status == 0);
        CHECK(output == "(0, 1, 0) (1, 0, 0) (0, 0, 1)\n");
    }
    {
        const auto [status, output] = run_tessera("tessellate --domain isoline --outer 1,2 --topology point");
        CHECK(status == 0);
        CHECK(output.find("\"points\":[[0.0,0.0],[0.5,0.0],[1.0,0.0]]") != std::string::npos);
    }
    {
        const auto [status, output] = run_tessera("tessellate --outer 1,0,1,1 --inner 2,2");
        CHECK(status == 0);
        CHECK(output.find("\"culled\":true,\"triangles\":[]") != std::string::npos);
    }
    for (const char* bad : {"tessellate --outer 1,1,1 --inner 2,2",
                            "tessellate --outer 1,x,1,1 --inner 2,2",
                            "tessellate --outer 1,1,1,1 --inner 2,2 --partitioning odd",
                            "tessellate --outer 1,1,1,1 --inner 2,2 --topology line",
                            "tessellate --domain hex --outer 1,1,1,1 --inner 2,2"}) {
        INFO(bad);
        const auto [status, output] = run_tessera(bad);
        CHECK(status != 0);
        CHECK_FALSE(output.empty());
    }
    const std::string output = run_tessera("tessellate --outer 1,1,1 --inner 2,2").second;
    CHECK(output.find("the quad domain takes 4 factors, got 3") != std::string::npos);
}
#endif
