// A tessellating shader without a domain stage: before the check it failed deep inside the
// pipeline's templates.
// expect-error: Tessera: the shader defines some tessellation members but not the domain stage
#include "common.hpp"

using namespace compile_fail;

struct Shader : QuadPatch, PassThrough, QuadPatchConstants {
    glm::vec4 pixel(const Vertex&) const { return glm::vec4(1.0f); }
};

int main() { draw(Shader{}); }
