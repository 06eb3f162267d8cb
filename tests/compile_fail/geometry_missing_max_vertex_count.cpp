// A geometry stage without max_vertex_count: before the check it was silently skipped.
// expect-error: Tessera: the shader has a geometry stage but no `static constexpr int max_vertex_count`
#include <array>

#include "common.hpp"

using namespace compile_fail;

struct Shader {
    Vertex vertex(const Vertex& v) const { return v; }
    void geometry(const std::array<Vertex, 3>& t, pipeline::TriangleStream<Vertex>& out) const {
        for (const Vertex& v : t) out.Append(v);
    }
};

int main() { draw(Shader{}); }
