// Patch constants whose edge factors are ints.
// expect-error: Tessera: the patch constants' `edges` (SV_TessFactor) must be an array of floats
#include <array>

#include "common.hpp"

using namespace compile_fail;

struct Constants {
    std::array<int, 4> edges;
    float inside[2];
};

struct Shader : QuadPatch, PassThrough {
    Constants patch_constants(const pipeline::InputPatch<Vertex, 4>&) const { return {{1, 1, 1, 1}, {1, 1}}; }
    Vertex domain(const Constants&, const glm::vec2&, const pipeline::OutputPatch<Vertex, 4>& p) const { return p[0]; }
};

int main() { draw(Shader{}); }
