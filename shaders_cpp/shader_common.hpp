// What the seed's shaders have in common: the vertex input of every mesh (position, texture
// coordinate, normal), the world/view/projection constant buffer most of them take, the
// samplers docs/scene.md asks for, and the checks their validate() methods share.
#pragma once

#include <cmath>
#include <concepts>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/hlsl.hpp"
#include "pipeline/members.hpp"
#include "pipeline/sampler.hpp"
#include "pipeline/texture.hpp"

/// \namespace tessera
/// Tessera, a pure-CPU software rasterizer re-implementing the Direct3D 11 pipeline (README.md).

/// The seed's nine shaders as functors for pipeline::Renderer::draw: one struct per shader, its
/// constant buffers as plain structs, and the helpers they share (shaders_cpp/README.md).
namespace tessera::shaders {

/// The seed's VertexInputType: the layout of scene::MeshVertex (position, tex, normal), over
/// the lane type F.
template <class F>
struct VertexInT {
    pipeline::Vec3<F> position;  ///< POSITION, in object space
    pipeline::Vec2<F> tex;       ///< TEXCOORD0
    pipeline::Vec3<F> normal;    ///< NORMAL, in object space
};
using VertexIn = VertexInT<float>;  ///< one lane
static_assert(std::is_trivially_copyable_v<VertexIn> && sizeof(VertexIn) == 8 * sizeof(float));

/// Any vertex with the members of VertexIn (scene::MeshVertex, VertexIn): the vertex stages
/// take these, so that a mesh's own vertex type can be drawn without a copy.
template <class V>
concept MeshVertexLike = std::is_trivially_copyable_v<V> && requires(const V& v) {
    { v.position } -> std::convertible_to<glm::vec3>;
    { v.tex } -> std::convertible_to<glm::vec2>;
    { v.normal } -> std::convertible_to<glm::vec3>;
};

/// N lanes of mesh vertices (VertexInT<Lanes<N>>, scene::MeshVertexT<Lanes<N>>), for the lane
/// vertex stages.
template <class V>
concept MeshVertexWide = requires(const V& v) {
    requires pipeline::LaneVector<std::remove_cvref_t<decltype(v.position)>, 3>;
    requires std::same_as<std::remove_cvref_t<decltype(v.tex)>, pipeline::Vec2<pipeline::LaneOf<decltype(v.position)>>>;
    requires std::same_as<std::remove_cvref_t<decltype(v.normal)>, pipeline::Vec3<pipeline::LaneOf<decltype(v.position)>>>;
    requires !std::same_as<pipeline::LaneOf<decltype(v.position)>, float>;
};
/// One mesh vertex or N lanes of them: what the vertex stages take, written once.
template <class V>
concept MeshVertexLanes = MeshVertexLike<V> || MeshVertexWide<V>;
/// The lane type of a MeshVertexLanes: float for one vertex, Lanes<N> for N.
template <class V>
using VertexLane = std::conditional_t<MeshVertexWide<V>, pipeline::LaneOf<decltype(std::declval<const V&>().position)>, float>;

/// The seed's MatrixBuffer: "World, view and projection matrices". GLM column-vector matrices:
/// a point goes to clip space as projection * view * world * p (see pipeline/hlsl.hpp).
struct MatrixBuffer {
    glm::mat4 world{1.0f};       ///< object to world space
    glm::mat4 view{1.0f};        ///< world to view (camera) space
    glm::mat4 projection{1.0f};  ///< view to clip space
};

/// The seed's CameraBuffer: "Camera position", in world space.
struct CameraBuffer {
    glm::vec3 camera_position{0.0f};  ///< the viewer's eye: view vectors, billboards, tessellation distance
};

/// (p, 1) for a 3-vector of one lane or N.
template <pipeline::LaneVector<3> V>
pipeline::Vec4<pipeline::LaneOf<V>> point4(const V& p) {
    return pipeline::Vec4<pipeline::LaneOf<V>>(p.x, p.y, p.z, pipeline::LaneOf<V>(1.0f));
}

/// projection * view * world * (p, 1), on one lane or N.
template <pipeline::LaneVector<3> V>
pipeline::Vec4<pipeline::LaneOf<V>> to_clip(const MatrixBuffer& m, const V& p) {
    return m.projection * (m.view * (m.world * point4(p)));
}

/// A clip position's z / w as grey, alpha 1, on one lane or N: the colour of the depth shaders
/// (DepthShader, DepthBlurShader, GeometryDepthShader).
template <class V>
V depth_as_grey(const V& clip) {
    using F = std::decay_t<decltype(clip.z)>;  // float or Lanes<N>
    const F depth = clip.z / clip.w;
    return V(depth, depth, depth, F(1.0f));
}

/// v normalised; the zero vector stays zero (instead of NaN). On one lane or N.
template <class V>
V unit_or_zero(const V& v) {
    const auto v2 = pipeline::dot(v, v);
    return pipeline::select(v2 > 0.0f, V(v * pipeline::rsqrt(v2)), V(0.0f));
}

/// "Multiplies the normal by the world matrix" and normalises it (world matrices here rotate,
/// translate and scale uniformly, so no inverse transpose is needed).
template <class V>
V world_normal(const MatrixBuffer& m, const V& normal) {
    return unit_or_zero(V(glm::mat3(m.world) * normal));
}

/// A point light's attenuation 1 / (a.x + a.y d + a.z d^2) at distance d (the seed's
/// "constant, linear and quadratic" terms).
template <class F>
F point_light_attenuation(const glm::vec3& a, F d) {
    return 1.0f / (a.x + a.y * d + a.z * d * d);
}

// Samplers of docs/scene.md.

/// Render textures' sampler, fixed at compile time (pipeline::FixedSampler): point sampling,
/// clamp addressing (taps beyond the frame's edge give the edge texel).
using PointClampSampler = pipeline::FixedSampler<pipeline::Filter::Point, pipeline::TextureAddressMode::Clamp>;
/// The trilinear sampler with `Address` on both axes, fixed at compile time.
template <pipeline::TextureAddressMode Address>
using TrilinearSampler = pipeline::FixedSampler<pipeline::Filter::Trilinear, Address>;
/// Colour, normal and snowflake textures: trilinear (MIN_MAG_MIP_LINEAR), wrap or clamp.
inline pipeline::SamplerState trilinear_sampler(pipeline::TextureAddressMode address) {
    pipeline::SamplerState s = TrilinearSampler<pipeline::TextureAddressMode::Clamp>{};
    s.address_u = s.address_v = address;
    return s;
}
/// The heightmap: bilinear with clamp addressing (sampled at mip level 0).
inline pipeline::SamplerState bilinear_clamp_sampler() {
    pipeline::SamplerState s;
    s.filter = pipeline::Filter::Linear;
    s.address_u = s.address_v = pipeline::TextureAddressMode::Clamp;
    return s;
}
/// PointClampSampler's state as data.
inline pipeline::SamplerState point_clamp_sampler() { return PointClampSampler{}; }

/// The checks behind the shaders' validate() methods, which name the shader and the bad value.
namespace detail {

/// v as text, for the error messages.
inline std::string describe(float v) { return std::to_string(v); }
/// v as "(x, y, z)", for the error messages.
inline std::string describe(const glm::vec3& v) {
    // Appended piece by piece: GCC 12's -Wrestrict misfires on "literal" + std::string.
    std::string s(1, '(');
    s += std::to_string(v.x);
    s += ", ";
    s += std::to_string(v.y);
    s += ", ";
    s += std::to_string(v.z);
    s += ')';
    return s;
}
/// True unless v is NaN or infinite.
inline bool finite(float v) { return std::isfinite(v); }
/// True when every component of v is finite.
inline bool finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
/// True when every entry of m is finite.
inline bool finite(const glm::mat4& m) {
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
            if (!std::isfinite(m[c][r])) return false;
    return true;
}

/// Throws std::invalid_argument "<shader>: <what> is <value>, <requirement>" unless ok.
template <class T>
void require(bool ok, std::string_view shader, std::string_view what, const T& value, std::string_view requirement) {
    if (!ok) {
        throw std::invalid_argument(std::string(shader) + ": " + std::string(what) + " is " + describe(value) + ", " +
                                    std::string(requirement));
    }
}

/// Throws std::invalid_argument "<shader>: <what> is <value>, must be finite" unless value is finite.
template <class T>
void require_finite(std::string_view shader, std::string_view what, const T& value) {
    require(finite(value), shader, what, value, "must be finite");
}

/// Throws std::invalid_argument "<shader>: <what> has a non-finite entry" unless m is finite.
inline void require_finite(std::string_view shader, std::string_view what, const glm::mat4& m) {
    if (!finite(m)) throw std::invalid_argument(std::string(shader) + ": " + std::string(what) + " has a non-finite entry");
}

/// Checks the world, view and projection matrices, each named in the message.
inline void require_finite(std::string_view shader, const MatrixBuffer& m) {
    require_finite(shader, "the world matrix", m.world);
    require_finite(shader, "the view matrix", m.view);
    require_finite(shader, "the projection matrix", m.projection);
}

/// pipeline::validate with the shader and sampler named in the message.
inline void require_sampler(std::string_view shader, std::string_view what, const pipeline::SamplerState& s) {
    try {
        pipeline::validate(s);
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string(shader) + ": " + std::string(what) + ": " + e.what());
    }
}

/// Throws std::invalid_argument unless the range is >= 0 and the attenuation finite, with a
/// positive constant and non-negative linear and quadratic terms (never a division by zero).
inline void require_point_light(std::string_view shader, float range, const glm::vec3& a) {
    require(range >= 0.0f, shader, "a light range", range, "must be >= 0");
    require(finite(a) && a.x > 0.0f && a.y >= 0.0f && a.z >= 0.0f, shader, "a light attenuation", a,
            "must be finite, constant > 0, linear and quadratic >= 0");
}

}  // namespace detail

}  // namespace tessera::shaders
