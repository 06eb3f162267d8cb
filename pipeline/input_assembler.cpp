#include "pipeline/input_assembler.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace tessera::pipeline {

namespace {
constexpr std::uint32_t no_slot = std::numeric_limits<std::uint32_t>::max();
constexpr std::uint32_t strip_cut = std::numeric_limits<std::uint32_t>::max();
}  // namespace

int PrimitiveTopology::vertices_per_primitive() const {
    switch (kind) {
    case Topology::PointList: return 1;
    case Topology::LineList:
    case Topology::LineStrip: return 2;
    case Topology::TriangleList:
    case Topology::TriangleStrip: return 3;
    case Topology::PatchList: return control_points;
    }
    return 0;
}

void assemble(const PrimitiveTopology& topology, const IndexBuffer& indices, const DrawArgs& args,
              std::size_t vertex_count, Assembly& out) {
    if (topology.kind == Topology::PatchList && (topology.control_points < 1 || topology.control_points > 32)) {
        throw std::invalid_argument("patch list of " + std::to_string(topology.control_points) +
                                    " control points: D3D11 allows 1 to 32");
    }
    const int per = topology.vertices_per_primitive();
    out.vertices_per_primitive = per;
    out.shade.clear();
    out.primitives.clear();
    out.slot_of.assign(vertex_count, no_slot);

    const bool indexed = !std::holds_alternative<std::monostate>(indices);
    const std::size_t available = std::visit(
        [&](const auto& span) -> std::size_t {
            if constexpr (std::is_same_v<std::decay_t<decltype(span)>, std::monostate>) return vertex_count;
            else return span.size();
        },
        indices);
    if (std::size_t(args.start) + args.count > available) {
        throw std::out_of_range(std::string(indexed ? "indices " : "vertices ") + std::to_string(args.start) + " .. " +
                                std::to_string(std::size_t(args.start) + args.count) + " exceed the " +
                                (indexed ? "index" : "vertex") + " buffer of " + std::to_string(available));
    }
    const std::uint32_t cut = std::holds_alternative<std::span<const std::uint16_t>>(indices) ? 0xFFFFu : strip_cut;
    const bool strip = topology.kind == Topology::LineStrip || topology.kind == Topology::TriangleStrip;

    // First pass: resolve every index to a slot, checking ranges before anything is drawn.
    std::vector<std::uint32_t>& slots = out.primitives;
    std::vector<std::uint32_t>& sequence = out.sequence;
    sequence.clear();
    for (std::uint32_t i = 0; i < args.count; ++i) {
        const std::uint32_t position = args.start + i;
        std::uint32_t raw = position;
        if (const auto* s16 = std::get_if<std::span<const std::uint16_t>>(&indices)) raw = (*s16)[position];
        if (const auto* s32 = std::get_if<std::span<const std::uint32_t>>(&indices)) raw = (*s32)[position];
        if (indexed && strip && raw == cut) {
            sequence.push_back(strip_cut);
            continue;
        }
        const std::int64_t vertex = indexed ? std::int64_t(raw) + args.base_vertex : std::int64_t(raw);
        if (vertex < 0 || std::uint64_t(vertex) >= vertex_count) {
            throw std::out_of_range("index " + std::to_string(raw) + " at position " + std::to_string(position) +
                                    (args.base_vertex ? " plus base vertex " + std::to_string(args.base_vertex) : "") +
                                    " is outside the vertex buffer of " + std::to_string(vertex_count));
        }
        std::uint32_t& slot = out.slot_of[std::size_t(vertex)];
        if (slot == no_slot) {
            slot = std::uint32_t(out.shade.size());
            out.shade.push_back(std::uint32_t(vertex));
        }
        sequence.push_back(slot);
    }

    slots.clear();
    if (!strip) {
        const std::size_t whole = sequence.size() / std::size_t(per) * std::size_t(per);  // drop a partial tail
        slots.assign(sequence.begin(), sequence.begin() + std::ptrdiff_t(whole));
        return;
    }
    // Strips: D3D11 orders odd triangles (i, i + 2, i + 1) so that all keep the winding.
    std::size_t run_start = 0;
    for (std::size_t i = 0; i <= sequence.size(); ++i) {
        if (i < sequence.size() && sequence[i] != strip_cut) continue;
        for (std::size_t k = run_start; k + std::size_t(per) <= i; ++k) {
            if (per == 2) {
                slots.insert(slots.end(), {sequence[k], sequence[k + 1]});
            } else if ((k - run_start) % 2 == 0) {
                slots.insert(slots.end(), {sequence[k], sequence[k + 1], sequence[k + 2]});
            } else {
                slots.insert(slots.end(), {sequence[k], sequence[k + 2], sequence[k + 1]});
            }
        }
        run_start = i + 1;
    }
}

}  // namespace tessera::pipeline
