// A tessellating shader that forgot `partitioning`: before the check it was silently drawn as
// a shader without tessellation.
// expect-error: Tessera: the shader defines some tessellation members but not `static constexpr Partitioning partitioning`
#include "common.hpp"

using namespace compile_fail;

struct Shader : PassThrough, QuadPatchConstants {
    static constexpr int input_control_points = 4;
    static constexpr int output_control_points = 4;
    static constexpr pipeline::Domain tessellation_domain = pipeline::Domain::Quad;
    static constexpr pipeline::OutputTopology output_topology = pipeline::OutputTopology::TriangleCW;
    Vertex domain(const QuadFactors&, const glm::vec2&, const pipeline::OutputPatch<Vertex, 4>& p) const { return p[0]; }
    glm::vec4 pixel(const Vertex&) const { return glm::vec4(1.0f); }
};

int main() { draw(Shader{}); }
