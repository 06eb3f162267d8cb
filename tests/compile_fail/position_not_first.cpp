// A vertex stage whose output does not start with SV_Position.
// expect-error: Tessera: the vertex stage's output goes to the rasterizer, so its first member must be the clip-space position SV_Position as a glm::vec4
#include "common.hpp"

struct Out {
    glm::vec2 uv;
    glm::vec4 position;
};

struct Shader {
    Out vertex(const compile_fail::Vertex& v) const { return {v.uv, v.position}; }
    glm::vec4 pixel(const Out&) const { return glm::vec4(1.0f); }
};

int main() { compile_fail::draw(Shader{}); }
