#include "scene/pixel_history.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "pipeline/tessellator.hpp"
#include "raster/surface.hpp"
#include "scene/lights.hpp"
#include "shaders_cpp/blur_shader.hpp"

namespace tessera::scene {

void FrameCapture::begin_pass(const char* name) {
    Pass pass;
    pass.name = name;
    const bool shadow = pass.name == "shadow";
    pass.captured = shadow ? shadow_texel.has_value() : frame_passes;
    pass.x = shadow && shadow_texel ? shadow_texel->x : x;
    pass.y = shadow && shadow_texel ? shadow_texel->y : y;
    pixel.x = pass.x;
    pixel.y = pass.y;
    pixel.enabled = pass.captured;
    pass.first = pixel.draws.size();
    passes.push_back(std::move(pass));
}

void FrameCapture::end_pass() {
    passes.back().end = pixel.draws.size();
    pixel.enabled = false;
}

namespace {

/// The frame's name for one of its targets.
std::string target_name(const FrameRenderer& frame, const raster::Surface* s) {
    if (s == &frame.shadow_map()) return "shadow map";
    if (s == &frame.depth_buffer()) return "depth buffer";
    if (s == &frame.depth_texture()) return "depth texture";
    if (s == &frame.scene_texture()) return "scene texture";
    if (s == &frame.horizontal_blur()) return "horizontal blur";
    if (s == &frame.vertical_blur()) return "vertical blur";
    if (s == &frame.back_buffer()) return "back buffer";
    return "target";
}

glm::vec4 value_at(const raster::Surface& s, int x, int y) {
    return s.format() == raster::Format::D32_FLOAT ? glm::vec4(s.load_depth(x, y), 0.0f, 0.0f, 0.0f) : s.load(x, y);
}

const pipeline::NamedValue* find_member(const pipeline::FragmentRecord& f, std::string_view name) {
    for (const pipeline::NamedValue& v : f.input)
        if (v.name == name) return &v;
    return nullptr;
}

/// The texel a point, clamp sampler reads at uv of a width x height texture.
glm::ivec2 point_clamp_texel(glm::vec2 uv, int width, int height) {
    const auto texel = [](float u, int n) {
        const float t = std::floor(u * float(n));
        return int(std::clamp(t, 0.0f, float(n - 1)));
    };
    return {texel(uv.x, width), texel(uv.y, height)};
}

void add_read(HistoryFragment& f, const FrameRenderer& frame, const raster::Surface& texture, glm::vec2 uv) {
    const glm::ivec2 t = point_clamp_texel(uv, texture.width(), texture.height());
    f.texels.push_back({target_name(frame, &texture), t.x, t.y, value_at(texture, t.x, t.y)});
}

/// The shadow-map texel a light-clip position looks up (ShadowMap::lit), if it lies on the map.
std::optional<glm::ivec2> shadow_lookup(const pipeline::FragmentRecord& f) {
    const pipeline::NamedValue* light = find_member(f, "light_view_position");
    if (!light || light->values.size() != 4) return std::nullopt;
    const glm::vec4 clip(light->values[0], light->values[1], light->values[2], light->values[3]);
    const glm::vec3 ndc = glm::vec3(clip) / clip.w;
    const glm::vec2 st(ndc.x * 0.5f + 0.5f, -ndc.y * 0.5f + 0.5f);
    if (!(st.x >= 0.0f && st.x <= 1.0f && st.y >= 0.0f && st.y <= 1.0f && ndc.z >= 0.0f && ndc.z <= 1.0f)) {
        return std::nullopt;
    }
    return point_clamp_texel(st, shadow_map_size, shadow_map_size);
}

/// The texels the full-screen passes' pixel stages read (point, clamp samplers at their taps;
/// the blur reads its taps only where the centre's depth is not below its threshold).
void texels_read(HistoryFragment& f, std::string_view shader, const FrameRenderer& frame, const FrameSettings& settings) {
    const pipeline::NamedValue* tex = find_member(f.record, "tex");
    if (!tex || !f.record.shaded) return;
    const auto uv = [&](int i) { return glm::vec2(tex->values[std::size_t(2 * i)], tex->values[std::size_t(2 * i + 1)]); };
    if (shader == "TextureShader") {
        add_read(f, frame, settings.depth_of_field ? frame.vertical_blur() : frame.scene_texture(), uv(0));
        return;
    }
    const bool horizontal = shader == "HorizontalBlurShader";
    if (!horizontal && shader != "VerticalBlurShader") return;
    const raster::Surface& colour = horizontal ? frame.scene_texture() : frame.horizontal_blur();
    add_read(f, frame, frame.depth_texture(), uv(shaders::blur_radius));
    const float depth = f.texels.back().value.x;
    if (depth < shaders::BlurShader<shaders::BlurDirection::Horizontal>{}.depth_threshold) {
        add_read(f, frame, colour, uv(shaders::blur_radius));
        return;
    }
    for (int k = 0; k < shaders::blur_taps; ++k) add_read(f, frame, colour, uv(k));
}

/// Screen position (pixels) and depth of a clip-space point in a width x height viewport.
glm::vec3 to_screen(const glm::vec4& clip, int width, int height) {
    const glm::vec3 ndc = glm::vec3(clip) / clip.w;
    return {(ndc.x * 0.5f + 0.5f) * float(width), (0.5f - ndc.y * 0.5f) * float(height), ndc.z};
}

/// The patch behind a terrain fragment: its factors and, among its triangles, the one that holds
/// the pixel's centre at the depth closest to the fragment's.
TerrainPatch terrain_patch(const shaders::TerrainTessellation& terrain, const Mesh& mesh, const pipeline::FragmentRecord& f,
                           int px, int py, int width, int height) {
    TerrainPatch patch;
    patch.index = f.primitive_id;
    shaders::TerrainTessellation::InputPatch in;
    for (int i = 0; i < 4; ++i) {
        const std::size_t index = std::size_t(f.primitive_id) * 4 + std::size_t(i);
        if (index >= mesh.indices.size()) return patch;
        in[std::size_t(i)] = terrain.vertex(mesh.vertices[mesh.indices[index]]);
    }
    const shaders::TessellationFactors factors = terrain.patch_constants(in);
    std::copy(std::begin(factors.edges), std::end(factors.edges), patch.edges);
    std::copy(std::begin(factors.inside), std::end(factors.inside), patch.inside);
    const pipeline::TessellatorOutput t =
        pipeline::tessellate(terrain.tessellation_domain, terrain.partitioning, terrain.output_topology,
                             std::span<const float>(factors.edges), std::span<const float>(factors.inside));
    shaders::TerrainTessellation::OutputPatch out;
    for (int i = 0; i < 4; ++i) out[std::size_t(i)] = terrain.hull(in, i);
    std::vector<glm::vec3> screen;
    for (const glm::vec3& p : t.points) screen.push_back(to_screen(terrain.surface_point(glm::vec2(p), out).clip, width, height));
    const glm::vec2 centre(float(px) + 0.5f, float(py) + 0.5f);
    float best = std::numeric_limits<float>::infinity();
    for (std::size_t i = 0; i + 3 <= t.indices.size(); i += 3) {
        const glm::vec3 a = screen[t.indices[i]], b = screen[t.indices[i + 1]], c = screen[t.indices[i + 2]];
        const float area = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
        if (area == 0.0f) continue;
        const float w1 = ((centre.x - a.x) * (c.y - a.y) - (centre.y - a.y) * (c.x - a.x)) / area;
        const float w2 = ((b.x - a.x) * (centre.y - a.y) - (b.y - a.y) * (centre.x - a.x)) / area;
        const float w0 = 1.0f - w1 - w2;
        constexpr float edge = -1e-4f;  // the pixel's centre on a shared edge belongs to either
        if (w0 < edge || w1 < edge || w2 < edge) continue;
        const float error = std::abs(w0 * a.z + w1 * b.z + w2 * c.z - f.depth);
        if (error < best) {
            best = error;
            patch.found = true;
            for (int k = 0; k < 3; ++k) patch.domain[k] = glm::vec2(t.points[t.indices[i + std::size_t(k)]]);
        }
    }
    return patch;
}

bool is_terrain(std::string_view shader) {
    return shader == "TessellationQuadShader" || shader.starts_with("DepthShader");
}

/// The history of one captured pass.
HistoryPass history_pass(const FrameCapture& capture, const FrameCapture::Pass& p, const FrameRenderer& frame,
                         const FrameSettings& settings) {
    HistoryPass pass;
    pass.name = p.name;
    pass.x = p.x;
    pass.y = p.y;
    pass.captured = p.captured;
    const bool shadow = p.name == "shadow";
    shaders::TerrainTessellation terrain = frame.terrain_shader(settings);
    if (shadow) terrain.matrices = {glm::mat4(1.0f), light_view(DirectionalLight{}), light_projection()};
    const int width = shadow ? shadow_map_size : settings.width, height = shadow ? shadow_map_size : settings.height;
    std::vector<const raster::Surface*> targets;
    HistoryFragment* winner = nullptr;
    for (std::size_t d = p.first; d < p.end; ++d) {
        const pipeline::DrawRecord& record = capture.pixel.draws[d];
        for (const raster::Surface* s : record.targets.color)
            if (s && std::find(targets.begin(), targets.end(), s) == targets.end()) targets.push_back(s);
        if (record.targets.depth && std::find(targets.begin(), targets.end(), record.targets.depth) == targets.end())
            targets.push_back(record.targets.depth);
        HistoryDraw draw{record.shader, {}};
        for (const pipeline::FragmentRecord& f : record.fragments) {
            HistoryFragment h{f, std::nullopt, {}, false};
            if (is_terrain(record.shader) && f.covered) {
                h.patch = terrain_patch(terrain, frame.terrain_mesh(), f, p.x, p.y, width, height);
            }
            texels_read(h, record.shader, frame, settings);
            if (settings.shadows && f.shaded) {
                if (const auto texel = shadow_lookup(f)) {
                    h.texels.push_back({"shadow map", texel->x, texel->y, value_at(frame.shadow_map(), texel->x, texel->y)});
                }
            }
            draw.fragments.push_back(std::move(h));
        }
        pass.draws.push_back(std::move(draw));
    }
    for (HistoryDraw& draw : pass.draws)
        for (HistoryFragment& f : draw.fragments)
            if (f.record.wrote()) winner = &f;
    if (winner) winner->winner = true;
    for (const raster::Surface* s : targets) {
        pass.targets.push_back({target_name(frame, s), std::string(raster::format_name(s->format())), value_at(*s, p.x, p.y)});
    }
    return pass;
}

/// The shadow-map texel that the scene pass's last writer looked up, if any.
std::optional<glm::ivec2> scene_shadow_texel(const FrameCapture& capture) {
    for (const FrameCapture::Pass& p : capture.passes) {
        if (p.name != "scene") continue;
        std::optional<glm::ivec2> texel;
        for (std::size_t d = p.first; d < p.end; ++d)
            for (const pipeline::FragmentRecord& f : capture.pixel.draws[d].fragments)
                if (f.wrote()) texel = f.shaded ? shadow_lookup(f) : std::nullopt;
        return texel;
    }
    return std::nullopt;
}

/// Sets and clears a FrameRenderer's capture.
struct CaptureScope {
    FrameRenderer& frame;
    CaptureScope(FrameRenderer& f, FrameCapture& c) : frame(f) { frame.set_capture(&c); }
    ~CaptureScope() { frame.set_capture(nullptr); }
    CaptureScope(const CaptureScope&) = delete;
    CaptureScope& operator=(const CaptureScope&) = delete;
};

}  // namespace

PixelHistory inspect_pixel(FrameRenderer& renderer, const FrameSettings& settings, int x, int y) {
    settings.validate();
    if (x < 0 || x >= settings.width || y < 0 || y >= settings.height) {
        throw std::invalid_argument("the pixel " + std::to_string(x) + "," + std::to_string(y) +
                                    " is outside the frame of " + std::to_string(settings.width) + " x " +
                                    std::to_string(settings.height) + " (x in 0 .. " +
                                    std::to_string(settings.width - 1) + ", y in 0 .. " +
                                    std::to_string(settings.height - 1) + ")");
    }
    FrameCapture capture;
    capture.x = x;
    capture.y = y;
    {
        const CaptureScope scope(renderer, capture);
        renderer.render(settings);
    }
    // The shadow pass comes first, so its texel is known only now: a second frame captures it.
    FrameCapture shadow;
    if (settings.shadows) {
        shadow.shadow_texel = scene_shadow_texel(capture);
        if (shadow.shadow_texel) {
            shadow.frame_passes = false;
            const CaptureScope scope(renderer, shadow);
            renderer.render(settings);
        }
    }
    PixelHistory history;
    history.x = x;
    history.y = y;
    history.width = settings.width;
    history.height = settings.height;
    for (const FrameCapture::Pass& p : capture.passes) {
        const bool from_shadow = p.name == "shadow" && shadow.shadow_texel;
        history.passes.push_back(from_shadow ? history_pass(shadow, shadow.passes.front(), renderer, settings)
                                             : history_pass(capture, p, renderer, settings));
    }
    const raster::Surface& back = renderer.back_buffer();
    const std::byte* texel = back.texel_address(x, y);
    for (int c = 0; c < 4; ++c) history.final_value[c] = float(std::to_integer<unsigned>(texel[c]));
    return history;
}

}  // namespace tessera::scene
