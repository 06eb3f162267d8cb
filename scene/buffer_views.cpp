#include "scene/buffer_views.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "pipeline/pipeline.hpp"
#include "scene/snowfield.hpp"
#include "scene/surface_image.hpp"

namespace tessera::scene {

namespace {

constexpr std::array<std::string_view, 12> names{"frame",  "shadow-map", "depth",    "scene",   "horizontal-blur",
                                                  "normal", "tangent",    "binormal", "n-dot-l", "shadow",
                                                  "tessellation", "wireframe"};

/// The terrain drawn with one of its pixel stage's intermediate values as the colour.
struct TerrainDiagnostic : shaders::TessellationQuadShader {
    static constexpr const char* name = "TerrainDiagnostic";
    BufferView view = BufferView::Normal;
    std::span<const float> factors;  ///< per patch, for the heat map

    glm::vec4 pixel(const PixelIn& in, const pipeline::PixelContext<PixelIn>& quad) const {
        const auto direction = [](glm::vec3 v) { return glm::vec4(v * 0.5f + 0.5f, 1.0f); };
        switch (view) {
        case BufferView::Tangent: return direction(in.tangent);
        case BufferView::Binormal: return direction(in.binormal);
        case BufferView::Tessellation: {
            // log2 of the factor over 1 .. 64: blue, through green, to red.
            const float t = std::clamp(std::log2(factors[quad.primitive_id()]) / 6.0f, 0.0f, 1.0f);
            return {std::clamp(2.0f * t - 1.0f, 0.0f, 1.0f), 1.0f - std::abs(2.0f * t - 1.0f),
                    std::clamp(1.0f - 2.0f * t, 0.0f, 1.0f), 1.0f};
        }
        case BufferView::Wireframe: return {1.0f, 0.9f, 0.0f, 1.0f};
        default: break;
        }
        const Terms terms = TessellationQuadShader::terms(in, quad);
        if (view == BufferView::NDotL) return {glm::vec3(terms.n_dot_l), 1.0f};
        if (view == BufferView::Shadow) return {glm::vec3(terms.shadow), 1.0f};
        return direction(terms.normal);
    }
};

/// Each patch's largest tessellation factor under the terrain shader's constants.
std::vector<float> patch_factors(const shaders::TerrainTessellation& terrain, const Mesh& mesh) {
    std::vector<float> factors(mesh.indices.size() / 4);
    for (std::size_t p = 0; p < factors.size(); ++p) {
        shaders::TerrainTessellation::InputPatch in;
        for (std::size_t i = 0; i < 4; ++i) in[i] = terrain.vertex(mesh.vertices[mesh.indices[p * 4 + i]]);
        const shaders::TessellationFactors f = terrain.patch_constants(in);
        factors[p] = std::max({f.edges[0], f.edges[1], f.edges[2], f.edges[3], f.inside[0], f.inside[1], 1.0f});
    }
    return factors;
}

/// Draws the terrain with a diagnostic colour into `colour`, depth-tested against a buffer of its
/// own; wireframe: its edges, tested against the scene pass's depth, where nothing hides them.
void draw_terrain(FrameRenderer& frame, const TerrainDiagnostic& shader, raster::Surface& colour, bool wireframe) {
    raster::Surface depth(colour.width(), colour.height(), raster::Format::D32_FLOAT);
    if (wireframe) depth = frame.depth_buffer();
    else depth.clear(glm::vec4(1.0f));
    pipeline::RenderTargets targets;
    targets.color[0] = &colour;
    targets.depth = &depth;
    pipeline::PipelineState state;
    state.topology = pipeline::PrimitiveTopology::patch_list(shaders::TerrainTessellation::input_control_points);
    state.viewport = pipeline::full_viewport(colour.width(), colour.height());
    state.rasterizer.cull = raster::CullMode::Back;
    const Mesh& mesh = frame.terrain_mesh();
    const std::span<const std::uint32_t> indices(mesh.indices);
    const auto draw = [&](const pipeline::PipelineState& s) {
        frame.renderer().draw(shader, std::span<const MeshVertex>(mesh.vertices), pipeline::IndexBuffer{indices},
                              pipeline::DrawArgs{std::uint32_t(indices.size()), 0, 0}, s, targets);
    };
    if (!wireframe) return draw(state);
    state.rasterizer.fill = raster::FillMode::Wireframe;
    state.depth.func = raster::Comparison::LessEqual;
    state.depth.write = false;
    draw(state);
}

Image8 rgba(const Image8& image) {
    if (image.channels == 4) return image;
    Image8 out{image.width, image.height, 4, {}};
    out.pixels.reserve(std::size_t(image.width) * std::size_t(image.height) * 4);
    for (std::size_t i = 0; i < image.pixels.size(); i += std::size_t(image.channels)) {
        for (int c = 0; c < 3; ++c) out.pixels.push_back(image.pixels[i + std::size_t(c % image.channels)]);
        out.pixels.push_back(255);
    }
    return out;
}

}  // namespace

std::span<const std::string_view> buffer_view_names() { return names; }

std::optional<BufferView> parse_buffer_view(std::string_view name) {
    for (std::size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return BufferView(i);
    return std::nullopt;
}

std::string_view buffer_view_name(BufferView view) { return names[std::size_t(view)]; }

Image8 depth_image(const raster::Surface& depth) {
    const auto at = [&](int x, int y) {
        return depth.format() == raster::Format::D32_FLOAT ? depth.load_depth(x, y) : depth.load(x, y).x;
    };
    float lo = 1.0f, hi = 0.0f;
    for (int y = 0; y < depth.height(); ++y)
        for (int x = 0; x < depth.width(); ++x) {
            const float v = at(x, y);
            if (v < 1.0f) {
                lo = std::min(lo, v);
                hi = std::max(hi, v);
            }
        }
    Image8 out{depth.width(), depth.height(), 4, {}};
    out.pixels.resize(std::size_t(depth.width()) * std::size_t(depth.height()) * 4);
    const float range = hi > lo ? hi - lo : 1.0f;
    for (int y = 0; y < depth.height(); ++y)
        for (int x = 0; x < depth.width(); ++x) {
            const float v = at(x, y);
            const float grey = v < 1.0f ? 1.0f - 0.9f * (v - lo) / range : 0.0f;
            std::uint8_t* p = &out.pixels[(std::size_t(y) * std::size_t(depth.width()) + std::size_t(x)) * 4];
            p[0] = p[1] = p[2] = std::uint8_t(std::lround(std::clamp(grey, 0.0f, 1.0f) * 255.0f));
            p[3] = 255;
        }
    return out;
}

Image8 render_view(FrameRenderer& renderer, const FrameSettings& settings, BufferView view) {
    if ((view == BufferView::Depth || view == BufferView::HorizontalBlur) && !settings.depth_of_field) {
        throw std::invalid_argument("the view " + std::string(buffer_view_name(view)) +
                                    " is a target of the depth-of-field passes, which --no-dof skips");
    }
    const raster::Surface& frame = renderer.render(settings);
    switch (view) {
    case BufferView::Frame: return to_image(frame, 4);
    case BufferView::ShadowMap: return depth_image(renderer.shadow_map());
    case BufferView::Depth: return depth_image(renderer.depth_texture());
    case BufferView::Scene: return to_image(renderer.scene_texture(), 4);
    case BufferView::HorizontalBlur: return to_image(renderer.horizontal_blur(), 4);
    default: break;
    }
    TerrainDiagnostic shader;
    static_cast<shaders::TessellationQuadShader&>(shader) = renderer.terrain_shader(settings);
    shader.view = view;
    const std::vector<float> factors = patch_factors(shader, renderer.terrain_mesh());
    shader.factors = factors;
    raster::Surface colour(settings.width, settings.height, render_texture_format);
    if (view == BufferView::Wireframe) {
        // The lit frame, then the terrain's visible edges over it.
        Image8 lit = rgba(to_image(frame, 4));
        colour.clear(glm::vec4(0.0f));
        draw_terrain(renderer, shader, colour, true);
        const Image8 lines = to_image(colour, 4);
        for (std::size_t i = 0; i < lit.pixels.size(); i += 4)
            if (lines.pixels[i + 3] != 0)
                for (std::size_t c = 0; c < 3; ++c) lit.pixels[i + c] = lines.pixels[i + c];
        return lit;
    }
    colour.clear(glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    draw_terrain(renderer, shader, colour, false);
    return to_image(colour, 4);
}

}  // namespace tessera::scene
