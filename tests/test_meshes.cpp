// Tests of scene/meshes: counts, layouts, windings (clockwise from outside in D3D11's
// left-handed convention), the full-screen quad and the snow points.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <set>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec4.hpp>

#include "scene/camera.hpp"
#include "scene/meshes.hpp"

using namespace tessera::scene;

namespace {

glm::vec3 face_normal(const Mesh& m, std::size_t t) {
    const glm::vec3 a = m.vertices[m.indices[3 * t]].position;
    const glm::vec3 b = m.vertices[m.indices[3 * t + 1]].position;
    const glm::vec3 c = m.vertices[m.indices[3 * t + 2]].position;
    return glm::cross(b - a, c - a);
}

glm::vec3 centroid(const Mesh& m, std::size_t t) {
    return (m.vertices[m.indices[3 * t]].position + m.vertices[m.indices[3 * t + 1]].position +
            m.vertices[m.indices[3 * t + 2]].position) / 3.0f;
}

/// World -> pixel coordinates of a viewport (origin top-left, y down) for a matrix.
glm::vec2 to_pixels(const glm::mat4& m, glm::vec3 p, float w, float h) {
    const glm::vec4 c = m * glm::vec4(p, 1.0f);
    return {(c.x / c.w * 0.5f + 0.5f) * w, (0.5f - c.y / c.w * 0.5f) * h};
}

/// Twice the signed area in pixel space (y down): positive for clockwise on screen.
float screen_area(glm::vec2 a, glm::vec2 b, glm::vec2 c) {
    return (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y);
}

}  // namespace

TEST_CASE("MeshVertex is the seed's VertexIn: 8 floats, trivially copyable", "[scene][meshes]") {
    STATIC_REQUIRE(std::is_trivially_copyable_v<MeshVertex>);
    STATIC_REQUIRE(sizeof(MeshVertex) == 32);
    STATIC_REQUIRE(offsetof(MeshVertex, tex) == 12);
    STATIC_REQUIRE(offsetof(MeshVertex, normal) == 20);
}

TEST_CASE("the terrain is 101 x 101 control points and 100 x 100 patches of 4", "[scene][meshes]") {
    const Mesh m = terrain_patches();
    REQUIRE(m.vertices.size() == 101u * 101u);
    REQUIRE(m.indices.size() == 100u * 100u * 4u);
    CHECK(m.vertices[0].position == glm::vec3(-50, 0, -50));
    CHECK(m.vertices[0].tex == glm::vec2(0, 0));
    CHECK(m.vertices[100].position == glm::vec3(50, 0, -50));
    CHECK(m.vertices[100].tex == glm::vec2(1, 0));
    CHECK(m.vertices[101 * 101 - 1].position == glm::vec3(50, 0, 50));
    CHECK(m.vertices[101 * 101 - 1].tex == glm::vec2(1, 1));
    CHECK(m.vertices[50 * 101 + 50].position == glm::vec3(0, 0, 0));
    CHECK(m.vertices[50 * 101 + 50].tex == glm::vec2(0.5f, 0.5f));
    for (const MeshVertex& v : m.vertices) {
        CHECK(v.normal == glm::vec3(0, 1, 0));
        CHECK(v.tex.x == (v.position.x + 50.0f) / 100.0f);
        CHECK(v.tex.y == (v.position.z + 50.0f) / 100.0f);
    }
    CHECK(m.indices[0] == 0);
    CHECK(m.indices[1] == 1);
    CHECK(m.indices[2] == 102);
    CHECK(m.indices[3] == 101);
    // Every patch: (x0, z0), (x1, z0), (x1, z1), (x0, z1) with x1 = x0 + 1, z1 = z0 + 1.
    for (int j = 0; j < 100; ++j)
        for (int i = 0; i < 100; ++i) {
            const std::size_t p = std::size_t(j * 100 + i) * 4;
            const glm::vec3 c0 = m.vertices[m.indices[p]].position, c1 = m.vertices[m.indices[p + 1]].position;
            const glm::vec3 c2 = m.vertices[m.indices[p + 2]].position, c3 = m.vertices[m.indices[p + 3]].position;
            const float x0 = float(i - 50), z0 = float(j - 50);
            REQUIRE(c0 == glm::vec3(x0, 0, z0));
            REQUIRE(c1 == glm::vec3(x0 + 1, 0, z0));
            REQUIRE(c2 == glm::vec3(x0 + 1, 0, z0 + 1));
            REQUIRE(c3 == glm::vec3(x0, 0, z0 + 1));
        }
}

TEST_CASE("the sphere: 32 x 16, radius 1, clockwise seen from outside", "[scene][meshes]") {
    const Mesh m = sphere();
    REQUIRE(m.vertices.size() == 33u * 17u);
    REQUIRE(m.indices.size() == 960u * 3u);
    for (const MeshVertex& v : m.vertices) {
        CHECK(glm::length(v.position) == Approx(1.0).margin(1e-6));
        CHECK(v.normal == v.position);
    }
    CHECK(m.vertices.front().position == glm::vec3(0, 1, 0));
    CHECK(m.vertices.back().position == glm::vec3(0, -1, 0));
    // The seam column s = 32 repeats s = 0 with u = 1.
    for (int k = 0; k <= 16; ++k) {
        CHECK(m.vertices[std::size_t(k * 33 + 32)].position == m.vertices[std::size_t(k * 33)].position);
        CHECK(m.vertices[std::size_t(k * 33 + 32)].tex == glm::vec2(1.0f, float(k) / 16.0f));
    }
    for (std::uint32_t i : m.indices) REQUIRE(i < m.vertices.size());
    // Left-handed frame: a triangle a, b, c is clockwise seen from the side that
    // cross(b - a, c - a) points to. Outward for every triangle, and none degenerate.
    for (std::size_t t = 0; t < m.indices.size() / 3; ++t) {
        const glm::vec3 n = face_normal(m, t);
        REQUIRE(glm::length(n) > 1e-4f);
        REQUIRE(glm::dot(n, centroid(m, t)) > 0.0f);
    }
}

TEST_CASE("the sphere's front faces are clockwise on screen through the default camera", "[scene][meshes]") {
    const Mesh m = sphere();
    const Camera camera;
    const glm::vec3 offset(3.0f, 3.5f, 3.0f);  // about where the frame puts it
    const glm::mat4 vp = camera.projection(1280.0f / 720.0f) * camera.view();
    int front = 0, back = 0;
    for (std::size_t t = 0; t < m.indices.size() / 3; ++t) {
        const glm::vec3 a = m.vertices[m.indices[3 * t]].position + offset;
        const glm::vec3 b = m.vertices[m.indices[3 * t + 1]].position + offset;
        const glm::vec3 c = m.vertices[m.indices[3 * t + 2]].position + offset;
        // Facing the camera or not, from the sphere's geometry (not from the winding under test).
        const glm::vec3 centre = (a + b + c) / 3.0f;
        const float facing = glm::dot(glm::normalize(centre - offset), glm::normalize(camera.position() - centre));
        if (std::fabs(facing) < 0.05f) continue;  // silhouette
        const float area = screen_area(to_pixels(vp, a, 1280, 720), to_pixels(vp, b, 1280, 720),
                                       to_pixels(vp, c, 1280, 720));
        if (facing > 0) {
            ++front;
            REQUIRE(area > 0.0f);
        } else {
            ++back;
            REQUIRE(area < 0.0f);
        }
    }
    CHECK(front > 300);
    CHECK(back > 300);
}

TEST_CASE("the cube: edge 2, 24 vertices, per-face normals, clockwise from outside", "[scene][meshes]") {
    const Mesh m = cube();
    REQUIRE(m.vertices.size() == 24u);
    REQUIRE(m.indices.size() == 36u);
    std::set<std::pair<int, int>> normals;  // (axis, sign)
    for (std::size_t f = 0; f < 6; ++f) {
        const glm::vec3 n = m.vertices[f * 4].normal;
        int axis = -1;
        for (int k = 0; k < 3; ++k)
            if (n[k] != 0.0f) axis = k;
        REQUIRE(axis >= 0);
        normals.insert({axis, n[axis] > 0 ? 1 : -1});
        for (std::size_t v = f * 4; v < f * 4 + 4; ++v) {
            CHECK(m.vertices[v].normal == n);
            CHECK(glm::dot(m.vertices[v].position, n) == 1.0f);  // on the face plane
            for (int k = 0; k < 3; ++k) CHECK(std::fabs(m.vertices[v].position[k]) == 1.0f);
        }
        CHECK(m.vertices[f * 4].tex == glm::vec2(0, 0));
        CHECK(m.vertices[f * 4 + 2].tex == glm::vec2(1, 1));
    }
    CHECK(normals.size() == 6u);
    for (std::size_t t = 0; t < 12; ++t) {
        const glm::vec3 n = face_normal(m, t);
        const glm::vec3 vn = m.vertices[m.indices[3 * t]].normal;
        CHECK(glm::dot(n, vn) == 4.0f);  // outward, and each triangle half of a 2 x 2 face
    }
}

TEST_CASE("the full-screen quad covers the viewport, uv (0, 0) at the top-left", "[scene][meshes]") {
    const Mesh m = fullscreen_quad(1280, 720);
    REQUIRE(m.vertices.size() == 4u);
    REQUIRE(m.indices == std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3});
    const glm::mat4 p = orthographic_pixels(1280, 720);
    const glm::vec2 expected_pixels[4] = {{0, 0}, {1280, 0}, {1280, 720}, {0, 720}};
    const glm::vec2 expected_uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    for (int k = 0; k < 4; ++k) {
        const glm::vec2 px = to_pixels(p, m.vertices[std::size_t(k)].position, 1280, 720);
        CHECK(px.x == expected_pixels[k].x);
        CHECK(px.y == expected_pixels[k].y);
        CHECK(m.vertices[std::size_t(k)].tex == expected_uv[k]);
        const glm::vec4 clip = p * glm::vec4(m.vertices[std::size_t(k)].position, 1.0f);
        CHECK(clip.z / clip.w == 0.5f);
    }
    for (int t = 0; t < 2; ++t) {
        const auto& v = m.vertices;
        const float area = screen_area(to_pixels(p, v[m.indices[std::size_t(3 * t)]].position, 1280, 720),
                                       to_pixels(p, v[m.indices[std::size_t(3 * t + 1)]].position, 1280, 720),
                                       to_pixels(p, v[m.indices[std::size_t(3 * t + 2)]].position, 1280, 720));
        CHECK(area == 1280.0f * 720.0f);  // clockwise, half the screen each
    }
    CHECK_THROWS_AS(fullscreen_quad(0, 720), std::invalid_argument);
    CHECK_THROWS_AS(orthographic_pixels(1280, -1), std::invalid_argument);
}

TEST_CASE("the full-screen triangle holds the viewport, with the quad's uv at its corners", "[scene][meshes]") {
    const Mesh m = fullscreen_triangle(1280, 720);
    REQUIRE(m.vertices.size() == 3u);
    REQUIRE(m.indices == std::vector<std::uint32_t>{0, 1, 2});
    const glm::mat4 p = orthographic_pixels(1280, 720);
    const glm::vec2 expected_pixels[3] = {{0, 0}, {2560, 0}, {0, 1440}};
    const glm::vec2 expected_uv[3] = {{0, 0}, {2, 0}, {0, 2}};
    glm::vec2 px[3];
    for (int k = 0; k < 3; ++k) {
        px[k] = to_pixels(p, m.vertices[std::size_t(k)].position, 1280, 720);
        CHECK(px[k].x == expected_pixels[k].x);
        CHECK(px[k].y == expected_pixels[k].y);
        CHECK(m.vertices[std::size_t(k)].tex == expected_uv[k]);
        const glm::vec4 clip = p * glm::vec4(m.vertices[std::size_t(k)].position, 1.0f);
        CHECK(clip.z / clip.w == 0.5f);
    }
    // Clockwise, as the quad's triangles; its hypotenuse passes through the far corner (1280, 720).
    CHECK(screen_area(px[0], px[1], px[2]) == 2.0f * 1280.0f * 1440.0f);
    CHECK_THROWS_AS(fullscreen_triangle(1280, 0), std::invalid_argument);
}

TEST_CASE("xorshift32 is Marsaglia's 13, 17, 5", "[scene][meshes]") {
    STATIC_REQUIRE(xorshift32(12345u) == 3336926330u);
    STATIC_REQUIRE(xorshift32(3336926330u) == 1697253807u);
    STATIC_REQUIRE(xorshift32(1697253807u) == 2816511904u);
}

TEST_CASE("the snow: 10,000 points from xorshift32, falling and wrapping", "[scene][meshes]") {
    const std::vector<glm::vec3> p = snow_points(0.0f);
    REQUIRE(p.size() == 10000u);
    CHECK(p[0].x == Approx(13.846935).margin(1e-6));
    CHECK(p[0].y == Approx(7.903454).margin(1e-6));
    CHECK(p[0].z == Approx(7.788514).margin(1e-6));
    CHECK(p[0].x == float(-25.0 + 50.0 * (3336926330.0 / 4294967296.0)));
    CHECK(p[0].y == float(20.0 * (1697253807.0 / 4294967296.0)));
    CHECK(p[0].z == float(-25.0 + 50.0 * (2816511904.0 / 4294967296.0)));
    // The second point continues the same sequence.
    const std::uint32_t s4 = xorshift32(2816511904u);
    CHECK(p[1].x == float(-25.0 + 50.0 * (double(s4) / 4294967296.0)));
    for (const glm::vec3& q : p) {
        REQUIRE(q.x >= -25.0f);
        REQUIRE(q.x < 25.0f);
        REQUIRE(q.y >= 0.0f);
        REQUIRE(q.y < 20.0f);
        REQUIRE(q.z >= -25.0f);
        REQUIRE(q.z < 25.0f);
    }
    // Falling at 1 unit/s; y wraps modulo 20; x and z never change.
    const std::vector<glm::vec3> later = snow_points(8.5f);
    for (std::size_t i = 0; i < p.size(); ++i) {
        REQUIRE(later[i].x == p[i].x);
        REQUIRE(later[i].z == p[i].z);
        const float expected = p[i].y >= 8.5f ? p[i].y - 8.5f : p[i].y - 8.5f + 20.0f;
        REQUIRE(later[i].y == Approx(expected).margin(1e-5));
        REQUIRE(later[i].y >= 0.0f);
        REQUIRE(later[i].y < 20.0f);
    }
    CHECK(snow_points(-3.0f)[0].y == Approx(10.903454).margin(1e-5));  // rises going back in time
    const std::vector<glm::vec3> full_cycle = snow_points(20.0f);
    for (std::size_t i = 0; i < p.size(); ++i) REQUIRE(full_cycle[i].y == Approx(p[i].y).margin(1e-5));
    CHECK_THROWS_AS(snow_points(std::nanf("")), std::invalid_argument);
    CHECK_THROWS_AS(snow_points(INFINITY), std::invalid_argument);

    const Mesh mesh = snow_mesh(0.0f);
    REQUIRE(mesh.vertices.size() == 10000u);
    REQUIRE(mesh.indices.size() == 10000u);
    CHECK(mesh.vertices[0].position == p[0]);
    CHECK(mesh.indices[9999] == 9999u);
}
