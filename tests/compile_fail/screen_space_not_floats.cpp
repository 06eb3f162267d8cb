// draw_screen_space with vertices that hold a bool.
// expect-error: Tessera: draw_screen_space's vertices must be a struct of floats
#include "common.hpp"

struct ScreenVertex {
    glm::vec4 position;
    bool selected;
    float weight;
};

struct Shader {
    glm::vec4 pixel(const ScreenVertex&) const { return glm::vec4(1.0f); }
};

int main() {
    tessera::pipeline::Renderer renderer;
    const ScreenVertex vertices[3]{};
    renderer.draw_screen_space(Shader{}, std::span<const ScreenVertex>(vertices), 3, tessera::pipeline::PipelineState{},
                               tessera::pipeline::RenderTargets{});
}
