// A pixel stage whose input is not the vertex stage's output: before the check this shader
// compiled and silently drew depth only.
// expect-error: Tessera: the pixel stage cannot be called as `pixel(const In&) const` or `pixel(const In&, const PixelContext<In>&) const`
#include "common.hpp"

struct Other {
    glm::vec4 position;
};

struct Shader {
    compile_fail::Vertex vertex(const compile_fail::Vertex& v) const { return v; }
    glm::vec4 pixel(const Other&) const { return glm::vec4(1.0f); }
};

int main() { compile_fail::draw(Shader{}); }
