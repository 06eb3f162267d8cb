// The scene's geometry: the terrain's patch grid, the sphere, the cube, the full-screen quad and
// the snow points, in D3D11's conventions (left-handed, +y up, front faces clockwise on screen).
//
// Winding: every closed mesh lists its triangles so that, for vertices a, b, c,
// cross(b - a, c - a) points out of the mesh. In a left-handed frame that is exactly "clockwise
// seen from outside", i.e. front-facing under D3D11's default rasterizer state.
#pragma once

#include <cstdint>
#include <type_traits>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include "pipeline/lanes.hpp"

namespace tessera::scene {

/// The seed's VertexIn: position, texture coordinate, normal, over the lane type F (floats only):
/// the lane vertex stage reads N vertices as one MeshVertexT<pipeline::Lanes<N>>.
template <class F>
struct MeshVertexT {
    pipeline::Vec3<F> position;  ///< object space
    pipeline::Vec2<F> tex;       ///< texture coordinate
    pipeline::Vec3<F> normal;    ///< object space, unit
};
using MeshVertex = MeshVertexT<float>;  ///< one vertex
static_assert(std::is_trivially_copyable_v<MeshVertex>);
static_assert(sizeof(MeshVertex) == 8 * sizeof(float));

/// A vertex buffer and an index buffer, drawn with the topology of its use.
struct Mesh {
    std::vector<MeshVertex> vertices;    ///< the vertex buffer
    std::vector<std::uint32_t> indices;  ///< triangles (3 per), patches (4 per) or lines, per mesh
};

/// The terrain: 100 x 100 patches of 1 unit on XZ, centred at the origin.
inline constexpr int terrain_patches_per_side = 100;
inline constexpr int terrain_grid_side = terrain_patches_per_side + 1;  ///< 101 x 101 control points

/// The shared 101 x 101 grid of control points, vertex (i, j) at index j * 101 + i with position
/// (i - 50, 0, j - 50), uv ((x + 50) / 100, (z + 50) / 100) = (i / 100, j / 100), normal (0, 1, 0);
/// and 4 indices per patch, patch (i, j) (x0 = i - 50, z0 = j - 50) at index 4 * (j * 100 + i),
/// its control points in the order (x0, z0), (x1, z0), (x1, z1), (x0, z1).
Mesh terrain_patches();

inline constexpr int sphere_slices = 32;  ///< the sphere's divisions around +y
inline constexpr int sphere_stacks = 16;  ///< the sphere's divisions from pole to pole
/// The sphere: radius 1 centred at the origin, 32 slices x 16 stacks. Vertex (stack k, slice s),
/// k = 0..16 from the top pole (+y) down, s = 0..32 around (s = 32 repeats s = 0 for the seam), at
/// index k * 33 + s: polar angle phi = pi k / 16, azimuth theta = 2 pi s / 32, position = normal =
/// (sin phi cos theta, cos phi, sin phi sin theta), uv (s / 32, k / 16). 33 * 17 = 561 vertices;
/// the pole stacks have one triangle per slice and the others two: 32 * 2 * 15 = 960 triangles.
Mesh sphere();

/// The cube: edge 2 centred at the origin; 6 faces of 4 vertices (24) with the face's outward
/// normal and uv (0, 0) .. (1, 1) across the face, 2 triangles each (36 indices). Face order
/// -z, +z, -x, +x, +y, -y.
Mesh cube();

/// The full-screen quad in pixel units for `orthographic_pixels(width, height)` with identity
/// world and view matrices: corners (-w/2, h/2, 0) uv (0, 0) (top-left), (w/2, h/2, 0) uv (1, 0),
/// (w/2, -h/2, 0) uv (1, 1), (-w/2, -h/2, 0) uv (0, 1), normal (0, 0, -1); two triangles
/// (0, 1, 2) and (0, 2, 3), clockwise on screen. Throws std::invalid_argument for a non-positive
/// size.
Mesh fullscreen_quad(int width, int height);

/// The full-screen triangle that the full-screen passes draw: the quad's rectangle inside one
/// triangle, corners (-w/2, h/2, 0) uv (0, 0), (3w/2, h/2, 0) uv (2, 0) and (-w/2, -3h/2, 0)
/// uv (0, 2), normal (0, 0, -1), clockwise on screen. At every pixel centre it gives the quad's
/// uv, and no diagonal splits the 2 x 2 quads of the screen (the parts beyond the viewport stay
/// inside the guard band, so they are not clipped). Throws std::invalid_argument for a
/// non-positive size.
Mesh fullscreen_triangle(int width, int height);

/// The orthographic projection for `fullscreen_quad` and `fullscreen_triangle`: x in [-w/2, w/2] and y in [-h/2, h/2] fill
/// the viewport; view-space z in [-1, 1] maps to depth [0, 1] (the quad at z = 0 has depth 0.5).
/// Throws std::invalid_argument for a non-positive size.
glm::mat4 orthographic_pixels(int width, int height);

/// The snow: 10,000 points.
inline constexpr int snow_point_count = 10000;
inline constexpr float snow_height = 20.0f;     ///< y wraps modulo this
inline constexpr float snow_fall_speed = 1.0f;  ///< units per second
inline constexpr std::uint32_t snow_seed = 12345;  ///< the xorshift32 state the snow starts from

/// One xorshift32 step (Marsaglia): x ^= x << 13; x ^= x >> 17; x ^= x << 5.
constexpr std::uint32_t xorshift32(std::uint32_t x) {
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    return x;
}

/// The snow at `time` seconds: from state 12345, each draw steps the state and takes
/// r = state / 2^32; per point three draws in the order x, y, z give x = -25 + 50 r,
/// y0 = 20 r, z = -25 + 50 r (computed in double, then rounded to float). At time t the point is
/// at y = (y0 - t) modulo 20, in [0, 20); at t = 0 exactly y0. Throws std::invalid_argument
/// for a non-finite time.
std::vector<glm::vec3> snow_points(float time);

/// The snow points as a point-list mesh (tex 0, normal (0, 1, 0)), indices 0..9999.
Mesh snow_mesh(float time);

}  // namespace tessera::scene
