// Example 1: a textured, lit cube. Writes a 256 x 256 PNG:
//
//     example_cube cube.png
//
// Shows the two stages every shader has. A shader is a plain struct: its members are the
// constant buffers and the bound textures and samplers; `vertex` is the vertex shader (one call
// per distinct vertex) and `pixel` the pixel shader (one call per covered pixel). Renderer::draw
// finds the stages by their signatures; there is nothing to register or compile.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/mat3x3.hpp>

#include "example_common.hpp"
#include "pipeline/hlsl.hpp"
#include "pipeline/texture.hpp"
#include "scene/meshes.hpp"

using namespace tessera;
using namespace tessera::pipeline::hlsl;  // dot, normalize, saturate, pow, lerp, ... as in HLSL

namespace {

struct LitTextureShader {
    // The constant buffer, set by the application before the draw (read-only during it).
    glm::mat4 world{1.0f};
    glm::mat4 view_projection{1.0f};
    glm::vec3 eye{0.0f};                   ///< camera position, world space
    glm::vec3 to_light{0.0f, 1.0f, 0.0f};  ///< direction towards the light, world space
    // Texture2D and SamplerState: a view borrows the texture, which must outlive the draw.
    pipeline::TextureView texture;
    pipeline::SamplerState sampler;

    // The vertex shader's output and the pixel shader's input. It must be trivially copyable
    // floats with SV_Position (clip space, a glm::vec4) first; every other member is
    // interpolated perspective-correctly across the triangle.
    struct PixelIn {
        glm::vec4 position;  ///< SV_Position
        glm::vec3 world_position;
        glm::vec3 normal;
        glm::vec2 uv;
    };

    // Vertex shader: to world space for the lighting, to clip space for the rasterizer.
    PixelIn vertex(const scene::MeshVertex& in) const {
        const glm::vec4 p = world * glm::vec4(in.position, 1.0f);
        // The uv repeats twice across each face: the sampler's Wrap address mode at work.
        return {view_projection * p, glm::vec3(p), glm::mat3(world) * in.normal, in.tex * 2.0f};
    }

    // Pixel shader. The PixelContext gives what HLSL's pixel shaders get implicitly: ddx and
    // ddy across the 2 x 2 pixel quad (here for the texture's mip level), SV_IsFrontFace and
    // SV_PrimitiveID.
    glm::vec4 pixel(const PixelIn& in, const pipeline::PixelContext<PixelIn>& quad) const {
        const glm::vec4 albedo = texture.Sample(sampler, in.uv, quad.ddx(&PixelIn::uv), quad.ddy(&PixelIn::uv));
        // Blinn-Phong: ambient + Lambert diffuse + a white specular highlight.
        const glm::vec3 n = normalize(in.normal);
        const glm::vec3 l = normalize(to_light);
        const glm::vec3 h = normalize(l + normalize(eye - in.world_position));
        const float diffuse = saturate(dot(n, l));
        const float specular = diffuse > 0.0f ? pow(saturate(dot(n, h)), 16.0f) : 0.0f;
        const glm::vec3 colour = glm::vec3(albedo) * (0.2f + 0.8f * diffuse) + glm::vec3(0.6f * specular);
        return {colour, 1.0f};
    }
};

/// A 64 x 64 RGBA texture: orange and cream checks with a dark frame, made on the CPU.
pipeline::Texture2D checker_texture() {
    constexpr int size = 64;
    std::vector<std::uint8_t> pixels;
    for (int y = 0; y < size; ++y) {
        for (int x = 0; x < size; ++x) {
            const bool frame = x < 3 || y < 3 || x >= size - 3 || y >= size - 3;
            const bool check = ((x / 8) + (y / 8)) % 2 == 0;
            const std::array<std::uint8_t, 4> texel = frame ? std::array<std::uint8_t, 4>{40, 30, 60, 255}
                                                      : check ? std::array<std::uint8_t, 4>{235, 120, 30, 255}
                                                              : std::array<std::uint8_t, 4>{250, 240, 210, 255};
            pixels.insert(pixels.end(), texel.begin(), texel.end());
        }
    }
    pipeline::Texture2D texture(pixels, size, size, 4);
    texture.generate_mips();  // for trilinear filtering, as D3D11's GenerateMips
    return texture;
}

}  // namespace

int main(int argc, char** argv) {
    return examples::run(argc, argv, {0.10f, 0.12f, 0.18f, 1.0f}, [](examples::Targets& targets) {
        const scene::Mesh cube = scene::cube();  // edge 2, outward normals, faces clockwise from outside
        const pipeline::Texture2D texture = checker_texture();

        LitTextureShader shader;
        shader.world = glm::rotate(glm::rotate(glm::mat4(1.0f), glm::radians(30.0f), glm::vec3(0.0f, 1.0f, 0.0f)),
                                   glm::radians(20.0f), glm::vec3(1.0f, 0.0f, 0.0f));
        shader.eye = {2.4f, 3.2f, -4.2f};
        shader.view_projection = examples::view_projection(shader.eye, glm::vec3(0.0f));
        shader.to_light = {0.2f, 1.0f, -0.6f};
        shader.texture = texture;
        shader.sampler.filter = pipeline::Filter::Trilinear;
        shader.sampler.address_u = shader.sampler.address_v = pipeline::TextureAddressMode::Wrap;
        pipeline::validate(shader.sampler);  // throws std::invalid_argument for a bad sampler

        // One indexed draw of the cube's 12 triangles: DrawIndexed(36, 0, 0).
        pipeline::Renderer renderer;
        const std::span<const std::uint32_t> indices(cube.indices);
        renderer.draw(shader, std::span<const scene::MeshVertex>(cube.vertices), pipeline::IndexBuffer(indices),
                      pipeline::DrawArgs{std::uint32_t(indices.size()), 0, 0}, examples::default_state(),
                      targets.bind());
    });
}
