#include "raster/setup_buffer.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace tessera::raster {

void SetupBuffer::reset(int attribute_count, const Rect& clip, const RasterizerState& state) {
    attribute_count_ = attribute_count;
    clip_ = clip;
    state_ = state;
    if (state.scissor_enable) clip_ = intersect(clip_, state.scissor);
    primitives_.clear();
    planes_.clear();
    stats_ = {};
}

void SetupBuffer::push(PrimitiveSetup s, const ScreenVertex* v, const float* const* attributes, int count,
                           std::uint32_t primitive_id) {
    s.primitive_id = primitive_id;
    const std::size_t offset = planes_.size();
    s.attributes = std::uint32_t(offset);
    const ScreenVertex& v1 = v[count > 1 ? 1 : 0];
    const ScreenVertex& v2 = v[count > 2 ? 2 : 0];
    // Equal w at every vertex: interpolation in screen space is already perspective-correct, so
    // the attributes' planes are their own and the back end skips the divide.
    s.affine = v[0].inv_w == v1.inv_w && v[0].inv_w == v2.inv_w;
    planes_.resize(offset + std::size_t(3 * (2 + attribute_count_)));
    float* out = planes_.data() + offset;
    const auto plane = [&](float f0, float f1, float f2) {
        out[0] = f0;
        out[1] = count > 1 ? f1 - f0 : 0.0f;
        out[2] = count > 2 ? f2 - f0 : 0.0f;
        out += 3;
    };
    plane(v[0].z, v1.z, v2.z);
    plane(v[0].inv_w, v1.inv_w, v2.inv_w);
    const float* a1 = attributes[count > 1 ? 1 : 0];
    const float* a2 = attributes[count > 2 ? 2 : 0];
    for (int k = 0; k < attribute_count_; ++k) {
        if (s.affine) plane(attributes[0][k], a1[k], a2[k]);
        else plane(attributes[0][k] * v[0].inv_w, a1[k] * v1.inv_w, a2[k] * v2.inv_w);
    }
    primitives_.push_back(s);
}

void SetupBuffer::add_triangle(const ScreenVertex (&v)[3], const float* const (&attributes)[3],
                                   std::uint32_t primitive_id, unsigned edge_mask) {
    const SnappedTriangle snapped = snap_triangle(v[0], v[1], v[2]);
    const std::int64_t area2 = snapped.area2;
    if (area2 == 0) {
        ++stats_.culled;
        return;
    }
    const bool clockwise = area2 > 0;
    const bool front = clockwise != state_.front_counter_clockwise;
    if ((state_.cull == CullMode::Back && !front) || (state_.cull == CullMode::Front && front)) {
        ++stats_.culled;
        return;
    }
    if (state_.fill == FillMode::Wireframe) {
        for (int e = 0; e < 3; ++e) {
            if (!(edge_mask & (1u << e))) continue;
            const int i = e, j = (e + 1) % 3;
            const ScreenVertex edge[2] = {v[i], v[j]};
            const float* const edge_attributes[2] = {attributes[i], attributes[j]};
            add_line(edge, edge_attributes, primitive_id);
        }
        return;
    }
    if (auto s = setup_triangle(snapped, clip_, front)) {
        ++stats_.triangles;
        push(*s, v, attributes, 3, primitive_id);
    }
}

void SetupBuffer::add_line(const ScreenVertex (&v)[2], const float* const (&attributes)[2],
                               std::uint32_t primitive_id) {
    if (auto s = setup_line(v[0], v[1], clip_)) {
        ++stats_.lines;
        push(*s, v, attributes, 2, primitive_id);
    }
}

void SetupBuffer::add_point(const ScreenVertex& v, const float* attributes, std::uint32_t primitive_id) {
    if (auto s = setup_point(v, clip_)) {
        ++stats_.points;
        const float* const a[1] = {attributes};
        push(*s, &v, a, 1, primitive_id);
    }
}

}  // namespace tessera::raster
