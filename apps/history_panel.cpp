#include "apps/history_panel.hpp"

#include <algorithm>
#include <cstdio>
#include <span>
#include <string>

#include <imgui.h>

namespace tessera::apps {

namespace {

std::string numbers(std::span<const float> v) {
    std::string s;
    char b[32];
    for (std::size_t i = 0; i < v.size(); ++i) {
        std::snprintf(b, sizeof b, "%s%.6g", i ? ", " : "", double(v[i]));
        s += b;
    }
    return s;
}
std::string numbers(const glm::vec4& v) { return numbers(std::span<const float>(&v.x, 4)); }

void values_table(const char* id, const std::vector<pipeline::NamedValue>& values) {
    if (values.empty()) return;
    if (!ImGui::BeginTable(id, 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) return;
    for (const pipeline::NamedValue& v : values) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(v.name.c_str());
        ImGui::TableNextColumn();
        ImGui::TextUnformatted(numbers(v.values).c_str());
    }
    ImGui::EndTable();
}

void fragment_node(const scene::HistoryFragment& h, int index) {
    const pipeline::FragmentRecord& f = h.record;
    std::string label = "primitive " + std::to_string(f.primitive_id) + ": ";
    if (!f.covered) label += "not covered (helper lane)";
    else if (f.discarded) label += "discarded";
    else if (!f.depth_passed) label += "failed depth";
    else label += "written";
    if (h.winner) label += "  <- final";
    label += "##" + std::to_string(index);
    if (h.winner) ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 220, 0, 255));
    const bool open = ImGui::TreeNodeEx(label.c_str(), h.winner ? ImGuiTreeNodeFlags_DefaultOpen : 0);
    if (h.winner) ImGui::PopStyleColor();
    if (!open) return;
    if (f.depth_tested) {
        ImGui::Text("depth %.7g vs stored %.7g: %s", double(f.depth), double(f.depth_before),
                    f.depth_passed ? "passed" : "failed");
    }
    if (h.patch) {
        ImGui::Text("patch %u: edges %s, inside %s", h.patch->index, numbers(h.patch->edges).c_str(),
                    numbers(h.patch->inside).c_str());
    }
    values_table("input", f.input);
    values_table("values", f.values);
    values_table("output", f.output);
    for (const pipeline::BlendRecord& b : f.blends) {
        ImGui::Text("blend %s: %s over %s -> %s", b.enabled ? "on" : "off", numbers(b.source).c_str(),
                    numbers(b.destination).c_str(), numbers(b.result).c_str());
    }
    for (const scene::TexelRead& t : h.texels) {
        ImGui::Text("read %s (%d, %d) = %s", t.texture.c_str(), t.x, t.y, numbers(t.value).c_str());
    }
    ImGui::TreePop();
}

}  // namespace

void history_panel(const scene::PixelHistory& history) {
    ImGui::SetNextWindowPos(ImVec2(std::max(10.0f, ImGui::GetIO().DisplaySize.x - 430.0f), 10.0f), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowSize(ImVec2(420.0f, ImGui::GetIO().DisplaySize.y * 0.6f), ImGuiCond_FirstUseEver);
    ImGui::SetNextWindowBgAlpha(0.85f);
    ImGui::Begin("Pixel history");
    ImGui::Text("pixel (%d, %d): bytes %s", history.x, history.y, numbers(history.final_value).c_str());
    int index = 0;
    for (const scene::HistoryPass& p : history.passes) {
        const std::string title = p.name + " at (" + std::to_string(p.x) + ", " + std::to_string(p.y) + ")" +
                                  (p.captured ? "" : ", not captured");
        if (!ImGui::CollapsingHeader(title.c_str(), p.name == "scene" ? ImGuiTreeNodeFlags_DefaultOpen : 0)) continue;
        for (const scene::HistoryDraw& d : p.draws) {
            if (d.fragments.empty()) continue;
            ImGui::TextUnformatted(d.shader.c_str());
            ImGui::Indent();
            for (const scene::HistoryFragment& f : d.fragments) fragment_node(f, index++);
            ImGui::Unindent();
        }
        for (const scene::TargetValue& t : p.targets) {
            ImGui::Text("after: %s = %s", t.name.c_str(), numbers(t.value).c_str());
        }
    }
    ImGui::End();
}

void draw_marker(raster::Surface& image, int x, int y) {
    const auto put = [&](int px, int py, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
        if (px < 0 || py < 0 || px >= image.width() || py >= image.height()) return;
        std::byte* t = image.texel_address(px, py);
        t[0] = std::byte(r);
        t[1] = std::byte(g);
        t[2] = std::byte(b);
        t[3] = std::byte(255);
    };
    for (int d = 3; d <= 9; ++d) {
        for (int side = -1; side <= 1; side += 2) {
            for (int rim = -1; rim <= 1; rim += 2) {  // black on both sides of each arm
                put(x + side * d, y + rim, 0, 0, 0);
                put(x + rim, y + side * d, 0, 0, 0);
            }
            put(x + side * d, y, 255, 220, 0);
            put(x, y + side * d, 255, 220, 0);
        }
    }
}

}  // namespace tessera::apps
