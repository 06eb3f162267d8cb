// A geometry stage whose stream vertex (the rasterizer's input) holds a pointer.
// expect-error: Tessera: the geometry stage's output vertex (its stream's vertex type) must be a struct of floats
#include <array>

#include "common.hpp"

using namespace compile_fail;

struct Out {
    glm::vec4 position;
    const float* texture;
};

struct Shader {
    static constexpr int max_vertex_count = 1;
    Vertex vertex(const Vertex& v) const { return v; }
    void geometry(const std::array<Vertex, 1>& p, pipeline::PointStream<Out>& out) const {
        out.Append({p[0].position, nullptr});
    }
};

int main() { draw(Shader{}); }
