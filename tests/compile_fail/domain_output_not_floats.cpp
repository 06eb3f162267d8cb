// A domain stage whose output (the rasterizer's input) holds a double.
// expect-error: Tessera: the domain stage's output must be a struct of floats
#include "common.hpp"

using namespace compile_fail;

struct Out {
    glm::vec4 position;
    double distance;
};

struct Shader : QuadPatch, PassThrough, QuadPatchConstants {
    Out domain(const QuadFactors&, const glm::vec2&, const pipeline::OutputPatch<Vertex, 4>& p) const {
        return {p[0].position, 0.0};
    }
};

int main() { draw(Shader{}); }
