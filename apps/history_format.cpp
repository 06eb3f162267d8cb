#include "apps/history_format.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <span>
#include <sstream>
#include <string>

namespace tessera::apps {

using nlohmann::json;

namespace {

/// A float as the double whose shortest text is the float's shortest text (so that 0.1f is
/// written 0.1); null when not finite.
json number(float v) {
    if (!std::isfinite(v)) return nullptr;
    char b[32];
    const auto end = std::to_chars(b, b + sizeof b, v).ptr;
    double d = 0.0;
    std::from_chars(b, end, d);
    return d;
}

json numbers(std::span<const float> v) {
    json a = json::array();
    for (const float f : v) a.push_back(number(f));
    return a;
}
json numbers(const glm::vec4& v) { return numbers(std::span<const float>(&v.x, 4)); }

json named(const std::vector<pipeline::NamedValue>& values) {
    json a = json::array();
    for (const pipeline::NamedValue& v : values) a.push_back({{"name", v.name}, {"value", numbers(v.values)}});
    return a;
}

json fragment_json(const scene::HistoryFragment& h) {
    const pipeline::FragmentRecord& f = h.record;
    json j = {{"primitive", f.primitive_id}, {"front_face", f.front_face}, {"covered", f.covered},
              {"depth", nullptr}, {"shaded", f.shaded}, {"discarded", f.discarded}, {"winner", h.winner},
              {"input", named(f.input)}, {"values", named(f.values)}, {"output", named(f.output)},
              {"blend", json::array()}, {"texels", json::array()}};
    if (f.depth_tested) j["depth"] = {{"z", number(f.depth)}, {"stored", number(f.depth_before)}, {"passed", f.depth_passed}};
    for (const pipeline::BlendRecord& b : f.blends) {
        j["blend"].push_back({{"target", b.target}, {"enabled", b.enabled}, {"source", numbers(b.source)},
                              {"destination", numbers(b.destination)}, {"result", numbers(b.result)}});
    }
    for (const scene::TexelRead& t : h.texels) {
        j["texels"].push_back({{"texture", t.texture}, {"x", t.x}, {"y", t.y}, {"value", numbers(t.value)}});
    }
    if (h.patch) {
        const scene::TerrainPatch& p = *h.patch;
        json domain = json::array();
        if (p.found)
            for (const glm::vec2& d : p.domain) domain.push_back(numbers(std::span<const float>(&d.x, 2)));
        j["patch"] = {{"index", p.index}, {"edges", numbers(p.edges)}, {"inside", numbers(p.inside)}, {"domain", domain}};
    }
    return j;
}

std::string text_of(float v) {
    char b[32];
    return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
}
std::string text_of(std::span<const float> v) {
    std::string s = "(";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + text_of(v[i]);
    return s + ")";
}
std::string text_of(const glm::vec4& v) { return text_of(std::span<const float>(&v.x, 4)); }

void named_text(std::ostringstream& os, const char* title, const std::vector<pipeline::NamedValue>& values) {
    if (values.empty()) return;
    os << "        " << title << ":\n";
    for (const pipeline::NamedValue& v : values) os << "          " << v.name << " = " << text_of(v.values) << "\n";
}

void fragment_text(std::ostringstream& os, const scene::HistoryFragment& h) {
    const pipeline::FragmentRecord& f = h.record;
    os << "      primitive " << f.primitive_id << (f.front_face ? "" : " (back face)") << ": "
       << (f.covered ? "covered" : "not covered (helper lane of its quad)");
    if (f.depth_tested) {
        os << "; depth " << text_of(f.depth) << " vs stored " << text_of(f.depth_before) << ": "
           << (f.depth_passed ? "passed" : "failed");
    }
    if (f.discarded) os << "; discarded";
    if (h.winner) os << "  <== wrote the final value";
    os << "\n";
    if (h.patch) {
        const scene::TerrainPatch& p = *h.patch;
        os << "        patch " << p.index << ": edges " << text_of(p.edges) << ", inside " << text_of(p.inside);
        if (p.found) {
            os << ", domain";
            for (const glm::vec2& d : p.domain) os << " " << text_of(std::span<const float>(&d.x, 2));
        }
        os << "\n";
    }
    named_text(os, "input", f.input);
    named_text(os, "values", f.values);
    named_text(os, "output", f.output);
    for (const pipeline::BlendRecord& b : f.blends) {
        os << "        blend SV_Target" << b.target << (b.enabled ? " (enabled)" : " (off)") << ": source "
           << text_of(b.source) << ", destination " << text_of(b.destination) << " -> " << text_of(b.result) << "\n";
    }
    for (const scene::TexelRead& t : h.texels) {
        os << "        read " << t.texture << " (" << t.x << ", " << t.y << ") = " << text_of(t.value) << "\n";
    }
}

}  // namespace

json history_json(const scene::PixelHistory& history) {
    json passes = json::array();
    for (const scene::HistoryPass& p : history.passes) {
        json draws = json::array();
        for (const scene::HistoryDraw& d : p.draws) {
            json fragments = json::array();
            for (const scene::HistoryFragment& f : d.fragments) fragments.push_back(fragment_json(f));
            draws.push_back({{"shader", d.shader}, {"fragments", fragments}});
        }
        json targets = json::array();
        for (const scene::TargetValue& t : p.targets) {
            targets.push_back({{"name", t.name}, {"format", t.format}, {"value", numbers(t.value)}});
        }
        passes.push_back({{"name", p.name}, {"pixel", {p.x, p.y}}, {"captured", p.captured}, {"draws", draws},
                          {"targets", targets}});
    }
    return {{"pixel", {history.x, history.y}}, {"width", history.width}, {"height", history.height},
            {"passes", passes}, {"final", numbers(history.final_value)}};
}

std::string history_text(const scene::PixelHistory& history) {
    std::ostringstream os;
    os << "pixel (" << history.x << ", " << history.y << ") of " << history.width << " x " << history.height << "\n";
    for (const scene::HistoryPass& p : history.passes) {
        os << "\npass " << p.name << " at (" << p.x << ", " << p.y << ")";
        if (!p.captured) os << ": not captured (no fragment of the scene pass looked this pass's target up)";
        os << "\n";
        for (const scene::HistoryDraw& d : p.draws) {
            if (d.fragments.empty()) continue;
            os << "    draw " << d.shader << "\n";
            for (const scene::HistoryFragment& f : d.fragments) fragment_text(os, f);
        }
        for (const scene::TargetValue& t : p.targets) {
            os << "    after: " << t.name << " (" << t.format << ") = " << text_of(t.value) << "\n";
        }
    }
    os << "\nfinal: back buffer bytes " << text_of(history.final_value) << "\n";
    return os.str();
}

}  // namespace tessera::apps
