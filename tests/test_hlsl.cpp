// HLSL-named helpers: values as HLSL defines them, and mul's row/column-vector meaning.
#include <catch2/catch.hpp>

#include <limits>
#include <optional>

#include <glm/common.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/mat3x2.hpp>
#include <glm/mat4x4.hpp>

#include "pipeline/hlsl.hpp"

namespace hl = tessera::pipeline;

namespace {
const float qnan = std::numeric_limits<float>::quiet_NaN();
}

TEST_CASE("saturate clamps to [0, 1] and takes NaN to 0", "[hlsl]") {
    CHECK(hl::saturate(-1.0f) == 0.0f);
    CHECK(hl::saturate(0.25f) == 0.25f);
    CHECK(hl::saturate(2.0f) == 1.0f);
    CHECK(hl::saturate(qnan) == 0.0f);
    CHECK(hl::saturate(-0.0f) == 0.0f);
    CHECK(hl::saturate(glm::vec4(-1.0f, 0.25f, 2.0f, qnan)) == glm::vec4(0.0f, 0.25f, 1.0f, 0.0f));
    CHECK(hl::saturate(glm::vec3(1.5f, 0.5f, -3.0f)) == glm::vec3(1.0f, 0.5f, 0.0f));
    CHECK(hl::saturate(glm::vec2(qnan, 1.0f)) == glm::vec2(0.0f, 1.0f));
}

TEST_CASE("fmod keeps the sign of x, frac is x - floor(x)", "[hlsl]") {
    CHECK(hl::fmod(5.5f, 2.0f) == 1.5f);
    CHECK(hl::fmod(-5.5f, 2.0f) == -1.5f);
    CHECK(hl::fmod(5.5f, -2.0f) == 1.5f);
    CHECK(hl::fmod(-5.5f, -2.0f) == -1.5f);
    CHECK(glm::mod(-5.5f, 2.0f) == 0.5f);  // GLSL's mod differs: the sign of y
    CHECK(hl::fmod(glm::vec2(-5.5f, 7.0f), glm::vec2(2.0f, 4.0f)) == glm::vec2(-1.5f, 3.0f));
    CHECK(hl::frac(1.75f) == 0.75f);
    CHECK(hl::frac(-0.25f) == 0.75f);
    CHECK(hl::frac(glm::vec3(2.5f, -1.5f, 3.0f)) == glm::vec3(0.5f, 0.5f, 0.0f));
}

TEST_CASE("lerp is x + s * (y - x)", "[hlsl]") {
    CHECK(hl::lerp(2.0f, 4.0f, 0.5f) == 3.0f);
    CHECK(hl::lerp(2.0f, 4.0f, 0.0f) == 2.0f);
    CHECK(hl::lerp(2.0f, 4.0f, 1.0f) == 4.0f);
    CHECK(hl::lerp(2.0f, 4.0f, 1.5f) == 5.0f);  // not clamped
    // The mad form, not x * (1 - s) + y * s: at s = 1 it gives 1 + (1e-8 - 1) = 0 in float, not y.
    CHECK(hl::lerp(1.0f, 1e-8f, 1.0f) == 0.0f);
    CHECK(hl::lerp(glm::vec3(0.0f, 1.0f, 2.0f), glm::vec3(4.0f, 5.0f, 10.0f), 0.25f) == glm::vec3(1.0f, 2.0f, 4.0f));
    CHECK(hl::lerp(glm::vec2(0.0f, 8.0f), glm::vec2(4.0f, 0.0f), glm::vec2(0.5f, 0.25f)) == glm::vec2(2.0f, 6.0f));
    CHECK(hl::lerp(glm::vec4(1.0f), glm::vec4(3.0f), 0.5f) == glm::vec4(2.0f));
}

TEST_CASE("reflect is i - 2 dot(n, i) n", "[hlsl]") {
    CHECK(hl::reflect(glm::vec3(1.0f, -1.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f)) == glm::vec3(1.0f, 1.0f, 0.0f));
    CHECK(hl::reflect(glm::vec3(0.0f, 0.0f, 2.0f), glm::vec3(0.0f, 0.0f, -1.0f)) == glm::vec3(0.0f, 0.0f, -2.0f));
    CHECK(hl::reflect(glm::vec2(3.0f, -4.0f), glm::vec2(1.0f, 0.0f)) == glm::vec2(-3.0f, -4.0f));
}

TEST_CASE("step, smoothstep, min, max, clamp, abs, pow, sqrt, rsqrt", "[hlsl]") {
    CHECK(hl::step(0.5f, 0.5f) == 1.0f);  // x >= y
    CHECK(hl::step(0.5f, 0.4f) == 0.0f);
    CHECK(hl::step(glm::vec2(0.0f, 1.0f), glm::vec2(0.5f, 0.5f)) == glm::vec2(1.0f, 0.0f));
    CHECK(hl::smoothstep(0.0f, 1.0f, 0.5f) == 0.5f);
    CHECK(hl::smoothstep(0.0f, 2.0f, 0.5f) == 0.15625f);  // t = 0.25: t^2 (3 - 2t)
    CHECK(hl::smoothstep(0.0f, 1.0f, -1.0f) == 0.0f);
    CHECK(hl::smoothstep(0.0f, 1.0f, 2.0f) == 1.0f);
    // D3D min/max: a NaN operand gives the other operand.
    CHECK(hl::max(qnan, 1.0f) == 1.0f);
    CHECK(hl::max(1.0f, qnan) == 1.0f);
    CHECK(hl::min(qnan, 1.0f) == 1.0f);
    CHECK(hl::min(1.0f, qnan) == 1.0f);
    CHECK(hl::max(glm::vec3(1.0f, 5.0f, qnan), glm::vec3(2.0f, 3.0f, 4.0f)) == glm::vec3(2.0f, 5.0f, 4.0f));
    CHECK(hl::min(glm::vec2(1.0f, 5.0f), glm::vec2(2.0f, 3.0f)) == glm::vec2(1.0f, 3.0f));
    CHECK(hl::clamp(5.0f, 0.0f, 2.0f) == 2.0f);
    CHECK(hl::clamp(glm::vec3(-1.0f, 0.5f, 3.0f), glm::vec3(0.0f), glm::vec3(1.0f)) == glm::vec3(0.0f, 0.5f, 1.0f));
    CHECK(hl::abs(-2.5f) == 2.5f);
    CHECK(hl::abs(glm::vec4(-1.0f, 2.0f, -0.0f, -4.0f)) == glm::vec4(1.0f, 2.0f, 0.0f, 4.0f));
    CHECK(hl::pow(2.0f, 10.0f) == 1024.0f);
    CHECK(hl::pow(0.0f, 32.0f) == 0.0f);
    // exp2(y log2 x), as GPUs: 3^2 within an ulp of 9, powers of two exact.
    const glm::vec2 p = hl::pow(glm::vec2(3.0f, 0.5f), glm::vec2(2.0f, 2.0f));
    CHECK(p.x == Approx(9.0f).epsilon(2e-7));
    CHECK(p.y == 0.25f);
    CHECK(hl::sqrt(16.0f) == 4.0f);
    CHECK(hl::rsqrt(4.0f) == 0.5f);
    CHECK(hl::rsqrt(glm::vec2(16.0f, 0.25f)) == glm::vec2(0.25f, 2.0f));
}

TEST_CASE("dot, cross, length, distance, normalize are GLM's", "[hlsl]") {
    CHECK(hl::dot(glm::vec3(1.0f, 2.0f, 3.0f), glm::vec3(4.0f, 5.0f, 6.0f)) == 32.0f);
    // Left-handed or not, cross is the same formula: x cross y = z.
    CHECK(hl::cross(glm::vec3(1.0f, 0.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f)) == glm::vec3(0.0f, 0.0f, 1.0f));
    CHECK(hl::length(glm::vec2(3.0f, 4.0f)) == 5.0f);
    CHECK(hl::distance(glm::vec3(1.0f, 1.0f, 1.0f), glm::vec3(1.0f, 4.0f, 5.0f)) == 5.0f);
    const glm::vec3 n = hl::normalize(glm::vec3(0.0f, 3.0f, 4.0f));
    CHECK(n.x == 0.0f);
    CHECK(n.y == Approx(0.6f).epsilon(1e-6));
    CHECK(n.z == Approx(0.8f).epsilon(1e-6));
}

TEST_CASE("clip_discards: any component below 0", "[hlsl]") {
    CHECK(hl::clip_discards(-0.01f));
    CHECK_FALSE(hl::clip_discards(0.0f));
    CHECK_FALSE(hl::clip_discards(-0.0f));  // -0 is not < 0
    CHECK_FALSE(hl::clip_discards(qnan));
    CHECK(hl::clip_discards(glm::vec3(1.0f, -1.0f, 1.0f)));
    CHECK_FALSE(hl::clip_discards(glm::vec4(0.0f, 1.0f, 2.0f, 3.0f)));
    CHECK(hl::clip_discards(glm::vec2(0.0f, -2.0f)));

    // The intended use in a pixel functor: alpha below 0.5 is discarded.
    const auto pixel = [](float alpha) -> std::optional<glm::vec4> {
        if (hl::clip_discards(alpha - 0.5f)) return std::nullopt;
        return glm::vec4(1.0f, 1.0f, 1.0f, alpha);
    };
    CHECK_FALSE(pixel(0.25f).has_value());
    CHECK(pixel(0.5f).has_value());
}

TEST_CASE("mul(M, v) is M v (glm's M * v), mul(v, M) is v M (glm's v * M)", "[hlsl]") {
    // glm's matrices are column vectors' matrices: a translation sits in column 3.
    const glm::mat4 t = glm::translate(glm::mat4(1.0f), glm::vec3(1.0f, 2.0f, 3.0f));
    const glm::vec4 origin(0.0f, 0.0f, 0.0f, 1.0f);
    CHECK(hl::mul(t, origin) == glm::vec4(1.0f, 2.0f, 3.0f, 1.0f));
    CHECK(hl::mul(t, origin) == t * origin);
    // As a row vector the point meets the translation's transpose: the translation is lost and
    // ends up in w. This is why shaders must write M * v with GLM-built matrices.
    CHECK(hl::mul(origin, t) == glm::vec4(0.0f, 0.0f, 0.0f, 1.0f));
    CHECK(hl::mul(glm::vec4(1.0f, 0.0f, 0.0f, 1.0f), t) == glm::vec4(1.0f, 0.0f, 0.0f, 2.0f));
    CHECK(hl::mul(origin, glm::transpose(t)) == hl::mul(t, origin));

    // A non-square matrix pins down rows versus columns: glm::mat3x2 has 3 columns and 2 rows,
    // m[c][r]. As HLSL's float2x3 M = [[1, 2, 3], [4, 5, 6]]:
    glm::mat3x2 m;
    m[0] = glm::vec2(1.0f, 4.0f);
    m[1] = glm::vec2(2.0f, 5.0f);
    m[2] = glm::vec2(3.0f, 6.0f);
    CHECK(hl::mul(m, glm::vec3(1.0f, 10.0f, 100.0f)) == glm::vec2(321.0f, 654.0f));  // M v
    CHECK(hl::mul(glm::vec2(1.0f, 10.0f), m) == glm::vec3(41.0f, 52.0f, 63.0f));     // v M

    // mul(A, B) is the product A B: mul(mul(T, S), p) == mul(T, mul(S, p)).
    const glm::mat4 s = glm::scale(glm::mat4(1.0f), glm::vec3(2.0f));
    const glm::vec4 p(1.0f, 1.0f, 1.0f, 1.0f);
    CHECK(hl::mul(hl::mul(t, s), p) == hl::mul(t, hl::mul(s, p)));
    CHECK(hl::mul(hl::mul(t, s), p) == glm::vec4(3.0f, 4.0f, 5.0f, 1.0f));
}

TEST_CASE("unqualified calls with GLM vectors pick the HLSL overloads", "[hlsl]") {
    using namespace tessera::pipeline::hlsl;
    // GLM's own templates of these names are found by argument-dependent lookup too; the plain
    // overloads win, so these compile and have HLSL's meaning (D3D's NaN rule for max).
    const glm::vec3 a(1.0f, qnan, 3.0f);
    const glm::vec3 b(2.0f, 2.0f, 2.0f);
    CHECK(max(a, b) == glm::vec3(2.0f, 2.0f, 3.0f));
    CHECK(min(a, b) == glm::vec3(1.0f, 2.0f, 2.0f));
    CHECK(clamp(glm::vec2(-1.0f, 2.0f), glm::vec2(0.0f), glm::vec2(1.0f)) == glm::vec2(0.0f, 1.0f));
    CHECK(step(glm::vec2(0.5f), glm::vec2(0.5f, 0.0f)) == glm::vec2(1.0f, 0.0f));
    CHECK(reflect(glm::vec3(1.0f, -1.0f, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f)) == glm::vec3(1.0f, 1.0f, 0.0f));
    CHECK(dot(glm::vec2(1.0f, 2.0f), glm::vec2(3.0f, 4.0f)) == 11.0f);
    CHECK(saturate(2.0f) == 1.0f);
}
