// A quad-domain patch-constant struct without SV_InsideTessFactor: before the check every
// patch threw at run time.
// expect-error: Tessera: the patch-constant stage's struct has no `inside` member: the quad and tri domains need `float inside[m]`
#include "common.hpp"

using namespace compile_fail;

struct Constants {
    float edges[4];
};

struct Shader : QuadPatch, PassThrough {
    Constants patch_constants(const pipeline::InputPatch<Vertex, 4>&) const { return {{1, 1, 1, 1}}; }
    Vertex domain(const Constants&, const glm::vec2&, const pipeline::OutputPatch<Vertex, 4>& p) const { return p[0]; }
};

int main() { draw(Shader{}); }
