// Pixel history of the canonical frame (scene/pixel_history.hpp) and `tessera inspect`.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>

#include <catch2/catch.hpp>
#include <glm/geometric.hpp>
#include <nlohmann/json.hpp>

#include "cli_harness.hpp"
#include "scene/assets.hpp"
#include "scene/buffer_views.hpp"
#include "scene/frame.hpp"
#include "scene/lights.hpp"
#include "scene/png_io.hpp"
#include "scene/pixel_history.hpp"
#include "scene/snowfield.hpp"

using namespace tessera;
using Catch::Matchers::Contains;
using nlohmann::json;

namespace {

/// The canonical frame's settings at the test size (as tests/test_frame.cpp renders it).
scene::FrameSettings canonical() {
    scene::FrameSettings s;
    s.width = 320;
    s.height = 180;
    return s;
}

scene::FrameRenderer& frame() {
    static scene::FrameRenderer renderer(2);
    return renderer;
}

/// The pixel of a world point under the settings' camera.
glm::ivec2 pixel_of(const scene::FrameSettings& s, glm::vec3 p) {
    const glm::vec4 clip = s.camera.projection(float(s.width) / float(s.height)) * s.camera.view() * glm::vec4(p, 1.0f);
    const glm::vec3 ndc = glm::vec3(clip) / clip.w;
    return {int((ndc.x * 0.5f + 0.5f) * float(s.width)), int((0.5f - ndc.y * 0.5f) * float(s.height))};
}

/// Where the sphere's centre throws its shadow on the terrain: along light 0's direction from it.
glm::vec3 sphere_shadow_point() {
    static const scene::Assets assets = scene::default_assets();
    const glm::vec3 d = glm::normalize(scene::DirectionalLight{}.direction);
    glm::vec3 p = frame().sphere_centre();
    while (p.y > scene::terrain_height(assets.heightmap, p.x, p.z)) p += d * 0.01f;
    return p;
}

const scene::HistoryPass& pass(const scene::PixelHistory& h, const std::string& name) {
    for (const auto& p : h.passes)
        if (p.name == name) return p;
    FAIL("no pass " << name);
    throw;
}

/// The fragment that wrote the pixel in a pass, with its draw's shader.
std::pair<std::string, const scene::HistoryFragment*> winner(const scene::HistoryPass& p) {
    for (const auto& d : p.draws)
        for (const auto& f : d.fragments)
            if (f.winner) return {d.shader, &f};
    return {"", nullptr};
}

float value(const std::vector<pipeline::NamedValue>& values, const std::string& name) {
    for (const auto& v : values)
        if (v.name == name) return v.values.at(0);
    FAIL("no value " << name);
    return 0.0f;
}

}  // namespace

TEST_CASE("the history of a pixel on the sphere shows the LightShader fragment passing depth in the scene pass",
          "[inspect]") {
    const scene::FrameSettings s = canonical();
    const glm::ivec2 p = pixel_of(s, frame().sphere_centre());
    const scene::PixelHistory h = scene::inspect_pixel(frame(), s, p.x, p.y);
    REQUIRE(h.passes.size() == 6);
    CHECK(h.passes[0].name == "shadow");
    CHECK(h.passes[5].name == "back buffer");
    const scene::HistoryPass& scene_pass = pass(h, "scene");
    const auto [shader, f] = winner(scene_pass);
    REQUIRE(f);
    CHECK(shader == "LightShader");
    CHECK(f->record.covered);
    CHECK(f->record.depth_tested);
    CHECK(f->record.depth_passed);
    CHECK(f->record.depth < f->record.depth_before);
    REQUIRE(f->record.input.size() == 5);
    CHECK(f->record.input[0].name == "position");
    CHECK(f->record.input[0].values[0] == float(p.x) + 0.5f);
    CHECK(f->record.input[0].values[1] == float(p.y) + 0.5f);
    CHECK(f->record.input[4].name == "view_direction");
    // The terrain behind the sphere came first in the scene pass: it was drawn, then covered.
    bool terrain_before = false;
    for (const auto& d : scene_pass.draws)
        if (d.shader == "TessellationQuadShader")
            for (const auto& t : d.fragments) terrain_before = terrain_before || t.record.wrote();
    CHECK(terrain_before);
    // The scene texture after the pass holds the winner's output.
    REQUIRE(f->record.output.size() == 1);
    REQUIRE_FALSE(scene_pass.targets.empty());
    CHECK(scene_pass.targets[0].name == "scene texture");
    CHECK(scene_pass.targets[0].value.x == f->record.output[0].values[0]);
    // The back buffer pass read the vertical blur's texel at the pixel.
    const auto [present, last] = winner(pass(h, "back buffer"));
    REQUIRE(last);
    CHECK(present == "TextureShader");
    REQUIRE(last->texels.size() == 1);
    CHECK(last->texels[0].texture == "vertical blur");
    CHECK(last->texels[0].x == p.x);
    CHECK(last->texels[0].y == p.y);
    // The blurs list their taps: the centre's depth, then the colour texels.
    const auto [blur, tap] = winner(pass(h, "horizontal blur"));
    REQUIRE(tap);
    CHECK(blur == "HorizontalBlurShader");
    REQUIRE_FALSE(tap->texels.empty());
    CHECK(tap->texels[0].texture == "depth texture");
}

TEST_CASE("a pixel of terrain in the sphere's shadow shows the shadow factor 0 in the terrain's pixel-stage values",
          "[inspect]") {
    const scene::FrameSettings s = canonical();
    const glm::ivec2 p = pixel_of(s, sphere_shadow_point());
    INFO("pixel " << p.x << ", " << p.y);
    const scene::PixelHistory h = scene::inspect_pixel(frame(), s, p.x, p.y);
    const auto [shader, f] = winner(pass(h, "scene"));
    REQUIRE(f);
    REQUIRE(shader == "TessellationQuadShader");
    CHECK(value(f->record.values, "shadow") == 0.0f);
    CHECK(value(f->record.values, "n_dot_l") > 0.0f);
    // The patch behind it: its factors and the triangle's domain locations.
    REQUIRE(f->patch);
    CHECK(f->patch->index == f->record.primitive_id);
    CHECK(f->patch->index < 100u * 100u);
    for (const float e : f->patch->edges) CHECK((e == 2.0f || e == 16.0f));
    CHECK(f->patch->found);
    for (const glm::vec2& d : f->patch->domain) {
        CHECK(d.x >= 0.0f);
        CHECK(d.x <= 1.0f);
        CHECK(d.y >= 0.0f);
        CHECK(d.y <= 1.0f);
    }
    // It looked the shadow map up, and the shadow pass was captured at that texel, where the
    // sphere's depth (nearer the light) won.
    const scene::TexelRead* read = nullptr;
    for (const auto& t : f->texels)
        if (t.texture == "shadow map") read = &t;
    REQUIRE(read);
    const scene::HistoryPass& shadow = pass(h, "shadow");
    CHECK(shadow.captured);
    CHECK(shadow.x == read->x);
    CHECK(shadow.y == read->y);
    const auto [caster, depth] = winner(shadow);
    REQUIRE(depth);
    CHECK(caster == "DepthBlurShader (depth only)");
    REQUIRE_FALSE(shadow.targets.empty());
    CHECK(shadow.targets[0].name == "shadow map");
    CHECK(shadow.targets[0].value.x == read->value.x);
}

TEST_CASE("inspect: the pixel outside the frame is an error naming the range", "[inspect]") {
    const scene::FrameSettings s = canonical();
    CHECK_THROWS_WITH(scene::inspect_pixel(frame(), s, 320, 0), Contains("outside") && Contains("0 .. 319"));
    CHECK_THROWS_AS(scene::inspect_pixel(frame(), s, 0, -1), std::invalid_argument);
}

TEST_CASE("tessera inspect: JSON that follows the README's schema, whose final value is the PNG's pixel",
          "[inspect][cli]") {
    const auto dir = test::temp_dir("inspect");
    const std::string png = (dir / "frame.png").string();
    const std::string size = "--width 320 --height 180 ";
    const auto rendered = test::run_tessera("render " + size + "--out '" + png + "'");
    REQUIRE(rendered.exit_code == 0);
    const int x = 200, y = 120;
    const auto inspected = test::run_tessera("inspect " + size + "--pixel 200,120 --format json");
    REQUIRE(inspected.exit_code == 0);
    const json j = json::parse(inspected.output);

    // The schema: every key, with its type.
    REQUIRE(j.at("pixel") == json::array({x, y}));
    CHECK(j.at("width") == 320);
    CHECK(j.at("height") == 180);
    REQUIRE(j.at("passes").is_array());
    REQUIRE(j.at("passes").size() == 6);
    int fragments = 0;
    for (const json& p : j.at("passes")) {
        CHECK(p.at("name").is_string());
        CHECK(p.at("pixel").size() == 2);
        CHECK(p.at("captured").is_boolean());
        for (const json& t : p.at("targets")) {
            CHECK(t.at("name").is_string());
            CHECK(t.at("format").is_string());
            CHECK(t.at("value").size() == 4);
        }
        for (const json& d : p.at("draws")) {
            CHECK(d.at("shader").is_string());
            for (const json& f : d.at("fragments")) {
                ++fragments;
                CHECK(f.at("primitive").is_number_unsigned());
                for (const char* key : {"front_face", "covered", "shaded", "discarded", "winner"}) CHECK(f.at(key).is_boolean());
                const json& depth = f.at("depth");
                if (!depth.is_null()) {
                    CHECK(depth.at("z").is_number());
                    CHECK(depth.at("stored").is_number());
                    CHECK(depth.at("passed").is_boolean());
                }
                for (const char* key : {"input", "values", "output"}) {
                    for (const json& v : f.at(key)) {
                        CHECK(v.at("name").is_string());
                        CHECK(v.at("value").is_array());
                    }
                }
                for (const json& b : f.at("blend")) {
                    CHECK(b.at("target").is_number_integer());
                    CHECK(b.at("enabled").is_boolean());
                    for (const char* key : {"source", "destination", "result"}) CHECK(b.at(key).size() == 4);
                }
                for (const json& t : f.at("texels")) {
                    CHECK(t.at("texture").is_string());
                    CHECK(t.at("x").is_number_integer());
                    CHECK(t.at("y").is_number_integer());
                    CHECK(t.at("value").size() == 4);
                }
                if (f.contains("patch")) {
                    const json& patch = f.at("patch");
                    CHECK(patch.at("index").is_number_unsigned());
                    CHECK(patch.at("edges").size() == 4);
                    CHECK(patch.at("inside").size() == 2);
                    CHECK(patch.at("domain").is_array());
                }
            }
        }
    }
    CHECK(fragments >= 6);  // at least one in each pass

    // The last pass's final value is the PNG's pixel.
    const scene::Image8 image = scene::load_png(png, 3);
    const std::size_t i = (std::size_t(y) * std::size_t(image.width) + std::size_t(x)) * std::size_t(image.channels);
    const json& final_value = j.at("final");
    REQUIRE(final_value.size() == 4);
    CHECK(final_value[3] == 255);
    for (int c = 0; c < 3; ++c) CHECK(final_value[std::size_t(c)] == int(image.pixels[i + std::size_t(c)]));
    // And the back buffer's value after the last pass, in 0 .. 1, is the same bytes.
    const json& back = j.at("passes").back().at("targets").at(0);
    CHECK(back.at("name") == "back buffer");
    CHECK(back.at("format") == "R8G8B8A8_UNORM");
    for (int c = 0; c < 3; ++c) {
        CHECK(std::lround(back.at("value")[std::size_t(c)].get<double>() * 255.0) == int(image.pixels[i + std::size_t(c)]));
    }
}

TEST_CASE("tessera inspect: the text form, and bad input", "[inspect][cli]") {
    const auto text = test::run_tessera("inspect --width 64 --height 36 --pixel 10,20");
    REQUIRE(text.exit_code == 0);
    CHECK_THAT(text.output, Contains("pass scene at (10, 20)"));
    CHECK_THAT(text.output, Contains("draw TessellationQuadShader"));
    CHECK_THAT(text.output, Contains("final: back buffer bytes"));
    const auto outside = test::run_tessera("inspect --width 64 --height 36 --pixel 64,0");
    CHECK(outside.exit_code != 0);
    CHECK_THAT(outside.output, Contains("--pixel"));
    CHECK_THAT(outside.output, Contains("outside"));
    const auto malformed = test::run_tessera("inspect --pixel 3");
    CHECK(malformed.exit_code != 0);
    CHECK_THAT(malformed.output, Contains("X,Y"));
    const auto format = test::run_tessera("inspect --pixel 1,1 --format xml");
    CHECK(format.exit_code != 0);
    CHECK_THAT(format.output, Contains("xml"));
}

TEST_CASE("buffer views: names, the shadow map's range made visible, the terrain's shadow factor", "[inspect][views]") {
    for (const std::string_view name : scene::buffer_view_names()) {
        const auto view = scene::parse_buffer_view(name);
        REQUIRE(view);
        CHECK(scene::buffer_view_name(*view) == name);
    }
    CHECK_FALSE(scene::parse_buffer_view("bogus"));
    const scene::FrameSettings s = canonical();

    const scene::Image8 shadow_map = scene::render_view(frame(), s, scene::BufferView::ShadowMap);
    REQUIRE(shadow_map.width == scene::shadow_map_size);
    REQUIRE(shadow_map.channels == 4);
    // Not white on white: the depths below the clear value spread over most of the grey range.
    int lo = 255, hi = 0;
    for (std::size_t i = 0; i < shadow_map.pixels.size(); i += 4) {
        if (shadow_map.pixels[i] == 0) continue;  // cleared: nothing drawn there
        lo = std::min(lo, int(shadow_map.pixels[i]));
        hi = std::max(hi, int(shadow_map.pixels[i]));
    }
    CHECK(hi == 255);
    CHECK(lo <= 40);

    const glm::ivec2 p = pixel_of(s, sphere_shadow_point());
    const auto at = [&](const scene::Image8& image, glm::ivec2 q) {
        const std::size_t i = (std::size_t(q.y) * std::size_t(image.width) + std::size_t(q.x)) * 4;
        return glm::ivec3(image.pixels[i], image.pixels[i + 1], image.pixels[i + 2]);
    };
    const scene::Image8 shadow = scene::render_view(frame(), s, scene::BufferView::Shadow);
    REQUIRE(shadow.width == s.width);
    CHECK(at(shadow, p) == glm::ivec3(0));
    CHECK(at(shadow, {s.width / 2, s.height - 2}) == glm::ivec3(255));  // the lit ground in front

    // The heat map: near patches (factor 16) redder than far ones (factor 2).
    const scene::Image8 heat = scene::render_view(frame(), s, scene::BufferView::Tessellation);
    const glm::ivec3 near = at(heat, {s.width / 2, s.height - 2}), far = at(heat, {s.width / 2, s.height / 2});
    CHECK(near.x > far.x);
    CHECK(near.z < far.z);

    scene::FrameSettings no_dof = s;
    no_dof.depth_of_field = false;
    CHECK_THROWS_WITH(scene::render_view(frame(), no_dof, scene::BufferView::Depth), Contains("--no-dof"));
}

TEST_CASE("tessera render --view: a buffer view to PNG, an unknown name refused", "[inspect][views][cli]") {
    const auto dir = test::temp_dir("views");
    const std::string png = (dir / "n.png").string();
    const auto r = test::run_tessera("render --width 64 --height 36 --no-shadows --no-dof --view n-dot-l --out '" + png + "'");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const scene::Image8 image = scene::load_png(png, 4);
    CHECK(image.width == 64);
    CHECK(image.height == 36);
    const auto bad = test::run_tessera("render --view bogus --out '" + png + "'");
    CHECK(bad.exit_code != 0);
    CHECK_THAT(bad.output, Contains("bogus"));
    CHECK_THAT(bad.output, Contains("shadow-map"));
}
