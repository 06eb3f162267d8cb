// A vertex stage that is not a const method (draw() takes the shader as const).
// expect-error: Tessera: the shader's vertex stage cannot be called as `vertex(const Vertex&) const` with the draw's vertex type
#include "common.hpp"

struct Shader {
    compile_fail::Vertex vertex(const compile_fail::Vertex& v) { return v; }
};

int main() { compile_fail::draw(Shader{}); }
