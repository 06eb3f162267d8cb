// Pixel capture in the back end (pipeline/capture.hpp): a small scene of overlapping triangles
// with known depths, whose history at one pixel is known exactly.
#include <cstddef>
#include <optional>
#include <string>
#include <span>
#include <vector>

#include <catch2/catch.hpp>
#include <glm/vec4.hpp>

#include "pipeline/capture.hpp"
#include "pipeline/members.hpp"
#include "pipeline/pipeline.hpp"
#include "raster/surface.hpp"
#include "raster_harness.hpp"

using namespace tessera;

namespace {

struct Opaque {
    static constexpr const char* name = "Opaque";
    struct PixelIn {
        glm::vec4 position;
        glm::vec4 colour;
    };
    TESSERA_MEMBERS(PixelIn, position, colour)
    PixelIn vertex(const PixelIn& v) const { return v; }
    glm::vec4 pixel(const PixelIn& in) const { return in.colour; }
};

/// Discards where the colour's alpha is below one half (HLSL's clip).
struct Clipping {
    static constexpr const char* name = "Clipping";
    using PixelIn = Opaque::PixelIn;
    PixelIn vertex(const PixelIn& v) const { return v; }
    std::optional<glm::vec4> pixel(const PixelIn& in) const {
        if (in.colour.w < 0.5f) return std::nullopt;
        return in.colour;
    }
};

/// A triangle in render-target pixels at depth z, one colour.
std::vector<Opaque::PixelIn> triangle(glm::vec2 a, glm::vec2 b, glm::vec2 c, float z, glm::vec4 colour) {
    return {{{a, z, 1.0f}, colour}, {{b, z, 1.0f}, colour}, {{c, z, 1.0f}, colour}};
}

}  // namespace

TEST_CASE("member names come from TESSERA_MEMBERS, in order, with their sizes", "[capture]") {
    const auto members = pipeline::member_names<Opaque::PixelIn>();
    REQUIRE(members.size() == 2);
    CHECK(std::string(members[0].name) == "position");
    CHECK(members[0].offset == 0);
    CHECK(members[0].floats == 4);
    CHECK(std::string(members[1].name) == "colour");
    CHECK(members[1].offset == 16);
    CHECK(members[1].floats == 4);
    // A struct without the declaration: one unnamed run of floats.
    struct Plain {
        glm::vec4 position;
        float value;
    };
    CHECK(pipeline::member_names<Plain>().empty());
    const auto values = pipeline::named_values(Plain{{1, 2, 3, 4}, 5});
    REQUIRE(values.size() == 1);
    CHECK(values[0].name == "input");
    CHECK(values[0].values == std::vector<float>{1, 2, 3, 4, 5});
}

TEST_CASE("pixel history of two overlapping triangles: depth passing and failing, blending, a discard and a "
          "helper lane", "[capture]") {
    test::DrawTargets t(8, 8, raster::Format::R32G32B32A32_FLOAT);
    const raster::Surface &colour = t.colour, &depth = t.depth;
    const pipeline::RenderTargets& targets = t.targets;
    pipeline::PipelineState& state = t.state;
    state.rasterizer.cull = raster::CullMode::None;
    pipeline::PipelineState additive = state;
    additive.blend = raster::BlendState::additive();

    pipeline::Renderer renderer({1, 8, 0});
    pipeline::PixelCapture capture;
    capture.x = 3;
    capture.y = 2;
    renderer.set_capture(&capture);
    const auto draw = [&](const auto& shader, const std::vector<Opaque::PixelIn>& v, const pipeline::PipelineState& s) {
        renderer.draw_screen_space(shader, std::span<const Opaque::PixelIn>(v), 3, s, targets);
    };
    const glm::vec2 a(0, 0), b(16, 0), c(0, 16);  // covers the whole target
    draw(Opaque{}, triangle(a, b, c, 0.5f, {1, 0, 0, 1}), state);         // 1: passes, replaces
    draw(Opaque{}, triangle(a, b, c, 0.25f, {0, 1, 0, 1}), additive);     // 2: passes, blends
    draw(Opaque{}, triangle(a, b, c, 0.75f, {0, 0, 1, 1}), state);        // 3: fails early depth
    draw(Clipping{}, triangle(a, b, c, 0.125f, {1, 1, 1, 0}), state);     // 4: discarded
    draw(Opaque{}, triangle({2, 2}, {3.2f, 2}, {2, 3.2f}, 0.0625f, {1, 1, 1, 1}), state);  // 5: a neighbour only
    renderer.set_capture(nullptr);
    draw(Opaque{}, triangle(a, b, c, 0.0f, {1, 1, 1, 1}), state);  // not captured

    REQUIRE(capture.draws.size() == 5);
    CHECK(capture.draws[0].shader == "Opaque");
    CHECK(capture.draws[3].shader == "Clipping");
    for (const auto& d : capture.draws) REQUIRE(d.fragments.size() == 1);

    const pipeline::FragmentRecord& f1 = capture.draws[0].fragments[0];
    CHECK(f1.covered);
    CHECK(f1.depth_tested);
    CHECK(f1.depth == 0.5f);
    CHECK(f1.depth_before == 1.0f);
    CHECK(f1.depth_passed);
    CHECK(f1.shaded);
    CHECK_FALSE(f1.discarded);
    REQUIRE(f1.input.size() == 2);
    CHECK(f1.input[0].name == "position");
    CHECK(f1.input[0].values == std::vector<float>{3.5f, 2.5f, 0.5f, 1.0f});
    CHECK(f1.input[1].name == "colour");
    CHECK(f1.input[1].values == std::vector<float>{1, 0, 0, 1});
    REQUIRE(f1.output.size() == 1);
    CHECK(f1.output[0].name == "SV_Target0");
    CHECK(f1.output[0].values == std::vector<float>{1, 0, 0, 1});
    REQUIRE(f1.blends.size() == 1);
    CHECK_FALSE(f1.blends[0].enabled);
    CHECK(f1.blends[0].destination == glm::vec4(0.0f));
    CHECK(f1.blends[0].result == glm::vec4(1, 0, 0, 1));
    CHECK(f1.wrote());

    const pipeline::FragmentRecord& f2 = capture.draws[1].fragments[0];
    CHECK(f2.depth == 0.25f);
    CHECK(f2.depth_before == 0.5f);
    CHECK(f2.depth_passed);
    REQUIRE(f2.blends.size() == 1);
    CHECK(f2.blends[0].enabled);
    CHECK(f2.blends[0].source == glm::vec4(0, 1, 0, 1));
    CHECK(f2.blends[0].destination == glm::vec4(1, 0, 0, 1));
    CHECK(f2.blends[0].result == glm::vec4(1, 1, 0, 2));

    const pipeline::FragmentRecord& f3 = capture.draws[2].fragments[0];
    CHECK(f3.covered);
    CHECK(f3.depth_tested);
    CHECK(f3.depth == 0.75f);
    CHECK(f3.depth_before == 0.25f);
    CHECK_FALSE(f3.depth_passed);
    CHECK_FALSE(f3.shaded);  // early depth: the pixel stage never ran
    CHECK(f3.blends.empty());
    CHECK_FALSE(f3.wrote());

    const pipeline::FragmentRecord& f4 = capture.draws[3].fragments[0];
    CHECK(f4.covered);
    CHECK(f4.shaded);
    CHECK(f4.discarded);
    CHECK_FALSE(f4.depth_tested);  // a stage that may discard tests depth after it: never reached
    CHECK(f4.output.empty());
    CHECK(f4.blends.empty());
    CHECK_FALSE(f4.wrote());

    const pipeline::FragmentRecord& f5 = capture.draws[4].fragments[0];
    CHECK_FALSE(f5.covered);  // in the quad of pixel (2, 2) only
    CHECK_FALSE(f5.shaded);
    CHECK_FALSE(f5.wrote());

    // The target holds what the last writer left: draw 2's blend (the last draw not captured
    // overwrote it afterwards).
    CHECK(colour.load(3, 2) == glm::vec4(1.0f));
    CHECK(depth.load_depth(3, 2) == 0.0f);
}

TEST_CASE("a captured draw writes the same bits as one without capture", "[capture]") {
    const auto render = [](bool captured) {
        test::DrawTargets t(64, 64, raster::Format::R32G32B32A32_FLOAT);
        t.state.rasterizer.cull = raster::CullMode::None;
        pipeline::Renderer renderer({2, 16, 0});
        pipeline::PixelCapture capture;
        capture.x = 20;
        capture.y = 30;
        if (captured) renderer.set_capture(&capture);
        const auto v = triangle({1, 3}, {60, 9}, {17, 62}, 0.3f, {0.25f, 0.5f, 0.75f, 1.0f});
        renderer.draw_screen_space(Opaque{}, std::span<const Opaque::PixelIn>(v), 3, t.state, t.targets);
        const auto bytes = t.colour.bytes();
        return std::vector<std::byte>(bytes.begin(), bytes.end());
    };
    CHECK(render(true) == render(false));
}
