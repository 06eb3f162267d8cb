// Interpolation: attributes perspective-correct, SV_Position.z linear in screen space, w exposed.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <glm/vec2.hpp>

#include "pipeline/pipeline.hpp"
#include "raster_harness.hpp"

using namespace tessera;

namespace {

struct Varying {
    glm::vec4 position;
    float a;
    glm::vec2 b;
};

struct Captured {
    int x, y;
    Varying in;
    bool front;
};

struct CaptureShader {
    std::vector<Captured>* out;
    Varying vertex(const Varying& v) const { return v; }
    glm::vec4 pixel(const Varying& in, const pipeline::PixelContext<Varying>& c) const {
        out->push_back({int(in.position.x), int(in.position.y), in, c.is_front_face()});
        return glm::vec4(1.0f);
    }
};

/// A clip-space vertex that lands on screen pixel (sx, sy) of a 100 x 100 viewport.
glm::vec4 clip_at(float sx, float sy, float z_ndc, float w) {
    return {(sx / 50.0f - 1.0f) * w, (1.0f - sy / 50.0f) * w, z_ndc * w, w};
}

}  // namespace

TEST_CASE("attributes are perspective-correct and depth is linear in screen space", "[interpolation]") {
    // Screen (0, 0), (100, 0), (0, 100) with w = 1, 2, 4; a = 10, 20, 40; z_ndc 0.1, 0.5, 0.9.
    const std::vector<Varying> tri{{clip_at(0, 0, 0.1f, 1.0f), 10.0f, {1.0f, 0.0f}},
                                   {clip_at(100, 0, 0.5f, 2.0f), 20.0f, {0.0f, 1.0f}},
                                   {clip_at(0, 100, 0.9f, 4.0f), 40.0f, {0.0f, 0.0f}}};
    test::DrawTargets t(100, 100);
    t.state.rasterizer.cull = raster::CullMode::None;
    t.state.depth.enable = false;
    std::vector<Captured> got;
    pipeline::Renderer renderer({1});  // the recording shader appends to one vector
    renderer.draw(CaptureShader{&got}, std::span<const Varying>(tri), t.state, t.targets);

    const Captured* p = nullptr;
    for (const auto& c : got)
        if (c.x == 24 && c.y == 49) p = &c;
    REQUIRE(p != nullptr);
    // Pixel centre (24.5, 49.5): screen weights l1 = 0.245, l2 = 0.495, l0 = 0.26.
    // 1/w = 0.26 / 1 + 0.245 / 2 + 0.495 / 4 = 0.50625.
    CHECK(p->in.position.x == 24.5f);
    CHECK(p->in.position.y == 49.5f);
    CHECK(p->in.position.z == Approx(0.26 * 0.1 + 0.245 * 0.5 + 0.495 * 0.9).epsilon(1e-5));
    CHECK(p->in.position.w == Approx(1.0 / 0.50625).epsilon(1e-5));
    CHECK(p->in.a == Approx((0.26 * 10 + 0.1225 * 20 + 0.12375 * 40) / 0.50625).epsilon(1e-5));
    CHECK(p->in.b.x == Approx(0.26 / 0.50625).epsilon(1e-5));
    CHECK(p->in.b.y == Approx(0.1225 / 0.50625).epsilon(1e-5));
    // Clockwise on screen: a front face.
    CHECK(p->front);
    // Every sample: perspective weights sum to one.
    for (const auto& c : got) CHECK(c.in.b.x + c.in.b.y <= 1.0001f);
}

TEST_CASE("the pixel stage sees derivatives across its quad", "[interpolation]") {
    struct DerivativeShader {
        std::vector<glm::vec2>* out;
        Varying vertex(const Varying& v) const { return v; }
        glm::vec4 pixel(const Varying& in, const pipeline::PixelContext<Varying>& c) const {
            if (int(in.position.x) == 10 && int(in.position.y) == 10) out->push_back({c.ddx(&Varying::a), c.ddy(&Varying::a)});
            return glm::vec4(0.0f);
        }
    };
    // a = 2 x + 3 y in screen space with w = 1 everywhere.
    const std::vector<Varying> tri{{clip_at(0, 0, 0.5f, 1.0f), 0.0f, {}},
                                   {clip_at(100, 0, 0.5f, 1.0f), 200.0f, {}},
                                   {clip_at(0, 100, 0.5f, 1.0f), 300.0f, {}}};
    test::DrawTargets t(100, 100);
    t.state.rasterizer.cull = raster::CullMode::None;
    std::vector<glm::vec2> d;
    pipeline::Renderer renderer({1});  // the recording shader appends to one vector
    renderer.draw(DerivativeShader{&d}, std::span<const Varying>(tri), t.state, t.targets);
    REQUIRE(d.size() == 1);
    CHECK(d[0].x == Approx(2.0f).epsilon(1e-4));
    CHECK(d[0].y == Approx(3.0f).epsilon(1e-4));
}
