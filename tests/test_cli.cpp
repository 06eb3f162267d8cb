// The tessera command: render, rasterize, and errors for bad input.
#include <catch2/catch.hpp>

#include <fstream>

#include <nlohmann/json.hpp>

#include "cli_harness.hpp"
#include "scene/png_io.hpp"

using namespace tessera;
using nlohmann::json;

TEST_CASE("tessera render writes a PNG of the requested size", "[cli]") {
    const auto dir = test::temp_dir("render");
    const auto file = dir / "small.png";
    const auto r = test::run_tessera("render --width 64 --height 36 --out '" + file.string() + "'");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const scene::Image8 image = scene::load_png(file, 3);
    CHECK(image.width == 64);
    CHECK(image.height == 36);
}

TEST_CASE("tessera rejects bad flags and values with a message and a non-zero exit", "[cli]") {
    struct Case {
        std::string args, says;
    };
    const auto dir = test::temp_dir("render-bad");
    for (const Case& c : {Case{"render --width 0", "--width"}, Case{"render --width -5", "--width"},
                          Case{"render --height 16385", "--height"}, Case{"render --width abc", "--width"},
                          Case{"render --bogus", "bogus"}, Case{"frobnicate", "frobnicate"},
                          Case{"render --width 8 --height 8 --out /nonexistent-dir/x.png", "nonexistent-dir"}}) {
        const auto r = test::run_tessera(c.args);
        INFO(c.args << " -> " << r.output);
        CHECK(r.exit_code != 0);
        CHECK(r.output.find(c.says) != std::string::npos);
    }
    CHECK(test::run_tessera("--help").exit_code == 0);
    CHECK(test::run_tessera("render --help").output.find("--width") != std::string::npos);
}

TEST_CASE("tessera rasterize dumps coverage and interpolated values", "[cli]") {
    const auto dir = test::temp_dir("rasterize");
    const json input = {
        {"cases",
         {{{"id", "top-left"},
           {"width", 8},
           {"height", 8},
           {"triangles",
            {{{"v", {{0.5, 0.5, 0.5, 1}, {4.5, 0.5, 0.5, 1}, {0.5, 4.5, 0.5, 1}}}},
             {{"clip", {{-1, 1, 0.25, 1}, {1, 1, 0.25, 1}, {-1, -1, 0.25, 1}}},
              {"attributes", {{0.0, 10.0}, {8.0, 10.0}, {0.0, 10.0}}}}}}},
          {{"id", "culled"},
           {"width", 4},
           {"height", 4},
           {"cull", "back"},
           {"triangles", {{{"v", {{0, 0, 0, 1}, {0, 4, 0, 1}, {4, 0, 0, 1}}}}}}}}}};
    const auto file = dir / "cases.json";
    std::ofstream(file) << input.dump();
    const auto r = test::run_tessera("rasterize '" + file.string() + "'");
    INFO(r.output);
    REQUIRE(r.exit_code == 0);
    const json out = json::parse(r.output);
    REQUIRE(out["cases"].size() == 2);
    const json& c = out["cases"][0];
    CHECK(c["id"] == "top-left");
    // Triangle 0: the upper-left half of [0.5, 4.5]^2, 10 pixels (i + j <= 3).
    CHECK(c["triangles"][0].size() == 10);
    CHECK(c["triangles"][0][0] == json::array({0, 0}));
    // Triangle 1: the upper-left half of the whole 8 x 8 target through the clip path: pixels
    // with x + y <= 6 (centres strictly above the diagonal x + y = 8, plus those on it: none).
    CHECK(c["triangles"][1].size() == 28);
    bool checked = false;
    for (const json& s : c["samples"]) {
        if (s["t"] == 1 && s["p"] == json::array({3, 0})) {
            // Attribute 0 runs 0 -> 8 along x in pixels: 3.5 at the centre of column 3; z 0.25, w 1.
            CHECK(s["a"][0].get<double>() == Approx(3.5));
            CHECK(s["a"][1].get<double>() == Approx(10.0));
            CHECK(s["z"].get<double>() == Approx(0.25));
            CHECK(s["w"].get<double>() == Approx(1.0));
            checked = true;
        }
    }
    CHECK(checked);
    // Counter-clockwise with back-face culling: nothing.
    CHECK(out["cases"][1]["triangles"][0].empty());
    // Standard input works too.
    const auto piped = test::run_tessera("rasterize -", file.string());
    CHECK(piped.exit_code == 0);
    CHECK(json::parse(piped.output) == out);
}

TEST_CASE("tessera rasterize names the case and field of malformed input", "[cli]") {
    const auto dir = test::temp_dir("rasterize-bad");
    struct Case {
        std::string json, says;
    };
    for (const Case& c : {Case{R"({"cases": [{"id": "a", "height": 4, "triangles": []}]})", "case 'a': field 'width'"},
                          Case{R"({"cases": [{"id": "b", "width": 4, "height": 4, "triangles": [{"v": [[0,0,0,1]]}]}]})",
                               "case 'b': field 'triangles[0].v'"},
                          Case{R"({"cases": [{"id": "c", "width": 0, "height": 4, "triangles": []}]})", "case 'c': field 'width'"},
                          Case{R"({"cases": [{"id": "d", "width": 4, "height": 4, "cull": "sideways", "triangles": []}]})",
                               "field 'cull'"},
                          Case{R"({"cases": [{"id": "e", "width": 4, "height": 4, "triangles": [{"v": [[0,0,0,1],[1,0,0,1],[0,1,0,1]], "attributes": [[1],[2]]}]}]})",
                               "triangles[0].attributes"},
                          Case{R"({"cases": [)", "not valid JSON"}}) {
        const auto file = dir / "bad.json";
        std::ofstream(file) << c.json;
        const auto r = test::run_tessera("rasterize '" + file.string() + "'");
        INFO(c.json << " -> " << r.output);
        CHECK(r.exit_code != 0);
        CHECK(r.output.find(c.says) != std::string::npos);
    }
    CHECK(test::run_tessera("rasterize /nonexistent/file.json").exit_code != 0);
}
