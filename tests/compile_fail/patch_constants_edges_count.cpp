// A quad-domain patch-constant struct with the tri domain's three edge factors.
// expect-error: Tessera: the patch constants' `edges` (SV_TessFactor) has the wrong number of factors for tessellation_domain: 4 for quad, 3 for tri, 2 for isoline
#include "common.hpp"

using namespace compile_fail;

struct Constants {
    float edges[3];
    float inside[2];
};

struct Shader : QuadPatch, PassThrough {
    Constants patch_constants(const pipeline::InputPatch<Vertex, 4>&) const { return {{1, 1, 1}, {1, 1}}; }
    Vertex domain(const Constants&, const glm::vec2&, const pipeline::OutputPatch<Vertex, 4>& p) const { return p[0]; }
};

int main() { draw(Shader{}); }
