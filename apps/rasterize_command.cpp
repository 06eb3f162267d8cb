// `tessera rasterize FILE.json`: draws each case through the real draw path and prints, per
// triangle, the pixels it covers and the values interpolated there.
#include <algorithm>
#include <array>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/commands.hpp"
#include "pipeline/pipeline.hpp"

namespace tessera::apps {

namespace {

using nlohmann::json;

constexpr int max_attributes = 28;  // with the position, 32 floats per vertex

struct DumpVertex {
    glm::vec4 position;
    std::array<float, max_attributes> a;
};

struct Sample {
    std::uint32_t triangle;
    int x, y;
    float z, w;
    std::array<float, max_attributes> a;
};

/// Records every covered pixel; the renderer runs on one thread, so the record needs no lock.
struct RecordingShader {
    std::vector<Sample>* samples;
    const std::vector<std::uint32_t>* original_index;

    DumpVertex vertex(const DumpVertex& v) const { return v; }
    glm::vec4 pixel(const DumpVertex& in, const pipeline::PixelContext<DumpVertex>& context) const {
        samples->push_back({(*original_index)[context.primitive_id()], int(in.position.x), int(in.position.y),
                            in.position.z, in.position.w, in.a});
        return glm::vec4(1.0f);
    }
};

class CaseReader {
public:
    explicit CaseReader(std::string id) : id_(std::move(id)) {}

    [[noreturn]] void fail(const std::string& field, const std::string& why) const {
        throw std::runtime_error("case '" + id_ + "': field '" + field + "': " + why);
    }
    const json& require(const json& object, const std::string& key, const std::string& path) const {
        if (!object.is_object() || !object.contains(key)) fail(path + key, "is missing");
        return object.at(key);
    }
    float number(const json& value, const std::string& field) const {
        if (!value.is_number()) fail(field, "expected a number, got " + value.dump());
        return value.get<float>();
    }
    int integer(const json& value, const std::string& field, int lo, int hi) const {
        if (!value.is_number_integer()) fail(field, "expected an integer, got " + value.dump());
        const auto v = value.get<std::int64_t>();
        if (v < lo || v > hi) fail(field, std::to_string(v) + " is outside " + std::to_string(lo) + " .. " +
                                              std::to_string(hi));
        return int(v);
    }
    glm::vec4 vec4(const json& value, const std::string& field) const {
        if (!value.is_array() || value.size() != 4) fail(field, "expected [x, y, z, w], got " + value.dump());
        return {number(value[0], field), number(value[1], field), number(value[2], field), number(value[3], field)};
    }

private:
    std::string id_;
};

json run_case(const json& c, std::size_t index) {
    std::string id = "#" + std::to_string(index);
    if (c.is_object() && c.contains("id")) id = c["id"].is_string() ? c["id"].get<std::string>() : c["id"].dump();
    const CaseReader r(id);
    if (!c.is_object()) r.fail("", "a case must be an object");

    const int width = r.integer(r.require(c, "width", ""), "width", 1, raster::max_surface_dimension);
    const int height = r.integer(r.require(c, "height", ""), "height", 1, raster::max_surface_dimension);
    pipeline::PipelineState state;
    state.viewport = pipeline::full_viewport(width, height);
    state.depth.enable = false;
    state.rasterizer.cull = raster::CullMode::None;
    if (c.contains("viewport")) {
        const json& v = c["viewport"];
        const auto get = [&](const char* key) { return r.number(r.require(v, key, "viewport."), std::string("viewport.") + key); };
        state.viewport = {get("TopLeftX"), get("TopLeftY"), get("Width"), get("Height"), get("MinDepth"), get("MaxDepth")};
        try {
            raster::validate(state.viewport);
        } catch (const std::invalid_argument& e) {
            r.fail("viewport", e.what());
        }
    }
    if (c.contains("cull")) {
        const json& cull = c["cull"];
        if (cull == "none") state.rasterizer.cull = raster::CullMode::None;
        else if (cull == "back") state.rasterizer.cull = raster::CullMode::Back;
        else if (cull == "front") state.rasterizer.cull = raster::CullMode::Front;
        else r.fail("cull", "expected \"none\", \"back\" or \"front\", got " + cull.dump());
    }
    if (c.contains("front_ccw")) {
        if (!c["front_ccw"].is_boolean()) r.fail("front_ccw", "expected true or false");
        state.rasterizer.front_counter_clockwise = c["front_ccw"].get<bool>();
    }
    if (c.contains("scissor")) {
        const json& s = c["scissor"];
        if (!s.is_array() || s.size() != 4) r.fail("scissor", "expected [left, top, right, bottom]");
        const int lim = raster::max_surface_dimension;
        state.rasterizer.scissor_enable = true;
        state.rasterizer.scissor = {r.integer(s[0], "scissor", -lim, lim), r.integer(s[1], "scissor", -lim, lim),
                                    r.integer(s[2], "scissor", -lim, lim), r.integer(s[3], "scissor", -lim, lim)};
    }

    const json& triangles = r.require(c, "triangles", "");
    if (!triangles.is_array()) r.fail("triangles", "expected an array");
    std::vector<DumpVertex> clip_vertices, screen_vertices;
    std::vector<std::uint32_t> clip_index, screen_index;
    std::vector<int> attribute_counts;
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const std::string field = "triangles[" + std::to_string(t) + "]";
        const json& tri = triangles[t];
        const bool clip = tri.is_object() && tri.contains("clip");
        if (!tri.is_object() || clip == tri.contains("v")) r.fail(field, "needs exactly one of \"clip\" or \"v\"");
        const json& positions = tri[clip ? "clip" : "v"];
        const std::string pfield = field + (clip ? ".clip" : ".v");
        if (!positions.is_array() || positions.size() != 3) r.fail(pfield, "expected three [x, y, z, w]");
        int count = 0;
        const json* attributes = nullptr;
        if (tri.contains("attributes")) {
            attributes = &tri["attributes"];
            const std::string afield = field + ".attributes";
            if (!attributes->is_array() || attributes->size() != 3) r.fail(afield, "expected three arrays");
            count = int((*attributes)[0].is_array() ? (*attributes)[0].size() : 0);
            for (const json& a : *attributes) {
                if (!a.is_array() || int(a.size()) != count) r.fail(afield, "expected three arrays of equal length");
            }
            if (count > max_attributes) r.fail(afield, "at most " + std::to_string(max_attributes) + " attributes");
        }
        attribute_counts.push_back(count);
        for (std::size_t k = 0; k < 3; ++k) {
            DumpVertex v{r.vec4(positions[k], pfield), {}};
            for (int i = 0; i < count; ++i) v.a[std::size_t(i)] = r.number((*attributes)[k][std::size_t(i)], field + ".attributes");
            (clip ? clip_vertices : screen_vertices).push_back(v);
        }
        (clip ? clip_index : screen_index).push_back(std::uint32_t(t));
    }

    raster::Surface target(width, height, raster::Format::R8G8B8A8_UNORM);
    pipeline::RenderTargets targets;
    targets.color[0] = &target;
    std::vector<Sample> samples;
    pipeline::Renderer renderer({1});  // one thread: the recording shader appends to one vector
    if (!clip_vertices.empty()) {
        renderer.draw(RecordingShader{&samples, &clip_index}, std::span<const DumpVertex>(clip_vertices), state, targets);
    }
    if (!screen_vertices.empty()) {
        renderer.draw_screen_space(RecordingShader{&samples, &screen_index},
                                   std::span<const DumpVertex>(screen_vertices), 3, state, targets);
    }
    std::stable_sort(samples.begin(), samples.end(), [](const Sample& a, const Sample& b) {
        return std::tie(a.triangle, a.y, a.x) < std::tie(b.triangle, b.y, b.x);
    });

    json covered = json::array();
    for (std::size_t t = 0; t < triangles.size(); ++t) covered.push_back(json::array());
    json out_samples = json::array();
    for (const Sample& s : samples) {
        covered[s.triangle].push_back({s.x, s.y});
        const int count = attribute_counts[s.triangle];
        out_samples.push_back({{"t", s.triangle}, {"p", {s.x, s.y}}, {"z", s.z}, {"w", s.w},
                               {"a", std::vector<float>(s.a.begin(), s.a.begin() + count)}});
    }
    return {{"id", id}, {"triangles", covered}, {"samples", out_samples}};
}

}  // namespace

void add_rasterize_command(CLI::App& app) {
    auto file = std::make_shared<std::string>();
    CLI::App* cmd = app.add_subcommand(
        "rasterize", "Print, as JSON, the pixels each triangle of FILE.json covers and the values interpolated there");
    cmd->add_option("file", *file, "Input JSON file, or - for standard input")->required();
    cmd->callback([file] {
        json input;
        try {
            if (*file == "-") {
                input = json::parse(std::cin);
            } else {
                std::ifstream in(*file);
                if (!in) throw std::runtime_error("cannot open " + *file);
                input = json::parse(in);
            }
        } catch (const json::parse_error& e) {
            throw std::runtime_error(*file + ": not valid JSON: " + e.what());
        }
        if (!input.is_object() || !input.contains("cases") || !input["cases"].is_array()) {
            throw std::runtime_error(*file + ": expected {\"cases\": [...]}");
        }
        json out_cases = json::array();
        for (std::size_t i = 0; i < input["cases"].size(); ++i) out_cases.push_back(run_case(input["cases"][i], i));
        std::cout << json{{"cases", out_cases}}.dump() << "\n";
    });
}

}  // namespace tessera::apps
