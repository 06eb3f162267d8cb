// The input assembler: index buffers, topologies, and the vertex cache that makes the vertex
// stage run once per distinct index of a draw.
#pragma once

#include <cstdint>
#include <span>
#include <variant>
#include <vector>

/// The programmable pipeline over raster's back end: input assembly, the stage concepts a shader
/// is detected by, the tessellator, the front end (clip, divide, viewport), textures and
/// samplers, HLSL-named helpers, and the Renderer that runs a shader's stages over a draw.
namespace tessera::pipeline {

/// D3D11_PRIMITIVE_TOPOLOGY's kinds (no adjacency); PatchList's count is PrimitiveTopology's.
enum class Topology : std::uint8_t { PointList, LineList, LineStrip, TriangleList, TriangleStrip, PatchList };

/// D3D11_PRIMITIVE_TOPOLOGY: a patch list carries its control-point count (1..32).
struct PrimitiveTopology {
    Topology kind = Topology::TriangleList;  ///< the kind of list or strip
    int control_points = 0;                  ///< PatchList only: control points per patch

    /// D3D11_PRIMITIVE_TOPOLOGY_N_CONTROL_POINT_PATCHLIST.
    static PrimitiveTopology patch_list(int control_points) { return {Topology::PatchList, control_points}; }
    /// Vertices per assembled primitive.
    int vertices_per_primitive() const;
};

/// No index buffer, or 16- or 32-bit indices. In strips the all-ones index restarts the strip.
using IndexBuffer = std::variant<std::monostate, std::span<const std::uint16_t>, std::span<const std::uint32_t>>;

/// DrawIndexed(count, start, base_vertex) or, without indices, Draw(count, start).
struct DrawArgs {
    std::uint32_t count = 0;        ///< indices, or vertices without an index buffer
    std::uint32_t start = 0;        ///< first index, or first vertex
    std::int32_t base_vertex = 0;   ///< added to every index
};

/// The assembled draw: the distinct vertices to shade, in first-use order, and the
/// primitives as slots into that list (vertices_per_primitive each).
struct Assembly {
    std::vector<std::uint32_t> shade;       ///< vertex buffer indices, each once
    std::vector<std::uint32_t> primitives;  ///< slots into `shade`
    std::vector<std::uint32_t> slot_of;     ///< per vertex buffer entry: its slot, or none (reused)
    std::vector<std::uint32_t> sequence;    ///< per index: its slot or a strip cut (reused)
    int vertices_per_primitive = 3;         ///< slots per entry of `primitives`
};

/// Assembles a draw over a vertex buffer of vertex_count entries. Throws std::out_of_range
/// naming the position and value of an index (plus base vertex) outside the buffer, and
/// std::invalid_argument for a bad topology or range, before anything is drawn.
void assemble(const PrimitiveTopology& topology, const IndexBuffer& indices, const DrawArgs& args,
              std::size_t vertex_count, Assembly& out);

}  // namespace tessera::pipeline
