// A geometry stage whose input is not the vertex stage's output.
// expect-error: Tessera: the geometry stage's input vertex type In must be the previous stage's output type
#include <array>

#include "common.hpp"

using namespace compile_fail;

struct Point {
    glm::vec3 position;
};

struct Shader {
    static constexpr int max_vertex_count = 1;
    Point vertex(const Vertex& v) const { return {glm::vec3(v.position)}; }
    void geometry(const std::array<Vertex, 1>& p, pipeline::PointStream<Vertex>& out) const { out.Append(p[0]); }
};

int main() { draw(Shader{}); }
