// Example 3: a geometry shader that grows fur out of a mesh's triangles. Writes a 256 x 256 PNG:
//
//     example_fur fur.png
//
// The vertex shader only moves the sphere's vertices to world space. The geometry shader takes
// each whole triangle (HLSL's `triangle` input), streams it out again as the skin, and then
// three strands rooted inside it, each a tapering strip of three triangles bent along a
// pseudo-random tangent and drooping under gravity: up to 18 vertices per input triangle
// ([maxvertexcount(18)]). Strips become triangle lists; RestartStrip starts the next one.
#include <array>
#include <cmath>
#include <cstdint>
#include <span>

#include "example_common.hpp"
#include "pipeline/hlsl.hpp"
#include "pipeline/stages.hpp"
#include "scene/meshes.hpp"

using namespace tessera;
using namespace tessera::pipeline::hlsl;

namespace {

struct FurShader {
    static constexpr int max_vertex_count = 3 + 3 * 5;  ///< the skin, then three 5-vertex strands

    glm::mat4 view_projection{1.0f};
    float strand_length = 0.45f;
    float strand_width = 0.035f;

    /// Vertex shader output, geometry shader input: world space, no SV_Position needed yet.
    struct WorldVertex {
        glm::vec3 position;
        glm::vec3 normal;
    };
    /// Geometry shader output: SV_Position first, as for any stage that feeds the rasterizer.
    struct PixelIn {
        glm::vec4 position;  ///< SV_Position
        glm::vec3 normal;
        float along;         ///< 0 at the skin and the strand's root, 1 at its tip
        float tint;          ///< per-strand brightness
    };

    WorldVertex vertex(const scene::MeshVertex& in) const { return {in.position, in.normal}; }

    void geometry(const std::array<WorldVertex, 3>& tri, pipeline::TriangleStream<PixelIn>& out) const {
        const auto emit = [&](glm::vec3 p, glm::vec3 n, float along, float tint) {
            out.Append({view_projection * glm::vec4(p, 1.0f), n, along, tint});
        };
        // The skin: the input triangle unchanged.
        for (const WorldVertex& v : tri) emit(v.position, v.normal, 0.0f, 0.6f);
        out.RestartStrip();

        // A seed from the triangle's position (quantised, so that it is the same in every build).
        const glm::vec3 centre = (tri[0].position + tri[1].position + tri[2].position) / 3.0f;
        std::uint32_t seed = std::uint32_t(std::lround(centre.x * 512.0f)) * 73856093u ^
                             std::uint32_t(std::lround(centre.y * 512.0f)) * 19349663u ^
                             std::uint32_t(std::lround(centre.z * 512.0f)) * 83492791u;
        const auto random = [&] {  // in [0, 1)
            seed = scene::xorshift32(seed | 1u);
            return float(seed >> 8) / 16777216.0f;
        };

        constexpr std::array<glm::vec3, 3> roots{glm::vec3(0.6f, 0.2f, 0.2f), glm::vec3(0.2f, 0.6f, 0.2f),
                                                 glm::vec3(0.2f, 0.2f, 0.6f)};  // barycentric
        for (const glm::vec3& b : roots) {
            const glm::vec3 root = b.x * tri[0].position + b.y * tri[1].position + b.z * tri[2].position;
            const glm::vec3 n = normalize(b.x * tri[0].normal + b.y * tri[1].normal + b.z * tri[2].normal);
            // A tangent at a random angle in the triangle's plane: the strand's lean and its width.
            const glm::vec3 e1 = normalize(tri[1].position - tri[0].position), e2 = normalize(cross(n, e1));
            const float angle = 6.2831853f * random();
            const glm::vec3 lean = std::cos(angle) * e1 + std::sin(angle) * e2;
            const glm::vec3 side = cross(n, lean) * strand_width;
            const float length = strand_length * (0.7f + 0.6f * random());
            const float tint = 0.75f + 0.5f * random();
            // The strand's spine at t in [0, 1]: out along the normal, leaning, drooping as t^2.
            const auto spine = [&](float t) {
                return root + length * (t * n + 0.35f * t * lean + 0.5f * t * t * glm::vec3(0.0f, -1.0f, 0.0f));
            };
            emit(root - side, n, 0.0f, tint);
            emit(root + side, n, 0.0f, tint);
            emit(spine(0.5f) - 0.6f * side, n, 0.5f, tint);
            emit(spine(0.5f) + 0.6f * side, n, 0.5f, tint);
            emit(spine(1.0f), n, 1.0f, tint);
            out.RestartStrip();
        }
    }

    // Pixel shader: dark at the roots, golden at the tips, lit by the surface normal (fur is
    // seen from both sides, so the lighting does not depend on which side faces the camera).
    glm::vec4 pixel(const PixelIn& in) const {
        const float diffuse = saturate(dot(normalize(in.normal), normalize(glm::vec3(-0.5f, 0.8f, -0.6f))));
        const glm::vec3 albedo = lerp(glm::vec3(0.25f, 0.13f, 0.05f), glm::vec3(0.98f, 0.78f, 0.42f), in.along);
        return {saturate(albedo * in.tint * (0.3f + 0.7f * diffuse)), 1.0f};
    }
};

}  // namespace

int main(int argc, char** argv) {
    return examples::run(argc, argv, {0.08f, 0.10f, 0.14f, 1.0f}, [](examples::Targets& targets) {
        const scene::Mesh sphere = scene::sphere();  // radius 1, 960 triangles
        FurShader shader;
        shader.view_projection = examples::view_projection({0.0f, 1.2f, -4.2f}, {0.0f, 0.0f, 0.0f});

        pipeline::PipelineState state = examples::default_state();
        state.rasterizer.cull = raster::CullMode::None;  // strands have no outside
        const std::span<const std::uint32_t> indices(sphere.indices);
        pipeline::Renderer renderer;
        const pipeline::DrawStats stats =
            renderer.draw(shader, std::span<const scene::MeshVertex>(sphere.vertices), pipeline::IndexBuffer(indices),
                          pipeline::DrawArgs{std::uint32_t(indices.size()), 0, 0}, state, targets.bind());
        std::printf("%llu triangles in, %llu out of the geometry shader\n",
                    (unsigned long long)stats.primitives, (unsigned long long)stats.geometry_out);
    });
}
