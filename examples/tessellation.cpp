// Example 2: a tessellated patch with a custom hull and domain shader. Writes a 256 x 256 PNG:
//
//     example_tessellation patch.png
//
// One bicubic Bezier patch of 16 control points, drawn as a 16-point patch list. The hull shader
// picks tessellation factors from how long each edge is on screen (fractional-odd partitioning,
// so they need not be integers); the fixed-function tessellator makes the domain points; the
// domain shader evaluates the surface and its normal there. A second, wireframe draw of the
// same patch shows the triangles the tessellator made.
#include <algorithm>
#include <array>
#include <span>

#include "example_common.hpp"
#include "pipeline/hlsl.hpp"
#include "pipeline/stages.hpp"

using namespace tessera;
using namespace tessera::pipeline::hlsl;

namespace {

struct ControlPoint {
    glm::vec3 position;  ///< world space
};

struct BezierPatchShader {
    // The tessellation declaration, HLSL's [domain], [partitioning], [outputtopology] and
    // [outputcontrolpoints] attributes plus the patch list's control-point count.
    static constexpr int input_control_points = 16;
    static constexpr int output_control_points = 16;
    static constexpr pipeline::Domain tessellation_domain = pipeline::Domain::Quad;
    static constexpr pipeline::Partitioning partitioning = pipeline::Partitioning::FractionalOdd;
    static constexpr pipeline::OutputTopology output_topology = pipeline::OutputTopology::TriangleCCW;
    using Patch = pipeline::InputPatch<ControlPoint, 16>;

    glm::mat4 view_projection{1.0f};
    float pixels_per_segment = 12.0f;  ///< the hull's target: one triangle edge per this many pixels
    bool wireframe_pass = false;       ///< the second draw outputs a flat translucent colour

    /// SV_TessFactor (edges, in D3D11's order u = 0, v = 0, u = 1, v = 1) and SV_InsideTessFactor.
    struct Factors {
        float edges[4];
        float inside[2];
    };
    struct PixelIn {
        glm::vec4 position;  ///< SV_Position
        glm::vec3 normal;
        float height;
    };

    // Vertex shader: runs on each control point; nothing to do here.
    ControlPoint vertex(const ControlPoint& in) const { return in; }

    // Hull shader, once per output control point: passes the patch through.
    ControlPoint hull(const Patch& patch, int control_point_id) const { return patch[std::size_t(control_point_id)]; }

    // Hull shader's patch-constant function, once per patch: an edge's factor is its length on
    // screen (between its two corners) over pixels_per_segment. A factor <= 0 would cull the patch.
    Factors patch_constants(const Patch& patch) const {
        const auto screen = [&](int i) {
            const glm::vec4 clip = view_projection * glm::vec4(patch[std::size_t(i)].position, 1.0f);
            return glm::vec2(clip) / clip.w * glm::vec2(examples::width, examples::height) * 0.5f;
        };
        const auto factor = [&](int a, int b) {
            return clamp(length(screen(a) - screen(b)) / pixels_per_segment, 1.0f, 32.0f);
        };
        // Corners: 0 (u 0, v 0), 3 (u 1, v 0), 12 (u 0, v 1), 15 (u 1, v 1).
        Factors f{{factor(0, 12), factor(0, 3), factor(3, 15), factor(12, 15)}, {}};
        f.inside[0] = max(f.edges[1], f.edges[3]);  // along u
        f.inside[1] = max(f.edges[0], f.edges[2]);  // along v
        return f;
    }

    // Domain shader, once per tessellated point: the Bezier surface at SV_DomainLocation (u, v),
    // control point (i, j) at index 4 j + i, and its normal from the two tangents.
    PixelIn domain(const Factors&, glm::vec2 uv, const pipeline::OutputPatch<ControlPoint, 16>& patch) const {
        const auto bernstein = [](float t) {
            const float s = 1.0f - t;
            return std::array<float, 4>{s * s * s, 3.0f * t * s * s, 3.0f * t * t * s, t * t * t};
        };
        const auto derivative = [](float t) {
            const float s = 1.0f - t;
            return std::array<float, 4>{-3.0f * s * s, 3.0f * s * s - 6.0f * t * s, 6.0f * t * s - 3.0f * t * t,
                                        3.0f * t * t};
        };
        const auto bu = bernstein(uv.x), bv = bernstein(uv.y), du = derivative(uv.x), dv = derivative(uv.y);
        glm::vec3 p(0.0f), dp_du(0.0f), dp_dv(0.0f);
        for (int j = 0; j < 4; ++j) {
            for (int i = 0; i < 4; ++i) {
                const glm::vec3 c = patch[std::size_t(4 * j + i)].position;
                p += bu[std::size_t(i)] * bv[std::size_t(j)] * c;
                dp_du += du[std::size_t(i)] * bv[std::size_t(j)] * c;
                dp_dv += bu[std::size_t(i)] * dv[std::size_t(j)] * c;
            }
        }
        // Left-handed: cross(dP/dv, dP/du) points up (+y) where u runs along +x and v along +z.
        return {view_projection * glm::vec4(p, 1.0f), normalize(cross(dp_dv, dp_du)), p.y};
    }

    // Pixel shader: colour by height, Lambert lighting; the underside (SV_IsFrontFace false) in
    // blue. The wireframe pass draws its lines translucent dark.
    glm::vec4 pixel(const PixelIn& in, const pipeline::PixelContext<PixelIn>& quad) const {
        if (wireframe_pass) return {0.05f, 0.05f, 0.1f, 0.5f};
        const glm::vec3 n = quad.is_front_face() ? normalize(in.normal) : -normalize(in.normal);
        const float diffuse = saturate(dot(n, normalize(glm::vec3(-0.8f, 0.6f, -0.3f))));
        const glm::vec3 albedo = quad.is_front_face() ? lerp(glm::vec3(0.2f, 0.6f, 0.3f), glm::vec3(0.95f, 0.85f, 0.6f),
                                                             saturate(in.height * 1.5f))
                                                      : glm::vec3(0.3f, 0.4f, 0.9f);
        return {albedo * (0.25f + 0.75f * diffuse), 1.0f};
    }
};

/// The 4 x 4 control points over x, z in [-1.5, 1.5], with a hill and a dip in the middle.
std::array<ControlPoint, 16> control_points() {
    constexpr float heights[4][4] = {{0.0f, 0.3f, 0.3f, 0.0f}, {0.2f, 3.0f, -1.2f, 0.2f},
                                     {0.2f, -1.2f, 2.4f, 0.2f}, {0.0f, 0.3f, 0.3f, 0.0f}};
    std::array<ControlPoint, 16> points{};
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) points[std::size_t(4 * j + i)] = {{float(i) - 1.5f, heights[j][i], float(j) - 1.5f}};
    return points;
}

}  // namespace

int main(int argc, char** argv) {
    return examples::run(argc, argv, {0.92f, 0.94f, 0.97f, 1.0f}, [](examples::Targets& targets) {
        const std::array<ControlPoint, 16> points = control_points();
        BezierPatchShader shader;
        shader.view_projection = examples::view_projection({1.6f, 3.0f, -5.2f}, {0.0f, 0.3f, 0.0f});

        pipeline::PipelineState state = examples::default_state();
        state.topology = pipeline::PrimitiveTopology::patch_list(16);  // D3D11_..._16_CONTROL_POINT_PATCHLIST
        state.rasterizer.cull = raster::CullMode::None;                // both sides of the sheet
        pipeline::Renderer renderer;
        renderer.draw(shader, std::span<const ControlPoint>(points), state, targets.bind());

        // The same patch again as lines, blended over the shaded surface, without the depth test.
        shader.wireframe_pass = true;
        state.rasterizer.fill = raster::FillMode::Wireframe;
        state.depth.enable = false;
        state.blend = raster::BlendState::alpha();
        renderer.draw(shader, std::span<const ControlPoint>(points), state, targets.bind());
    });
}
