// raster::TileBins: the tiles of a target and, per tile, the primitives whose bounds touch it,
// in submission order.
#include <catch2/catch.hpp>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "raster/thread_pool.hpp"
#include "raster/tile_bins.hpp"

using namespace tessera;

namespace {

/// A buffer of screen-space triangles (no attributes) set up for a width x height target.
raster::SetupBuffer triangles(int width, int height, const std::vector<std::array<raster::ScreenVertex, 3>>& list) {
    raster::SetupBuffer buffer;
    raster::RasterizerState state;
    state.cull = raster::CullMode::None;
    buffer.reset(0, raster::Rect{0, 0, width, height}, state);
    const float* const none[3] = {nullptr, nullptr, nullptr};
    std::uint32_t id = 0;
    for (const auto& t : list) {
        const raster::ScreenVertex v[3] = {t[0], t[1], t[2]};
        buffer.add_triangle(v, none, id++);
    }
    return buffer;
}

bool overlaps(const raster::Rect& a, const raster::Rect& b) { return !raster::intersect(a, b).empty(); }

}  // namespace

TEST_CASE("TileBins: tiles in rows, the last row and column clipped to the target", "[tile-bins]") {
    const raster::SetupBuffer empty = triangles(150, 70, {});
    raster::TileBins bins;
    bins.bin(empty, 150, 70, 64);
    REQUIRE(bins.tile_count() == 3 * 2);
    const raster::Rect first = bins.tile_rect(0), right = bins.tile_rect(2), corner = bins.tile_rect(5);
    CHECK((first.left == 0 && first.top == 0 && first.right == 64 && first.bottom == 64));
    CHECK((right.left == 128 && right.top == 0 && right.right == 150 && right.bottom == 64));
    CHECK((corner.left == 128 && corner.top == 64 && corner.right == 150 && corner.bottom == 70));
    for (int t = 0; t < bins.tile_count(); ++t) CHECK(bins.tile(t).empty());
}

TEST_CASE("TileBins: each primitive is in exactly the tiles its bounds touch, in submission order", "[tile-bins]") {
    const int w = 200, h = 130;
    // A small triangle inside tile 0, one across the border of tiles 0 and 1, one covering most
    // of the target, and one inside the last tile.
    const raster::SetupBuffer buffer =
        triangles(w, h, {{{{10, 10, 0.5f, 1}, {20, 10, 0.5f, 1}, {10, 20, 0.5f, 1}}},
                         {{{60, 30, 0.5f, 1}, {70, 30, 0.5f, 1}, {60, 40, 0.5f, 1}}},
                         {{{1, 1, 0.5f, 1}, {199, 5, 0.5f, 1}, {100, 129, 0.5f, 1}}},
                         {{{195, 125, 0.5f, 1}, {199, 125, 0.5f, 1}, {195, 129, 0.5f, 1}}}});
    REQUIRE(buffer.primitives().size() == 4);
    for (const int tile_size : {64, 16, 2, 40, 6}) {  // powers of two (binned by shifts) and not
        INFO("tile size " << tile_size);
        raster::TileBins bins;
        bins.bin(buffer, w, h, tile_size);
        std::vector<int> appearances(buffer.primitives().size(), 0);
        for (int t = 0; t < bins.tile_count(); ++t) {
            const auto list = bins.tile(t);
            for (std::size_t k = 0; k < list.size(); ++k) {
                const std::size_t index = std::size_t(list[k].setup - buffer.primitives().data());
                REQUIRE(index < buffer.primitives().size());
                if (k > 0) CHECK(list[k - 1].setup < list[k].setup);
                CHECK(list[k].planes == buffer.planes(*list[k].setup));
                CHECK(overlaps(list[k].setup->bounds, bins.tile_rect(t)));
                ++appearances[index];
            }
        }
        // And no tile that a primitive's bounds touch lacks it.
        for (std::size_t p = 0; p < buffer.primitives().size(); ++p) {
            int touched = 0;
            for (int t = 0; t < bins.tile_count(); ++t) touched += overlaps(buffer.primitives()[p].bounds, bins.tile_rect(t));
            CHECK(appearances[p] == touched);
            CHECK(touched >= 1);
        }
    }
    raster::TileBins bins;
    bins.bin(buffer, w, h, 64);
    CHECK(bins.tile(0).size() == 3);  // triangles 0, 1 and 2
    CHECK(bins.tile(bins.tile_count() - 1).size() == 2);  // triangles 2 and 3
}

TEST_CASE("TileBins: a smaller target after a larger one keeps no stale primitives", "[tile-bins]") {
    raster::TileBins bins;
    const raster::SetupBuffer big =
        triangles(300, 300, {{{{250, 250, 0.5f, 1}, {290, 250, 0.5f, 1}, {250, 290, 0.5f, 1}}}});
    bins.bin(big, 300, 300, 64);
    const raster::SetupBuffer small = triangles(100, 100, {});
    bins.bin(small, 100, 100, 64);
    REQUIRE(bins.tile_count() == 4);
    for (int t = 0; t < bins.tile_count(); ++t) CHECK(bins.tile(t).empty());
}

TEST_CASE("TileBins: a tile size that is odd or below 2 is refused", "[tile-bins]") {
    const raster::SetupBuffer empty = triangles(8, 8, {});
    raster::TileBins bins;
    CHECK_THROWS_AS(bins.bin(empty, 8, 8, 0), std::invalid_argument);
    CHECK_THROWS_AS(bins.bin(empty, 8, 8, 1), std::invalid_argument);
    CHECK_THROWS_AS(bins.bin(empty, 8, 8, 33), std::invalid_argument);
    CHECK_NOTHROW(bins.bin(empty, 8, 8, 2));
}

TEST_CASE("TileBins: several parts in their order, the same bins on one thread and on a pool", "[tile-bins]") {
    const int w = 300, h = 200;
    // Three parts of random triangles, as the front end's chunks: each tile lists part 0's
    // primitives that touch it, then part 1's, then part 2's, each part's in its order.
    std::vector<raster::SetupBuffer> parts;
    std::uint32_t state = 12345;
    const auto next = [&] {
        state = state * 1664525u + 1013904223u;
        return float(state >> 8) / float(1u << 24);
    };
    for (int p = 0; p < 3; ++p) {
        std::vector<std::array<raster::ScreenVertex, 3>> list;
        for (int i = 0; i < 60; ++i) {
            const float x = next() * w, y = next() * h, size = 4.0f + next() * 120.0f;
            list.push_back({{{x, y, 0.5f, 1}, {x + size, y + next() * 8.0f, 0.5f, 1}, {x + next() * 8.0f, y + size, 0.5f, 1}}});
        }
        parts.push_back(triangles(w, h, list));
    }
    const raster::SetupBuffer* const pointers[3] = {&parts[0], &parts[1], &parts[2]};
    raster::TileBins serial, pooled;
    serial.bin(pointers, w, h, 32);
    for (const int threads : {2, 3, 16}) {
        INFO(threads << " threads");
        raster::ThreadPool pool(threads);
        pooled.bin(pointers, w, h, 32, &pool);
        REQUIRE(pooled.tile_count() == serial.tile_count());
        std::size_t entries = 0;
        for (int t = 0; t < serial.tile_count(); ++t) {
            const auto a = serial.tile(t), b = pooled.tile(t);
            REQUIRE(a.size() == b.size());
            for (std::size_t k = 0; k < a.size(); ++k) CHECK((a[k].setup == b[k].setup && a[k].planes == b[k].planes));
            entries += a.size();
            // The order: by part, then by place in the part; and exactly the primitives touching t.
            std::size_t expected = 0;
            for (int p = 0; p < 3; ++p) {
                for (const raster::PrimitiveSetup& prim : parts[std::size_t(p)].primitives()) {
                    if (!overlaps(prim.bounds, serial.tile_rect(t))) continue;
                    REQUIRE(expected < a.size());
                    CHECK(a[expected].setup == &prim);
                    CHECK(a[expected].planes == parts[std::size_t(p)].planes(prim));
                    ++expected;
                }
            }
            CHECK(expected == a.size());
        }
        CHECK(entries > 180);  // most triangles touch more than one tile
    }
}
