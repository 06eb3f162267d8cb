// TessellationQuadShader: hull factors and culling, domain, the geometry stage's tangent frame,
// normal mapping, the point light on Position3D, the shadow term, and terrain drawn end to end.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "pipeline/pipeline.hpp"
#include "scene/camera.hpp"
#include "shader_harness.hpp"
#include "shaders_cpp/tessellation_quad_shader.hpp"

using namespace tessera;
using shaders::TessellationQuadShader;
using shaders::VertexIn;

namespace {

using Patch = shaders::TerrainTessellation::InputPatch;

/// A patch with docs/scene.md's control-point order c0 (x0, z0), c1 (x1, z0), c2 (x1, z1), c3 (x0, z1)
/// and the given texture coordinates at c0 and c2.
Patch patch(float x0, float z0, float x1, float z1, glm::vec2 t0 = {0, 0}, glm::vec2 t2 = {1, 1}) {
    const glm::vec3 n(0, 1, 0);
    return {{VertexIn{{x0, 0, z0}, {t0.x, t0.y}, n}, VertexIn{{x1, 0, z0}, {t2.x, t0.y}, n},
             VertexIn{{x1, 0, z1}, {t2.x, t2.y}, n}, VertexIn{{x0, 0, z1}, {t0.x, t2.y}, n}}};
}

/// 2 x 1 heightmap 0, 1: bilinear with clamp gives value u * 2 - 0.5 for u in [0.25, 0.75].
raster::Surface gradient_heightmap() { return test::r32(2, 1, {0.0f, 1.0f}); }

void check_factors(const shaders::TessellationFactors& f, std::array<float, 4> edges, float inside) {
    for (int i = 0; i < 4; ++i) {
        INFO("edge " << i);
        CHECK(f.edges[i] == edges[std::size_t(i)]);
    }
    CHECK(f.inside[0] == inside);
    CHECK(f.inside[1] == inside);
}

void check_orthonormal(const TessellationQuadShader::PixelIn& v) {
    CHECK(glm::length(v.normal) == Approx(1.0f).margin(1e-6));
    CHECK(glm::length(v.tangent) == Approx(1.0f).margin(1e-6));
    CHECK(glm::length(v.binormal) == Approx(1.0f).margin(1e-6));
    CHECK(glm::dot(v.normal, v.tangent) == Approx(0.0f).margin(1e-6));
    CHECK(glm::dot(v.normal, v.binormal) == Approx(0.0f).margin(1e-6));
    CHECK(glm::dot(v.tangent, v.binormal) == Approx(0.0f).margin(1e-6));
}

std::vector<TessellationQuadShader::PixelIn> run_geometry(const TessellationQuadShader& s,
                                                          const std::array<TessellationQuadShader::DomainOut, 3>& tri) {
    return test::run_geometry<pipeline::TriangleStream<TessellationQuadShader::PixelIn>>(s, tri);
}

std::array<TessellationQuadShader::DomainOut, 3> triangle(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2) {
    // Texture coordinates as on the terrain: u with x, v with z.
    const auto v = [](glm::vec3 p) {
        return TessellationQuadShader::DomainOut{glm::vec4(p, 1.0f), {p.x, p.z}, {0, 1, 0}, p, glm::vec4(0.0f)};
    };
    return {v(p0), v(p1), v(p2)};
}

TessellationQuadShader::PixelIn flat_pixel(glm::vec3 position3D) {
    return {glm::vec4(0.0f), {0.5f, 0.5f}, {0, 1, 0}, {1, 0, 0}, {0, 0, 1}, position3D, glm::vec4(0.0f)};
}

}  // namespace

TEST_CASE("TessellationQuadShader hull: factor 16 closer than 10 to the camera, with the heightmap offset", "[shaders]") {
    const raster::Surface heights = gradient_heightmap();
    TessellationQuadShader s;
    s.heightmap.texture = heights;  // scale 8: the u = 0 edge stays at 0, the u = 1 edge rises to 8
    // The patch x, z in [0, 1] with u from 0.25 to 0.75: edge midpoints raised to
    // [0] (0, 0, 0.5) [1] (0.5, 4, 0) [2] (1, 8, 0.5) [3] (0.5, 4, 1), centre (0.5, 4, 0.5).
    const Patch p = patch(0, 0, 1, 1, {0.25f, 0.0f}, {0.75f, 1.0f});

    SECTION("the u = 1 edge at 9.99 gets 16, everything else 2") {
        s.tessellation.camera_position = glm::vec3(1.0f, 8.0f, 0.5f - 9.99f);
        check_factors(s.patch_constants(p), {2, 2, 16, 2}, 2);
    }
    SECTION("at 10.01 it gets 2") {
        s.tessellation.camera_position = glm::vec3(1.0f, 8.0f, 0.5f - 10.01f);
        check_factors(s.patch_constants(p), {2, 2, 2, 2}, 2);
    }
    SECTION("each edge and the centre by its own raised point") {
        const std::array<glm::vec3, 5> points{glm::vec3(0, 0, 0.5f), glm::vec3(0.5f, 4, 0), glm::vec3(1, 8, 0.5f),
                                              glm::vec3(0.5f, 4, 1), glm::vec3(0.5f, 4, 0.5f)};
        // From 0.3 straight above each point, with distance 0.4: every other point is at
        // least 0.58 away.
        s.tessellation.distance = 0.4f;
        for (int i = 0; i < 5; ++i) {
            INFO("point " << i);
            s.tessellation.camera_position = points[std::size_t(i)] + glm::vec3(0, 0.3f, 0);
            const auto f = s.patch_constants(p);
            for (int e = 0; e < 4; ++e) CHECK(f.edges[e] == (e == i ? 16.0f : 2.0f));
            CHECK(f.inside[0] == (i == 4 ? 16.0f : 2.0f));
            CHECK(f.inside[1] == f.inside[0]);
        }
    }
    SECTION("the distance and factors are constants") {
        s.tessellation = {glm::vec3(1.0f, 8.0f, 0.5f - 9.99f), 9.0f, 7.0f, 3.0f};
        check_factors(s.patch_constants(p), {3, 3, 3, 3}, 3);
        s.tessellation.distance = 11.0f;
        // Distances: [0] 12.84, [1] 10.31, [2] 9.99, [3] 11.24, centre 10.77.
        check_factors(s.patch_constants(p), {3, 7, 7, 3}, 7);
    }
}

TEST_CASE("TessellationQuadShader hull: a patch wholly outside the frustum gets outer factor 0", "[shaders]") {
    TessellationQuadShader s;
    const scene::Camera camera;  // (0, 6, -10) looking down 15 degrees towards +z
    s.matrices.view = camera.view();
    s.matrices.projection = camera.projection();
    s.tessellation.camera_position = camera.position();

    const auto culled = [&](const Patch& p) {
        const auto f = s.patch_constants(p);
        return f.edges[0] == 0.0f && f.edges[1] == 0.0f && f.edges[2] == 0.0f && f.edges[3] == 0.0f;
    };
    CHECK_FALSE(culled(patch(0, 0, 1, 1)));       // in front of the camera
    CHECK(culled(patch(0, -30, 1, -29)));         // behind it
    CHECK(culled(patch(60, 10, 61, 11)));         // far to the right
    CHECK(culled(patch(0, 120, 1, 121)));         // beyond the far plane
    // Below the bottom of the view but its raised box (y up to 8) reaches into it: kept.
    CHECK_FALSE(culled(patch(0, -4, 1, -3)));
    s.heightmap.scale = 0.0f;  // the same patch flat: its box is below the view
    CHECK(culled(patch(0, -4, 1, -3)));

    // Through the pipeline the tessellator culls it.
    s.heightmap.scale = 8.0f;
    std::vector<VertexIn> vertices;
    for (const Patch& p : {patch(0, 0, 1, 1), patch(0, -30, 1, -29)})
        for (const VertexIn& v : p.points) vertices.push_back(v);
    test::ShaderTarget t(32, 18);
    pipeline::Renderer r;
    const auto stats = r.draw(s, std::span<const VertexIn>(vertices),
                              test::scene_state(32, 18, pipeline::PrimitiveTopology::patch_list(4)), t.targets);
    CHECK(stats.primitives == 2);
    CHECK(stats.patches_culled == 1);
}

TEST_CASE("TessellationQuadShader domain: bilinear position, uv and normal, height added, Position3D in world space",
          "[shaders]") {
    const raster::Surface heights = gradient_heightmap();
    TessellationQuadShader s;
    s.heightmap.texture = heights;
    s.matrices.world = glm::translate(glm::mat4(1.0f), glm::vec3(10.0f, 0.0f, 0.0f));
    Patch p = patch(0, 0, 1, 1, {0.25f, 0.0f}, {0.75f, 1.0f});
    p[2].normal = glm::vec3(0, 3, 0);  // a normal that must be interpolated and normalised

    const auto d = s.domain({}, glm::vec2(0.5f, 0.25f), p);
    // u = 0.5, v = 0.25: (0.5, 0, 0.25), tex (0.5, 0.25), height (0.5 * 2 - 0.5) * 8 = 4.
    CHECK(d.tex == glm::vec2(0.5f, 0.25f));
    CHECK(d.position3D == glm::vec3(10.5f, 4.0f, 0.25f));
    CHECK(d.position == glm::vec4(10.5f, 4.0f, 0.25f, 1.0f));  // identity view and projection
    CHECK(d.normal == glm::vec3(0, 1, 0));
    // At a corner exactly that corner, raised: c3 (0, 0, 1) with u = 0.25 -> height 0.
    CHECK(s.domain({}, glm::vec2(0.0f, 1.0f), p).position3D == glm::vec3(10.0f, 0.0f, 1.0f));
    CHECK(s.domain({}, glm::vec2(1.0f, 0.0f), p).position3D == glm::vec3(11.0f, 8.0f, 0.0f));
    // Light 0's clip position of the world point.
    s.light_matrices.light_view = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, -1.0f, 0.0f));
    CHECK(s.domain({}, glm::vec2(0.5f, 0.25f), p).light_view_position == glm::vec4(10.5f, 3.0f, 0.25f, 1.0f));
}

TEST_CASE("TessellationQuadShader geometry: the undisplaced plane's frame, the same on every slope", "[shaders]") {
    TessellationQuadShader s;
    const std::array<std::array<glm::vec3, 3>, 5> tris{{
        {glm::vec3(0, 0, 0), glm::vec3(0, 0, 1), glm::vec3(1, 1, 0)},            // rising to +x
        {glm::vec3(0, 0, 0), glm::vec3(0, 2, 1), glm::vec3(1, 0, 0)},            // rising to +z
        {glm::vec3(0, 1, 0), glm::vec3(0, 0, 1), glm::vec3(1, 0.5f, 0)},         // falling to +z
        {glm::vec3(2, 5, 2), glm::vec3(2.5f, 4, 3), glm::vec3(3, 6, 2.2f)},
        {glm::vec3(1, 1, 1), glm::vec3(1, 1, 1), glm::vec3(1, 1, 1)},            // zero area
    }};
    SECTION("identity world: exactly tangent +x, normal +y, binormal +z") {
        for (const auto& t : tris) {
            const auto out = run_geometry(s, triangle(t[0], t[1], t[2]));
            REQUIRE(out.size() == 3);
            for (const auto& v : out) {
                CHECK(v.tangent == glm::vec3(1, 0, 0));
                CHECK(v.normal == glm::vec3(0, 1, 0));
                CHECK(v.binormal == glm::vec3(0, 0, 1));
            }
        }
        // Positions, texture coordinates and Position3D pass through.
        const auto out = run_geometry(s, triangle({0, 0, 0}, {0, 0, 1}, {1, 1, 0}));
        CHECK(out[2].position == glm::vec4(1, 1, 0, 1));
        CHECK(out[2].tex == glm::vec2(1, 0));
        CHECK(out[2].position3D == glm::vec3(1, 1, 0));
    }
    SECTION("through the world matrix: rotated with the plane, the normal perpendicular under any scale") {
        // 90 degrees about +y (x -> -z, z -> +x in this left-handed world), scaled 2.
        s.matrices.world = glm::scale(glm::rotate(glm::mat4(1.0f), glm::radians(90.0f), glm::vec3(0, 1, 0)),
                                      glm::vec3(2.0f));
        const auto v = run_geometry(s, triangle(tris[0][0], tris[0][1], tris[0][2]))[0];
        check_orthonormal(v);
        const glm::vec3 x = glm::normalize(glm::mat3(s.matrices.world) * glm::vec3(1, 0, 0));
        const glm::vec3 z = glm::normalize(glm::mat3(s.matrices.world) * glm::vec3(0, 0, 1));
        CHECK(glm::length(v.tangent - x) < 1e-6f);
        CHECK(glm::length(v.binormal - z) < 1e-6f);
        CHECK(glm::length(v.normal - glm::vec3(0, 1, 0)) < 1e-6f);
        // Stretched along x and tilted: the normal is still perpendicular to the plane's axes.
        s.matrices.world = glm::scale(glm::rotate(glm::mat4(1.0f), 0.3f, glm::vec3(0, 0, 1)), glm::vec3(3, 1, 1));
        const auto w = run_geometry(s, triangle(tris[0][0], tris[0][1], tris[0][2]))[0];
        const glm::mat3 m(s.matrices.world);
        CHECK(std::fabs(glm::dot(w.normal, m * glm::vec3(1, 0, 0))) < 1e-6f);
        CHECK(std::fabs(glm::dot(w.normal, m * glm::vec3(0, 0, 1))) < 1e-6f);
        CHECK(glm::dot(w.normal, m * glm::vec3(0, 1, 0)) > 0.0f);
        CHECK(glm::length(w.normal) == Approx(1.0f));
    }
}

TEST_CASE("TessellationQuadShader geometry, the seed's rule: face normal, binormal = normal x up", "[shaders]") {
    TessellationQuadShader s;
    s.tangent_rule = shaders::TangentRule::Seed;
    const float a = std::sqrt(0.5f);
    SECTION("a slope rising towards +x: the frame turns with the slope (tangent -x, binormal -z)") {
        const auto out = run_geometry(s, triangle({0, 0, 0}, {0, 0, 1}, {1, 1, 0}));
        REQUIRE(out.size() == 3);
        for (const auto& v : out) {
            check_orthonormal(v);
            CHECK(v.normal.x == Approx(-a));
            CHECK(v.normal.y == Approx(a));
            CHECK(v.normal.z == Approx(0.0f).margin(1e-7));
            CHECK(v.binormal.x == Approx(0.0f).margin(1e-7));
            CHECK(v.binormal.z == Approx(-1.0f));
            CHECK(v.tangent.x == Approx(-a));
            CHECK(v.tangent.y == Approx(-a));
        }
    }
    SECTION("a flat triangle: normal parallel to up, binormal +z, no NaN") {
        const auto out = run_geometry(s, triangle({0, 2, 0}, {0, 2, 1}, {1, 2, 0}));
        REQUIRE(out.size() == 3);
        CHECK(out[0].normal == glm::vec3(0, 1, 0));
        CHECK(out[0].tangent == glm::vec3(1, 0, 0));
        CHECK(out[0].binormal == glm::vec3(0, 0, 1));
    }
    SECTION("a zero-area triangle takes the vertices' normal; one facing down stays finite") {
        auto out = run_geometry(s, triangle({1, 1, 1}, {1, 1, 1}, {1, 1, 1}));
        REQUIRE(out.size() == 3);
        CHECK(out[0].normal == glm::vec3(0, 1, 0));
        check_orthonormal(out[0]);
        out = run_geometry(s, triangle({0, 0, 0}, {1, 0, 0}, {0, 0, 1}));
        CHECK(out[0].normal == glm::vec3(0, -1, 0));
        CHECK(test::finite(out[0].tangent));
        check_orthonormal(out[0]);
    }
}

TEST_CASE("TessellationQuadShader normal mapping: a map tilting every normal towards +x moves the brightness",
          "[shaders]") {
    const float pi = 3.14159265358979f;
    const float tilt = pi / 6.0f;  // 30 degrees towards +x
    const raster::Surface white = test::solid_rgba(1, 1, glm::vec4(1.0f));
    const raster::Surface flat_map = test::solid_rgba(1, 1, glm::vec4(0.5f, 1.0f, 0.5f, 1.0f));
    const raster::Surface tilted_map =
        test::solid_rgba(1, 1, glm::vec4(0.5f + 0.5f * std::sin(tilt), 0.5f + 0.5f * std::cos(tilt), 0.5f, 1.0f));
    TessellationQuadShader s;
    s.texture = white;
    s.light.ambient_colour = glm::vec3(0.0f);
    s.light.diffuse_colour = glm::vec3(1.0f);
    const auto brightness = [&](const raster::Surface& map, glm::vec3 light_travel) {
        s.normal_map = map;
        s.light.light_direction = glm::normalize(light_travel);
        return test::call_pixel(s, flat_pixel(glm::vec3(0.0f))).x;
    };
    // Light 45 degrees up from +x, from -x, and from +z.
    const glm::vec3 from_plus_x(-1, -1, 0), from_minus_x(1, -1, 0), from_plus_z(0, -1, -1);
    const float flat = brightness(flat_map, from_plus_x);
    CHECK(flat == Approx(std::cos(pi / 4.0f)).epsilon(1e-5));
    CHECK(brightness(flat_map, from_minus_x) == Approx(flat).epsilon(1e-6));
    // Tilted towards +x: 15 degrees from the light on the +x side, 75 from the -x one.
    CHECK(brightness(tilted_map, from_plus_x) == Approx(std::cos(pi / 12.0f)).epsilon(1e-5));
    CHECK(brightness(tilted_map, from_minus_x) == Approx(std::cos(5.0f * pi / 12.0f)).epsilon(1e-5));
    // From +z the tilt is sideways: cos 45 * cos 30.
    CHECK(brightness(tilted_map, from_plus_z) == Approx(std::cos(pi / 4.0f) * std::cos(tilt)).epsilon(1e-5));
}

TEST_CASE("TessellationQuadShader pixel: the seed's lighting steps by hand", "[shaders]") {
    const raster::Surface texture = test::solid_rgba(1, 1, glm::vec4(0.5f, 1.0f, 0.25f, 1.0f));
    const raster::Surface flat_map = test::solid_rgba(1, 1, glm::vec4(0.5f, 1.0f, 0.5f, 1.0f));
    TessellationQuadShader s;
    s.texture = texture;
    s.normal_map = flat_map;
    s.light.ambient_colour = glm::vec3(0.1f);
    s.light.diffuse_colour = glm::vec3(0.8f, 0.4f, 1.0f);

    SECTION("a point light (direction 0) lights from light position - Position3D") {
        s.light.light_direction = glm::vec3(0.0f);
        s.light.light_position = glm::vec3(1.0f, 5.0f, 7.0f);
        // Position3D (1, 2, 3): to the light (0, 3, 4) / 5, intensity 0.6.
        const glm::vec4 c = test::call_pixel(s, flat_pixel(glm::vec3(1.0f, 2.0f, 3.0f)));
        CHECK(c.x == Approx((0.1f + 0.8f * 0.6f) * 0.5f));
        CHECK(c.y == Approx((0.1f + 0.4f * 0.6f) * 1.0f));
        CHECK(c.z == Approx(std::min(1.0f, 0.1f + 1.0f * 0.6f) * 0.25f));
        CHECK(c.w == 1.0f);
        // Under the light's level the light is behind the surface: ambient only.
        const glm::vec4 below = test::call_pixel(s, flat_pixel(glm::vec3(1.0f, 6.0f, 3.0f)));
        CHECK(below == glm::vec4(0.1f * 0.5f, 0.1f, 0.1f * 0.25f, 1.0f));
        // At the light itself: ambient only, no NaN.
        CHECK(test::call_pixel(s, flat_pixel(s.light.light_position)) == below);
    }
    SECTION("a point light's attenuation and range apply (light 1's rule)") {
        s.light.light_direction = glm::vec3(0.0f);
        s.light.light_position = glm::vec3(1.0f, 5.0f, 7.0f);
        s.light.attenuation = glm::vec3(1.0f, 0.125f, 0.0f);
        s.light.range = 5.0f;
        // Distance 5: intensity 0.6 times 1 / (1 + 0.125 * 5).
        const float lit = 0.6f / 1.625f;
        const glm::vec4 c = test::call_pixel(s, flat_pixel(glm::vec3(1.0f, 2.0f, 3.0f)));
        CHECK(c.x == Approx((0.1f + 0.8f * lit) * 0.5f));
        CHECK(c.z == Approx((0.1f + 1.0f * lit) * 0.25f));
        // Just beyond its range: ambient only.
        s.light.range = 4.99f;
        CHECK(test::call_pixel(s, flat_pixel(glm::vec3(1.0f, 2.0f, 3.0f))) ==
              glm::vec4(0.1f * 0.5f, 0.1f, 0.1f * 0.25f, 1.0f));
        // A zero constant term is refused before any work.
        s.light.attenuation = glm::vec3(0.0f, 0.125f, 0.0f);
        CHECK_THROWS_WITH(s.validate(), Catch::Contains("attenuation"));
    }
    SECTION("a directional light lights from -direction; light from below gives ambient only") {
        s.light.light_direction = glm::vec3(0.0f, -1.0f, 0.0f);
        const glm::vec4 c = test::call_pixel(s, flat_pixel(glm::vec3(3.0f)));
        CHECK(c == glm::vec4(std::min(1.0f, 0.1f + 0.8f) * 0.5f, std::min(1.0f, 0.1f + 0.4f), 1.0f * 0.25f, 1.0f));
        s.light.light_direction = glm::vec3(0.0f, 1.0f, 0.0f);
        CHECK(test::call_pixel(s, flat_pixel(glm::vec3(3.0f))) == glm::vec4(0.1f * 0.5f, 0.1f, 0.1f * 0.25f, 1.0f));
    }
    SECTION("in light 0's shadow: ambient only; outside the shadow map: lit") {
        const raster::Surface shadow_map = test::r32(1, 1, {0.25f});
        s.shadow.depth = shadow_map;
        s.light.light_direction = glm::vec3(0.0f, -1.0f, 0.0f);
        auto in = flat_pixel(glm::vec3(0.0f));
        in.light_view_position = glm::vec4(0.0f, 0.0f, 0.5f, 1.0f);  // behind the occluder at 0.25
        CHECK(test::call_pixel(s, in) == glm::vec4(0.1f * 0.5f, 0.1f, 0.1f * 0.25f, 1.0f));
        in.light_view_position = glm::vec4(0.0f, 0.0f, 0.2f, 1.0f);  // in front of it
        CHECK(test::call_pixel(s, in).x == std::min(1.0f, 0.1f + 0.8f) * 0.5f);
        in.light_view_position = glm::vec4(1.5f, 0.0f, 0.5f, 1.0f);  // outside the map
        CHECK(test::call_pixel(s, in).x == std::min(1.0f, 0.1f + 0.8f) * 0.5f);
    }
}

namespace {

/// n x n patches of 1 unit from (x0, z0), 4 control points each (no index buffer), uv as on
/// docs/scene.md's plane.
std::vector<VertexIn> patch_grid(int x0, int z0, int n) {
    std::vector<VertexIn> v;
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            const Patch p = patch(float(x0 + i), float(z0 + j), float(x0 + i + 1), float(z0 + j + 1));
            for (VertexIn c : p.points) {
                c.tex = glm::vec2((c.position.x + 50.0f) / 100.0f, (c.position.z + 50.0f) / 100.0f);
                v.push_back(c);
            }
        }
    }
    return v;
}

/// Looking straight down on the plane, orthographic 8 x 8 units on a 32 x 32 target: pixel
/// (px, py) sees world x = -4 + (px + 0.5) / 4, z = 4 - (py + 0.5) / 4.
struct TopDown {
    raster::Surface heights = test::r32(2, 2, {0.25f, 0.25f, 0.25f, 0.25f});  // 2 units high
    raster::Surface white = test::solid_rgba(1, 1, glm::vec4(1.0f));
    raster::Surface flat_map = test::solid_rgba(1, 1, glm::vec4(0.5f, 1.0f, 0.5f, 1.0f));
    TessellationQuadShader shader;
    TopDown() {
        shader.heightmap.texture = heights;
        shader.texture = white;
        shader.normal_map = flat_map;
        shader.matrices.view = glm::lookAt(glm::vec3(0, 10, 0), glm::vec3(0, 0, 0), glm::vec3(0, 0, 1));
        shader.matrices.projection = glm::ortho(-4.0f, 4.0f, -4.0f, 4.0f, 1.0f, 20.0f);
        shader.tessellation.camera_position = glm::vec3(0, 100, 0);  // far: factor 2 everywhere
    }
    static glm::vec3 world(int px, int py) { return {-4.0f + (float(px) + 0.5f) / 4.0f, 2.0f, 4.0f - (float(py) + 0.5f) / 4.0f}; }
};

}  // namespace

TEST_CASE("TessellationQuadShader end to end: 4 x 4 patches cover their pixels, face up and are lit", "[shaders]") {
    TopDown scene;
    scene.shader.light.ambient_colour = glm::vec3(0.2f);
    scene.shader.light.diffuse_colour = glm::vec3(0.5f);
    scene.shader.light.light_direction = glm::vec3(0, -1, 0);
    scene.shader.validate();
    const std::vector<VertexIn> grid = patch_grid(-2, -2, 4);
    test::ShaderTarget t(32, 32);
    pipeline::Renderer r;
    const auto stats = r.draw(scene.shader, std::span<const VertexIn>(grid),
                              test::scene_state(32, 32, pipeline::PrimitiveTopology::patch_list(4)), t.targets);
    CHECK(stats.primitives == 16);
    CHECK(stats.geometry_out == 16 * 8);  // factor 2 everywhere: 2 x 2 quads of 2 triangles
    CHECK(stats.culled == 0);             // triangle_ccw faces up: none back-facing
    int covered = 0;
    for (int y = 0; y < 32; ++y) {
        for (int x = 0; x < 32; ++x) {
            const bool inside = x >= 8 && x < 24 && y >= 8 && y < 24;  // x, z in [-2, 2]
            const glm::vec4 c = t.at(x, y);
            if (inside) {
                ++covered;
                INFO("pixel " << x << ", " << y);
                CHECK(c.x == Approx(0.7f).epsilon(1e-5));
                CHECK(c.w == Approx(1.0f));  // bilinear weights sum to 1 within rounding
                // Depth: the plane at y = 2 is 8 units from the eye: (8 - 1) / 19.
                CHECK(t.depth.load_depth(x, y) == Approx(7.0f / 19.0f).epsilon(1e-5));
            } else {
                CHECK(c == glm::vec4(0.0f));
            }
        }
    }
    CHECK(covered == 256);

    // Close to the tessellation camera the factors rise: 16 x 16 quads on the near patches.
    scene.shader.tessellation.camera_position = glm::vec3(-1.5f, 3.0f, -1.5f);
    const auto near = r.draw(scene.shader, std::span<const VertexIn>(grid),
                             test::scene_state(32, 32, pipeline::PrimitiveTopology::patch_list(4)), t.targets);
    CHECK(near.geometry_out > stats.geometry_out);
}

TEST_CASE("TessellationQuadShader end to end: a point light matches a hand computation on Position3D", "[shaders]") {
    TopDown scene;
    scene.shader.light.ambient_colour = glm::vec3(0.1f);
    scene.shader.light.diffuse_colour = glm::vec3(0.8f);
    scene.shader.light.light_direction = glm::vec3(0.0f);
    const glm::vec3 light(0.3f, 3.0f, -0.6f);  // one unit above the surface
    scene.shader.light.light_position = light;
    const std::vector<VertexIn> grid = patch_grid(-2, -2, 4);
    test::ShaderTarget t(32, 32);
    pipeline::Renderer r;
    r.draw(scene.shader, std::span<const VertexIn>(grid),
           test::scene_state(32, 32, pipeline::PrimitiveTopology::patch_list(4)), t.targets);
    for (const auto& [px, py] : {std::pair{8, 8}, std::pair{17, 18}, std::pair{15, 14}, std::pair{23, 23}, std::pair{20, 9}}) {
        const glm::vec3 p = TopDown::world(px, py);
        const double dx = light.x - p.x, dy = light.y - p.y, dz = light.z - p.z;
        const double intensity = dy / std::sqrt(dx * dx + dy * dy + dz * dz);
        INFO("pixel " << px << ", " << py);
        CHECK(t.at(px, py).x == Approx(std::min(1.0, 0.1 + 0.8 * intensity)).epsilon(1e-4));
    }
}

TEST_CASE("TessellationQuadShader and DepthShader: validate names the bad value", "[shaders]") {
    TessellationQuadShader s;
    CHECK_NOTHROW(s.validate());
    s.tessellation.near_factor = 0.0f;
    CHECK_THROWS_WITH(s.validate(), Catch::Contains("TessellationQuadShader") && Catch::Contains("tessellation factor") &&
                                        Catch::Contains("0.000000"));
    s.tessellation.near_factor = 16.0f;
    s.tessellation.camera_position.y = std::numeric_limits<float>::infinity();
    CHECK_THROWS_WITH(s.validate(), Catch::Contains("camera position") && Catch::Contains("inf"));
    s.tessellation.camera_position.y = 0.0f;
    s.heightmap.sampler.address_u = pipeline::TextureAddressMode(9);
    CHECK_THROWS_WITH(s.validate(), Catch::Contains("heightmap sampler") && Catch::Contains("address_u"));
    s.heightmap.sampler = shaders::bilinear_clamp_sampler();
    s.shadow.sampler = shaders::point_clamp_sampler();  // not a comparison sampler
    CHECK_THROWS_WITH(s.validate(), Catch::Contains("shadow-map sampler"));
}
