// The heightmapped patch grid's vertex, hull and domain logic, shared by the seed's
// TessellationQuadShader and DepthShader ("Hull shader: same as TessellationQuadShader",
// "Domain shader: same as TessellationQuadShader"): one place for both.
//
// Patches are docs/scene.md's: four control points c0 (x0, z0), c1 (x1, z0), c2 (x1, z1), c3 (x0, z1);
// a domain location (u, v) is lerp(lerp(c0, c1, u), lerp(c3, c2, u), v); outer factors in
// D3D11's order [0] u = 0 (c0-c3), [1] v = 0 (c0-c1), [2] u = 1 (c1-c2), [3] v = 1 (c3-c2);
// integer partitioning; output topology triangle_ccw, which with this control-point order makes
// the triangles clockwise on screen seen from above, i.e. facing up.
#pragma once

#include <algorithm>
#include <array>
#include <string_view>
#include <type_traits>
#include <utility>

#include <glm/common.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "pipeline/hlsl.hpp"
#include "pipeline/stages.hpp"
#include "pipeline/tessellator.hpp"
#include "pipeline/texture.hpp"
#include "shaders_cpp/shader_common.hpp"

namespace tessera::shaders {

/// The heightmap as the hull and domain stages read it: bilinear, clamp, mip level 0, the
/// filtered value kept in float; height = value * scale (docs/scene.md: 8.0).
struct HeightMap {
    pipeline::TextureView texture;  ///< nothing bound reads as 0: a flat plane
    pipeline::SamplerState sampler = bilinear_clamp_sampler();  ///< bilinear, clamp (docs/scene.md)
    float scale = 8.0f;  ///< world height of a heightmap value of 1

    /// World height at uv (one lane or N): the filtered texel's x times scale.
    template <pipeline::LaneVector<2> UV>
    pipeline::LaneOf<UV> height(const UV& uv) const {
        return texture.SampleLevel(sampler, uv, 0.0f).x * scale;
    }
};

/// The hull shader's "Passed in: Camera position", with docs/scene.md's distance rule: an edge or
/// the centre closer than `distance` to the camera gets `near_factor`, otherwise `far_factor`.
/// The camera is the viewer's, also in the shadow pass.
struct TessellationBuffer {
    glm::vec3 camera_position{0.0f};  ///< the viewer's camera, world space
    float distance = 10.0f;           ///< world units (docs/scene.md: 10)
    float near_factor = 16.0f;        ///< the factor closer than `distance`
    float far_factor = 2.0f;          ///< the factor at or beyond it
};

/// SV_TessFactor and SV_InsideTessFactor of a quad patch, over the lane type F.
template <class F>
struct TessellationFactorsT {
    F edges[4];   ///< SV_TessFactor in D3D11's order: u = 0, v = 0, u = 1, v = 1
    F inside[2];  ///< SV_InsideTessFactor along u and v
};
using TessellationFactors = TessellationFactorsT<float>;  ///< one patch

/// A point of the displaced surface, before a shader picks what its next stage needs, over the
/// lane type F.
template <class F>
struct TerrainPointT {
    pipeline::Vec4<F> clip;    ///< projection * view * world * position
    pipeline::Vec3<F> world;   ///< world-space position (the seed's Position3D)
    pipeline::Vec2<F> tex;     ///< the interpolated texture coordinate, where the heightmap was read
    pipeline::Vec3<F> normal;  ///< interpolated control-point normal, in world space, normalised (0 if zero)
};
using TerrainPoint = TerrainPointT<float>;  ///< one lane

/// The vertex, hull and patch-constant stages of the terrain, and the domain stage's
/// surface point. TessellationQuadShader and DepthShader derive from it and add their own
/// domain outputs and later stages.
struct TerrainTessellation {
    /// InputPatch<.., 4>: the draw's topology must be a 4-control-point patch list.
    static constexpr int input_control_points = 4;
    /// [outputcontrolpoints(4)]: the hull passes the four control points through.
    static constexpr int output_control_points = 4;
    /// [domain("quad")]: domain locations are (u, v).
    static constexpr pipeline::Domain tessellation_domain = pipeline::Domain::Quad;
    /// [partitioning("integer")]: factors round up to whole segments.
    static constexpr pipeline::Partitioning partitioning = pipeline::Partitioning::Integer;
    /// [outputtopology("triangle_ccw")]: with this control-point order, triangles facing up.
    static constexpr pipeline::OutputTopology output_topology = pipeline::OutputTopology::TriangleCCW;

    using ControlPoint = VertexIn;  ///< a control point: the mesh vertex as the vertex stage passes it
    using InputPatch = pipeline::InputPatch<ControlPoint, 4>;    ///< the hull stage's input
    using OutputPatch = pipeline::OutputPatch<ControlPoint, 4>;  ///< the hull's output, the domain's input

    MatrixBuffer matrices;          ///< the pass's: the domain's transform and the hull's frustum
    TessellationBuffer tessellation;  ///< the hull's distance rule
    HeightMap heightmap;              ///< read by the hull (factors) and the domain (displacement)

    /// The vertex shader (one vertex or N): "Alters nothing but is a necessary part of the shader
    /// pipeline."
    template <MeshVertexLanes V>
    VertexInT<VertexLane<V>> vertex(const V& in) const {
        using F = VertexLane<V>;
        return {pipeline::Vec3<F>(in.position), pipeline::Vec2<F>(in.tex), pipeline::Vec3<F>(in.normal)};
    }

    /// The hull shader, per control point (of one patch or N): passes the patch through.
    template <class F>
    VertexInT<F> hull(const pipeline::InputPatch<VertexInT<F>, 4>& patch, int id) const {
        return patch[std::size_t(id)];
    }

    /// The hull shader's patch-constant function (one patch or N): each edge's and the centre's
    /// factor from its distance to the camera; all 0 (the tessellator culls the patch) outside
    /// the frustum.
    template <class F>
    TessellationFactorsT<F> patch_constants(const pipeline::InputPatch<VertexInT<F>, 4>& patch) const {
        using Vec2 = pipeline::Vec2<F>;
        using Vec3 = pipeline::Vec3<F>;
        // (Ours, not the seed's) a patch whose raised box lies wholly outside the pass's
        // frustum gets outer factor 0: the tessellator culls it.
        const pipeline::Mask<F> culled = outside_frustum(patch);
        if (pipeline::all(culled)) return {{F(0.0f), F(0.0f), F(0.0f), F(0.0f)}, {F(0.0f), F(0.0f)}};

        // "Finds the position of the edges by averaging the position of the two adjacent
        // vertices and the position of the centre by averaging the position of two opposite
        // corners", each with its texture coordinate averaged likewise.
        const auto factor_between = [&](int a, int b) {
            const VertexInT<F>& p = patch[std::size_t(a)];
            const VertexInT<F>& q = patch[std::size_t(b)];
            const F f = factor_at<F>(Vec3((p.position + q.position) * 0.5f), Vec2((p.tex + q.tex) * 0.5f));
            return pipeline::select(culled, F(0.0f), f);
        };
        // D3D11's edge order: [0] u = 0 (c0-c3), [1] v = 0 (c0-c1), [2] u = 1 (c1-c2), [3] v = 1 (c3-c2).
        TessellationFactorsT<F> f;
        f.edges[0] = factor_between(0, 3);
        f.edges[1] = factor_between(0, 1);
        f.edges[2] = factor_between(1, 2);
        f.edges[3] = factor_between(3, 2);
        f.inside[0] = f.inside[1] = factor_between(0, 2);
        return f;
    }

    /// The hull's rule for one point (or N): "Samples the heightmap and offsets the edges and
    /// centre by its colour", then "checks the distance ... to the camera and if it is less than
    /// ten, increases the tessellation factor". The point is taken to world space first.
    template <class F>
    F factor_at(pipeline::Vec3<F> position, const pipeline::Vec2<F>& uv) const {
        using Vec3 = pipeline::Vec3<F>;
        using namespace pipeline::hlsl;
        position.y += heightmap.height(uv);
        const Vec3 world = pipeline::xyz(matrices.world * point4(position));
        // glm::distance(world, camera): length(camera - world).
        return pipeline::select(length(Vec3(tessellation.camera_position) - world) < tessellation.distance,
                                F(tessellation.near_factor), F(tessellation.far_factor));
    }

    /// True (per lane) when the patch's box (x, z from its corners, y from the lowest corner to
    /// the highest corner plus the height scale) has all 8 corners outside one plane of the
    /// pass's clip volume (-w <= x <= w, -w <= y <= w, 0 <= z <= w).
    template <class F>
    pipeline::Mask<F> outside_frustum(const pipeline::InputPatch<VertexInT<F>, 4>& patch) const {
        using Vec3 = pipeline::Vec3<F>;
        using Vec4 = pipeline::Vec4<F>;
        // glm::min and glm::max per component: (b < a) ? b : a, (a < b) ? b : a.
        Vec3 lo = patch[0].position, hi = patch[0].position;
        for (int i = 1; i < 4; ++i) {
            const Vec3& p = patch[std::size_t(i)].position;
            for (int k = 0; k < 3; ++k) {
                lo[k] = pipeline::select(p[k] < lo[k], p[k], lo[k]);
                hi[k] = pipeline::select(hi[k] < p[k], p[k], hi[k]);
            }
        }
        hi.y += heightmap.scale > 0.0f ? heightmap.scale : 0.0f;
        lo.y += heightmap.scale < 0.0f ? heightmap.scale : 0.0f;
        const glm::mat4 to_clip = matrices.projection * matrices.view * matrices.world;
        // Per plane: every corner so far is outside it.
        pipeline::Mask<F> outside[6];
        for (int i = 0; i < 8; ++i) {
            const Vec4 c = to_clip * Vec4((i & 1) ? hi.x : lo.x, (i & 2) ? hi.y : lo.y, (i & 4) ? hi.z : lo.z, F(1.0f));
            const pipeline::Mask<F> corner[6] = {c.x < -c.w, c.x > c.w, c.y < -c.w, c.y > c.w, c.z < 0.0f, c.z > c.w};
            for (int k = 0; k < 6; ++k) outside[k] = i == 0 ? corner[k] : pipeline::Mask<F>(outside[k] & corner[k]);
        }
        return pipeline::Mask<F>(outside[0] | outside[1] | outside[2] | outside[3] | outside[4] | outside[5]);
    }

    /// The domain shader, the part both shaders share: the displaced world and clip positions,
    /// texture coordinate and world normal at domain location uv (one lane, or N locations).
    template <pipeline::LaneVector<2> UV>
    TerrainPointT<pipeline::LaneOf<UV>> surface_point(const UV& uv, const OutputPatch& patch) const {
        using pipeline::lerp;
        using F = pipeline::LaneOf<UV>;
        // "Interpolates between the four vertices and finding the correct vertex, normal and
        // texture given the correct coordinate."
        const auto bilerp = [&](auto member) {
            using V = pipeline::Vec<std::remove_cvref_t<decltype(patch[0].*member)>::length(), F>;
            return lerp(lerp(V(patch[0].*member), V(patch[1].*member), uv.x),
                        lerp(V(patch[3].*member), V(patch[2].*member), uv.x), uv.y);
        };
        pipeline::Vec3<F> position = bilerp(&ControlPoint::position);
        const pipeline::Vec2<F> tex = bilerp(&ControlPoint::tex);
        const pipeline::Vec3<F> normal = bilerp(&ControlPoint::normal);
        // "Samples the heightmap and offsets the position of the plane by the colour value of
        // the heightmap multiplied by a modifier."
        position.y += heightmap.height(tex);
        // "Sets the position of the vertex (for light direction calculation) to the vertex
        // position found earlier (stored as Position3D)": in world space, so that lighting in
        // the pixel shader sees the true surface point.
        const pipeline::Vec4<F> world = matrices.world * point4(position);
        return {matrices.projection * (matrices.view * world), pipeline::Vec3<F>(world.x, world.y, world.z), tex,
                world_normal(matrices, normal)};
    }

    /// Throws std::invalid_argument naming the shader and the bad value: non-finite matrices,
    /// camera or height scale; a distance that is negative or NaN; factors outside [1, 64]
    /// (integer partitioning's range); an invalid heightmap sampler.
    void validate(std::string_view shader) const {
        detail::require_finite(shader, matrices);
        detail::require_finite(shader, "the camera position", tessellation.camera_position);
        detail::require(tessellation.distance >= 0.0f, shader, "the tessellation distance", tessellation.distance,
                        "must be >= 0");
        for (const float f : {tessellation.near_factor, tessellation.far_factor}) {
            detail::require(f >= 1.0f && f <= 64.0f, shader, "a tessellation factor", f, "must be in [1, 64]");
        }
        detail::require_finite(shader, "the height scale", heightmap.scale);
        detail::require_sampler(shader, "the heightmap sampler", heightmap.sampler);
    }
};

}  // namespace tessera::shaders
