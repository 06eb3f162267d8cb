#include "raster/setup_buffer.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include "raster/fixed_point.hpp"

namespace tessera::raster {

namespace {
/// Whether a triangle of twice the signed area area2 (positive when clockwise) is culled: zero
/// area, or its facing by the cull mode; front: whether it faces the viewer.
bool culled(const RasterizerState& state, std::int64_t area2, bool& front) {
    front = (area2 > 0) != state.front_counter_clockwise;
    return area2 == 0 || (state.cull == CullMode::Back && !front) || (state.cull == CullMode::Front && front);
}

/// A triangle's planes of attributes 0 .. 4 floor(count / 4) into out, three floats each: (f0,
/// f1 - f0, f2 - f0) of f_i = a_i[k] (Affine) or a_i[k] w_i, four attributes per step, the three
/// rows interleaved by shuffles. Returns the attributes done.
template <bool Affine>
int triangle_planes(const float* a0, const float* a1, const float* a2, float w0, float w1, float w2, int count,
                    float* out) {
    typedef float Floats __attribute__((vector_size(16)));
    int k = 0;
    for (; k + 4 <= count; k += 4, out += 12) {
        Floats f0, f1, f2;
        std::memcpy(&f0, a0 + k, sizeof f0);
        std::memcpy(&f1, a1 + k, sizeof f1);
        std::memcpy(&f2, a2 + k, sizeof f2);
        if constexpr (!Affine) {
            f0 *= w0;
            f1 *= w1;
            f2 *= w2;
        }
        const Floats d1 = f1 - f0, d2 = f2 - f0;
        const Floats low = __builtin_shufflevector(f0, d1, 0, 4, 1, 5), high = __builtin_shufflevector(f0, d1, 2, 6, 3, 7);
        const Floats row0 = __builtin_shufflevector(low, d2, 0, 1, 4, 2);       // f0[0] d1[0] d2[0] f0[1]
        const Floats mid = __builtin_shufflevector(low, d2, 3, 5, 0, 0);        // d1[1] d2[1]
        const Floats row1 = __builtin_shufflevector(mid, high, 0, 1, 4, 5);     // d1[1] d2[1] f0[2] d1[2]
        const Floats row2 = __builtin_shufflevector(high, d2, 6, 2, 3, 7);      // d2[2] f0[3] d1[3] d2[3]
        std::memcpy(out, &row0, sizeof row0);
        std::memcpy(out + 4, &row1, sizeof row1);
        std::memcpy(out + 8, &row2, sizeof row2);
    }
    return k;
}
}  // namespace

void SetupBuffer::reset(int attribute_count, const Rect& clip, const RasterizerState& state) {
    attribute_count_ = attribute_count;
    clip_ = clip;
    state_ = state;
    if (state.scissor_enable) clip_ = intersect(clip_, state.scissor);
    primitives_.clear();
    planes_.clear();
    stats_ = {};
}

void SetupBuffer::add_planes(PrimitiveSetup& s, const ScreenVertex* v, const float* const* attributes, int count) {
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
    int k = 0;
    if (count == 3) {  // four attributes at a time, the same operations as plane()'s
        k = s.affine ? triangle_planes<true>(attributes[0], a1, a2, v[0].inv_w, v1.inv_w, v2.inv_w, attribute_count_, out)
                     : triangle_planes<false>(attributes[0], a1, a2, v[0].inv_w, v1.inv_w, v2.inv_w, attribute_count_, out);
        out += 3 * k;
    }
    for (; k < attribute_count_; ++k) {
        if (s.affine) plane(attributes[0][k], a1[k], a2[k]);
        else plane(attributes[0][k] * v[0].inv_w, a1[k] * v1.inv_w, a2[k] * v2.inv_w);
    }
}

void SetupBuffer::push(PrimitiveSetup s, const ScreenVertex* v, const float* const* attributes, int count,
                       std::uint32_t primitive_id) {
    s.primitive_id = primitive_id;
    add_planes(s, v, attributes, count);
    primitives_.push_back(s);
}

void SetupBuffer::add_triangle(const ScreenVertex (&v)[3], const float* const (&attributes)[3],
                                   std::uint32_t primitive_id, unsigned edge_mask) {
    const SnappedTriangle snapped = snap_triangle(v[0], v[1], v[2]);
    bool front = false;
    if (culled(state_, snapped.area2, front)) {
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

namespace {

typedef std::int32_t Ints8 __attribute__((vector_size(32)));
typedef std::int64_t Longs8 __attribute__((vector_size(64)));
typedef double Doubles8 __attribute__((vector_size(64)));

/// Eight triangles' setup_triangle in vector form, lane by lane the same integers and floats.
struct TriangleLanes {
    Longs8 area2;              ///< twice the signed area (snap_triangle)
    Ints8 a[3], b[3];          ///< the edge functions' coefficients (PrimitiveSetup)
    Longs8 c[3];               ///< (PrimitiveSetup)
    Ints8 left, top, right, bottom;  ///< the bounds, clipped
    float inv_area2[8];        ///< 1 / |area2|
};

/// setup_triangle's arithmetic for the eight triangles of snapped corners (x[k][i], y[k][i]):
/// 64-bit where setup_triangle's products are, the same steps otherwise. Written without calls
/// (no lambdas): a Debug build would compile a called function for the baseline, whose calling
/// convention passes the 64-byte vectors differently from the AVX-512 caller's.
[[gnu::always_inline]] inline void set_up_lanes(const Ints8 (&x)[3], const Ints8 (&y)[3], const Rect& clip,
                                                TriangleLanes& out) {
    const Longs8 x0 = __builtin_convertvector(x[0], Longs8), x1 = __builtin_convertvector(x[1], Longs8),
                 x2 = __builtin_convertvector(x[2], Longs8);
    const Longs8 y0 = __builtin_convertvector(y[0], Longs8), y1 = __builtin_convertvector(y[1], Longs8),
                 y2 = __builtin_convertvector(y[2], Longs8);
    out.area2 = (x1 - x0) * (y2 - y0) - (y1 - y0) * (x2 - x0);
    const Ints8 clockwise = __builtin_convertvector(out.area2 > 0, Ints8);  // -1 where sign is 1
    for (int i = 0; i < 3; ++i) {
        const int from = (i + 1) % 3, to = (i + 2) % 3;
        const Ints8 dy = y[to] - y[from], dx = x[to] - x[from];
        const Ints8 a = clockwise ? -dy : dy, b = clockwise ? dx : -dx;
        out.a[i] = a;
        out.b[i] = b;
        out.c[i] = -(__builtin_convertvector(a, Longs8) * __builtin_convertvector(x[from], Longs8) +
                     __builtin_convertvector(b, Longs8) * __builtin_convertvector(y[from], Longs8));
    }
    const Longs8 magnitude = out.area2 > 0 ? out.area2 : -out.area2;
    // Exact: |area2| < 2^52. Lanes of zero area give inf, unused.
    const Doubles8 inverse = 1.0 / __builtin_convertvector(magnitude, Doubles8);
    for (int i = 0; i < 8; ++i) out.inv_area2[i] = float(inverse[i]);
    // centre_range: the centres in [lo, hi] are ceil((lo - 1/2) / 1) .. floor((hi - 1/2) / 1),
    // by arithmetic shifts (floor division by 2^subpixel_bits).
    const Ints8 x_low = x[0] < x[1] ? x[0] : x[1], y_low = y[0] < y[1] ? y[0] : y[1];
    const Ints8 x_high = x[0] > x[1] ? x[0] : x[1], y_high = y[0] > y[1] ? y[0] : y[1];
    const Ints8 x_min = x_low < x[2] ? x_low : x[2], y_min = y_low < y[2] ? y_low : y[2];
    const Ints8 x_max = x_high > x[2] ? x_high : x[2], y_max = y_high > y[2] ? y_high : y[2];
    const int half = int(subpixel_half);
    const Ints8 x_first = -((half - x_min) >> subpixel_bits), x_end = ((x_max - half) >> subpixel_bits) + 1;
    const Ints8 y_first = -((half - y_min) >> subpixel_bits), y_end = ((y_max - half) >> subpixel_bits) + 1;
    const Ints8 left = Ints8{} + clip.left, top = Ints8{} + clip.top;
    const Ints8 right = Ints8{} + clip.right, bottom = Ints8{} + clip.bottom;
    out.left = x_first > left ? x_first : left;
    out.top = y_first > top ? y_first : top;
    out.right = x_end < right ? x_end : right;
    out.bottom = y_end < bottom ? y_end : bottom;
}

// set_up_lanes for the baseline and for AVX-512, whose 64-bit multiplies and conversions to
// double are one instruction for the eight lanes (AVX2 has neither).
void set_up_lanes_portable(const Ints8 (&x)[3], const Ints8 (&y)[3], const Rect& clip, TriangleLanes& out) {
    set_up_lanes(x, y, clip, out);
}
[[gnu::target("avx512f,avx512vl,avx512dq")]] void set_up_lanes_avx512(const Ints8 (&x)[3], const Ints8 (&y)[3],
                                                                       const Rect& clip, TriangleLanes& out) {
    set_up_lanes(x, y, clip, out);
}

}  // namespace

void SetupBuffer::add_triangles(std::span<const SnappedVertex> vertices, std::span<const std::uint32_t> indices,
                                const float* attributes, std::size_t attribute_stride, std::uint32_t primitive_id) {
    const std::size_t triangles = indices.size() / 3;
    const auto corner = [&](std::size_t t, int k) -> const SnappedVertex& { return vertices[indices[3 * t + std::size_t(k)]]; };
    const auto corner_attributes = [&](std::size_t t, int k) {
        return attributes + attribute_stride * indices[3 * t + std::size_t(k)];
    };
    if (state_.fill == FillMode::Wireframe) {  // lines: add_triangle's own path
        for (std::size_t t = 0; t < triangles; ++t) {
            const ScreenVertex v[3] = {corner(t, 0).screen, corner(t, 1).screen, corner(t, 2).screen};
            const float* const a[3] = {corner_attributes(t, 0), corner_attributes(t, 1), corner_attributes(t, 2)};
            add_triangle(v, a, primitive_id);
        }
        return;
    }
    TriangleLanes lanes;
    for (std::size_t first = 0; first < triangles; first += 8) {
        const int count = int(std::min<std::size_t>(8, triangles - first));
        Ints8 x[3], y[3];
        for (int i = 0; i < 8; ++i) {  // lanes past count repeat the last triangle, unused
            const std::size_t t = first + std::size_t(i < count ? i : count - 1);
            for (int k = 0; k < 3; ++k) {
                x[k][i] = corner(t, k).x;
                y[k][i] = corner(t, k).y;
            }
        }
#if defined(__SANITIZE_THREAD__)  // (TESSERA_AVX2_CLONES' reason)
        set_up_lanes_portable(x, y, clip_, lanes);
#else
        static const bool avx512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                                   __builtin_cpu_supports("avx512dq");
        if (avx512) set_up_lanes_avx512(x, y, clip_, lanes);
        else set_up_lanes_portable(x, y, clip_, lanes);
#endif
        for (int i = 0; i < count; ++i) {
            // add_triangle's order: zero area and facing culled, then an empty bound dropped.
            bool front = false;
            if (culled(state_, lanes.area2[i], front)) {
                ++stats_.culled;
                continue;
            }
            PrimitiveSetup s;
            s.bounds = {lanes.left[i], lanes.top[i], lanes.right[i], lanes.bottom[i]};
            if (s.bounds.empty()) continue;
            for (int e = 0; e < 3; ++e) {
                s.a[std::size_t(e)] = lanes.a[e][i];
                s.b[std::size_t(e)] = lanes.b[e][i];
                s.c[std::size_t(e)] = lanes.c[e][i];
                const bool top_left = lanes.a[e][i] > 0 || (lanes.a[e][i] == 0 && lanes.b[e][i] > 0);
                s.threshold[std::size_t(e)] = top_left ? -1 : 0;
            }
            s.kind = PrimitiveKind::Triangle;
            s.front_face = front;
            s.inv_area2 = lanes.inv_area2[i];
            s.primitive_id = primitive_id;
            const std::size_t t = first + std::size_t(i);
            const ScreenVertex v[3] = {corner(t, 0).screen, corner(t, 1).screen, corner(t, 2).screen};
            const float* const a[3] = {corner_attributes(t, 0), corner_attributes(t, 1), corner_attributes(t, 2)};
            add_planes(s, v, a, 3);
            primitives_.push_back(s);
            ++stats_.triangles;
        }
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
