// A vertex stage whose output goes to the rasterizer but has an int member: the rasterizer
// interpolates its outputs as an array of floats.
// expect-error: Tessera: the vertex stage's output must be a struct of floats
#include "common.hpp"

struct Out {
    glm::vec4 position;
    int material;  // not interpolable
    glm::vec2 uv;
};

struct Shader {
    Out vertex(const compile_fail::Vertex& v) const { return {v.position, 0, v.uv}; }
    glm::vec4 pixel(const Out&) const { return glm::vec4(1.0f); }
};

int main() { compile_fail::draw(Shader{}); }
