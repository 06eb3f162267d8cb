// Pixel capture: what the back end did at one pixel, draw by draw (pixel history). The back end's
// one-lane tile (shade_tile) takes a capture policy: NoCapture, the default, whose hooks are
// empty and compile away, or RecordingCapture, which the Renderer uses only for the tile that
// holds the pixel asked for while a PixelCapture is set (Renderer::set_capture).
#pragma once

#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec4.hpp>

#include "pipeline/draw_state.hpp"
#include "pipeline/members.hpp"
#include "pipeline/stages.hpp"
#include "raster/output_merger.hpp"
#include "raster/surface.hpp"

namespace tessera::pipeline {

/// A named value of a stage struct: a member's floats.
struct NamedValue {
    std::string name;           ///< the member's name ("input" when the struct has no TESSERA_MEMBERS)
    std::vector<float> values;  ///< its floats
};

/// The output merger at one bound colour target.
struct BlendRecord {
    int target = 0;            ///< SV_Target index
    bool enabled = false;      ///< the target's blend state's BlendEnable
    glm::vec4 source{0.0f};    ///< the pixel stage's colour
    glm::vec4 destination{0.0f};  ///< the target's value before (as the target stores it)
    glm::vec4 result{0.0f};    ///< the target's value after
};

/// One primitive's fragment at the captured pixel.
struct FragmentRecord {
    std::uint32_t primitive_id = 0;  ///< SV_PrimitiveID (the patch's index with tessellation)
    bool front_face = true;          ///< SV_IsFrontFace
    bool covered = false;            ///< false: the pixel was in the primitive's 2 x 2 quad only (a helper lane)
    bool depth_tested = false;       ///< a depth buffer was bound and enabled
    float depth = 0.0f;              ///< the incoming z, clamped to the viewport's depth range
    float depth_before = 0.0f;       ///< the depth buffer's value before the test
    bool depth_passed = false;       ///< the test's result (true when no test ran)
    bool shaded = false;             ///< the pixel stage ran for it
    bool discarded = false;          ///< the pixel stage discarded it
    std::vector<NamedValue> input;   ///< the pixel stage's input, member by member
    std::vector<NamedValue> values;  ///< the pixel stage's intermediate values (a shader's `terms`), if any
    std::vector<NamedValue> output;  ///< the pixel stage's output, SV_Target0 ..
    std::vector<BlendRecord> blends; ///< the output merger, per bound target it wrote

    /// Whether it reached a colour or depth target: covered, passed depth, not discarded.
    bool wrote() const { return covered && depth_passed && !discarded; }
};

/// One draw's fragments at the captured pixel, in the order the back end met them.
struct DrawRecord {
    std::string shader;                   ///< its name (pipeline::shader_name)
    RenderTargets targets;                ///< what the draw had bound
    std::vector<FragmentRecord> fragments;  ///< at the pixel, in the order met
};

/// Where the capture is asked for and what it found: set one on a Renderer with set_capture(),
/// draw, and read `draws`.
struct PixelCapture {
    ///@{
    /// The pixel, in the targets of the draws.
    int x = 0, y = 0;
    ///@}
    bool enabled = true;            ///< false: draws are not captured (and not listed)
    std::vector<DrawRecord> draws;  ///< every draw made while enabled
};

/// The values of a stage struct `T`, member by member (pipeline::member_names).
template <class T>
std::vector<NamedValue> named_values(const T& value) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(&value);
    const auto floats = [&](std::size_t offset, std::size_t count) {
        std::vector<float> v(count);
        std::memcpy(v.data(), bytes + offset, count * sizeof(float));
        return v;
    };
    std::vector<NamedValue> out;
    const auto members = member_names<T>();
    if (members.empty()) {
        out.push_back({"input", floats(0, sizeof(T) / sizeof(float))});
    } else {
        for (const MemberInfo& m : members) out.push_back({m.name, floats(m.offset, m.floats)});
    }
    return out;
}

/// The back end's capture policy for a draw that is not captured: every hook is empty.
struct NoCapture {
    static constexpr bool active = false;  ///< whether the hooks record
    /// The hooks of RecordingCapture, doing nothing.
    ///@{
    void quad(int, int, unsigned, std::uint32_t, bool) {}
    void depth_test(int, int, float, float, bool) {}
    template <class Shader, class PixelIn, class Result>
    void shaded(int, int, const Shader&, const std::array<PixelIn, 4>&, int, const Result&) {}
    void blend(int, int, const raster::Surface&, int, const raster::TargetBlend&, const glm::vec4&) {}
    void blended(int, int, const raster::Surface&) {}
    ///@}
};

/// The capture policy of the tile that holds the pixel: records into the capture's last draw.
struct RecordingCapture {
    static constexpr bool active = true;  ///< whether the hooks record
    PixelCapture* capture;                ///< whose last DrawRecord receives the fragments

    /// Whether (x, y) is the captured pixel.
    bool at(int x, int y) const { return x == capture->x && y == capture->y; }
    /// The fragment being recorded: the last draw's last.
    FragmentRecord& current() { return capture->draws.back().fragments.back(); }

    /// A quad of a primitive at (qx, qy) with coverage `mask` (bit = lane: 0 top-left ..).
    void quad(int qx, int qy, unsigned mask, std::uint32_t primitive_id, bool front_face) {
        const int dx = capture->x - qx, dy = capture->y - qy;
        if (dx < 0 || dx > 1 || dy < 0 || dy > 1) return;
        FragmentRecord f;
        f.primitive_id = primitive_id;
        f.front_face = front_face;
        f.covered = (mask >> (dx + 2 * dy)) & 1u;
        f.depth_passed = true;
        capture->draws.back().fragments.push_back(std::move(f));
    }
    /// The depth test at (x, y): incoming z, the stored value, the result.
    void depth_test(int x, int y, float z, float stored, bool passed) {
        if (!at(x, y)) return;
        FragmentRecord& f = current();
        f.depth_tested = true;
        f.depth = z;
        f.depth_before = stored;
        f.depth_passed = passed;
    }
    /// The pixel stage ran at (x, y), lane `lane` of `quad`, and returned `result`: records its
    /// input, its intermediate values (a shader's `terms`) and its output.
    template <class Shader, class PixelIn, class Result>
    void shaded(int x, int y, const Shader& shader, const std::array<PixelIn, 4>& quad, int lane, const Result& result) {
        if (!at(x, y)) return;
        FragmentRecord& f = current();
        const PixelIn& in = quad[std::size_t(lane)];
        f.shaded = true;
        f.input = named_values(in);
        if constexpr (requires(const PixelContext<PixelIn>& c) { shader.terms(in, c); }) {
            const PixelContext<PixelIn> context(quad, lane, f.front_face, f.primitive_id);
            f.values = named_values(shader.terms(in, context));
        }
        const auto colours = [&](const auto& out) {
            using Out = std::decay_t<decltype(out)>;
            for (int t = 0; t < detail::target_count<Out>::value; ++t) {
                const glm::vec4& c = detail::target_colour(out, t);
                f.output.push_back({"SV_Target" + std::to_string(t), {c.x, c.y, c.z, c.w}});
            }
        };
        if constexpr (detail::is_optional<Result>::value) {
            f.discarded = !result;
            if (result) colours(*result);
        } else {
            colours(result);
        }
    }
    /// Before the output merger writes target t at (x, y): its state, the source, the destination.
    void blend(int x, int y, const raster::Surface& target, int t, const raster::TargetBlend& state,
               const glm::vec4& source) {
        if (!at(x, y)) return;
        BlendRecord b;
        b.target = t;
        b.enabled = state.enable;
        b.source = source;
        b.destination = target.load(x, y);
        current().blends.push_back(b);
    }
    /// After it: the result.
    void blended(int x, int y, const raster::Surface& target) {
        if (at(x, y)) current().blends.back().result = target.load(x, y);
    }
};

}  // namespace tessera::pipeline
