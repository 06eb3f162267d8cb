// A shader without a vertex stage.
// expect-error: Tessera: the shader has no vertex stage
#include "common.hpp"

struct Shader {
    glm::vec4 pixel(const compile_fail::Vertex&) const { return glm::vec4(1.0f); }
};

int main() { compile_fail::draw(Shader{}); }
