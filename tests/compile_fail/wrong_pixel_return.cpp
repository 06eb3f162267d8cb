// A pixel stage returning glm::vec3: colours are glm::vec4, PixelOutput<N> or optional of them.
// expect-error: Tessera: the pixel stage must return glm::vec4, PixelOutput<N> with N from 1 to 8, or std::optional of either
#include "common.hpp"

struct Shader {
    compile_fail::Vertex vertex(const compile_fail::Vertex& v) const { return v; }
    glm::vec3 pixel(const compile_fail::Vertex&) const { return glm::vec3(1.0f); }
};

int main() { compile_fail::draw(Shader{}); }
