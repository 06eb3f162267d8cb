// A vertex stage for another vertex type than the draw's.
// expect-error: Tessera: the shader's vertex stage cannot be called as `vertex(const Vertex&) const` with the draw's vertex type
#include "common.hpp"

struct OtherVertex {
    glm::vec3 position;
};

struct Shader {
    compile_fail::Vertex vertex(const OtherVertex& v) const { return {glm::vec4(v.position, 1.0f), {}}; }
    glm::vec4 pixel(const compile_fail::Vertex&) const { return glm::vec4(1.0f); }
};

int main() { compile_fail::draw(Shader{}); }
