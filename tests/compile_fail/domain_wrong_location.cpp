// A quad-domain shader whose domain stage takes a glm::vec3 location (the tri domain's).
// expect-error: Tessera: the domain stage cannot be called as `domain(const Constants&, Location, const OutputPatch<HullOut, output_control_points>&) const`
#include "common.hpp"

using namespace compile_fail;

struct Shader : QuadPatch, PassThrough, QuadPatchConstants {
    Vertex domain(const QuadFactors&, const glm::vec3&, const pipeline::OutputPatch<Vertex, 4>& p) const {
        return p[0];
    }
};

int main() { draw(Shader{}); }
